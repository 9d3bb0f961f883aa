// `lidarbench bench`: each suite runs as a child process (lb::spawn_child, as ci and sweep) with
// --benchmark_format=json on stdout, pinned (SpawnOptions::cpus) to the cores its figures are
// defined on (one core, two for the FCNN); the default scenario runs as `lidarbench run` and its
// peak memory is the child's own ru_maxrss from wait4 (not RUSAGE_CHILDREN, which would be the
// largest of all the suites).
#include "cmd_bench.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <lb/bench/bench_report.hpp>
#include <lb/core/atomic_file.hpp>
#include <lb/core/child_process.hpp>
#include <lb/core/error.hpp>
#include <lb/core/read_file.hpp>
#include <lb/detectors/fcnn_config.hpp>
#include <lb/scenarios/scenario_yaml.hpp>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace lb::app {
namespace {

namespace fs = std::filesystem;

struct BenchArgs {
  bool quick = false;  // short --benchmark_min_time, the short sim and the short scenario
  std::string json;    // write the figures here ("" = only the table)
};

struct ChildResult {
  int exit_code = 0;          // the child's exit status (128 + signal when killed)
  double wall_s = 0.0;        // fork to reap [s]
  double peak_rss_mib = 0.0;  // the child's ru_maxrss [MiB]
};

// Runs argv[0] with argv, stdout to `stdout_file` ("" = inherited, stderr always is), on `cpus`
// cores (0 = all), in this process's group (Ctrl-C stops the benchmark too).
ChildResult run_child(const std::vector<std::string>& argv, const fs::path& stdout_file, int cpus) {
  SpawnOptions o;
  o.log_path = stdout_file.string();
  o.stderr_to_log = false;
  o.own_group = false;
  o.cpus = cpus;
  const auto t0 = std::chrono::steady_clock::now();
  const ChildPoll p = wait_child(spawn_child(argv, o, "bench"));
  ChildResult r;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.peak_rss_mib = p.max_rss_mb;
  r.exit_code = p.exit_code;
  return r;
}

// One suite: binary name, cores, and the filter for full and --quick runs ("" = all).
struct SuiteSpec {
  const char* binary;
  int cpus;
  const char* filter_full;
  const char* filter_quick;
};

const SuiteSpec kSuites[] = {
    {"lidar_bench", 1, "", ""},
    {"geometric_bench", 1, "", ""},
    {"fcnn_bench", 2, "", "BM_FcnnStages/"},
    {"sim_bench", 1, "BM_SimNoDetectors/60/", "BM_SimNoDetectors/20/"},
};

fs::path bin_dir() { return fs::read_symlink("/proc/self/exe").parent_path(); }

// Every suite must be there before anything runs: a clear error, not a half table.
void check_binaries(const fs::path& dir) {
  std::string missing;
  for (const SuiteSpec& s : kSuites)
    if (access((dir / s.binary).c_str(), X_OK) != 0) missing += std::string(" ") + s.binary;
  if (!missing.empty())
    throw RuntimeError("bench: benchmark binaries missing in " + dir.string() + ":" + missing +
                       " (configure with -DLB_BUILD_BENCH=ON and build them, e.g. ./lidarbench "
                       "builds everything)");
}

BenchSuite run_suite(const SuiteSpec& s, const fs::path& dir, const fs::path& tmp, bool quick) {
  std::vector<std::string> argv = {(dir / s.binary).string(), "--benchmark_format=json"};
  const std::string filter = quick ? s.filter_quick : s.filter_full;
  if (!filter.empty()) argv.push_back("--benchmark_filter=" + filter);
  if (quick) argv.push_back("--benchmark_min_time=0.05");  // 1.7 syntax: seconds, no suffix
  const fs::path out = tmp / (std::string(s.binary) + ".json");
  std::fprintf(stderr, "bench: %s on %d core(s)\n", s.binary, s.cpus);
  const ChildResult r = run_child(argv, out, s.cpus);
  if (r.exit_code != 0)
    throw RuntimeError("bench: " + std::string(s.binary) + " exited with " +
                       std::to_string(r.exit_code) + " (output: " + out.string() + ")");
  return parse_benchmark_json(read_file_if_present(out).value_or(""), s.binary);
}

// The scenario end to end with its detectors, as the user runs it; all cores.
ScenarioRunCost run_scenario_child(const fs::path& tmp, bool quick) {
  const fs::path scenarios = fs::path(default_scenario_path()).parent_path();
  ScenarioRunCost cost;
  cost.scenario = quick ? "following" : "monza_serraglio_parabolica";
  const std::vector<std::string> argv = {fs::read_symlink("/proc/self/exe").string(),
                                         "run",
                                         (scenarios / (cost.scenario + ".yaml")).string(),
                                         "--out",
                                         (tmp / "run").string(),
                                         "--quiet"};
  std::fprintf(stderr, "bench: lidarbench run %s\n", cost.scenario.c_str());
  const ChildResult r = run_child(argv, tmp / "run.log", 0);
  if (r.exit_code != 0)
    throw RuntimeError("bench: `lidarbench run " + cost.scenario + "` exited with " +
                       std::to_string(r.exit_code));
  cost.wall_s = r.wall_s;
  cost.peak_rss_mib = r.peak_rss_mib;
  const fs::path info = tmp / "run" / "run.json";
  return with_run_info(cost, read_file_if_present(info).value_or(""), info.string());
}

void bench_command(const BenchArgs& a) {
  // The children's libgomp (the FCNN's oneDNN backend) sleeps rather than spins between layers
  // unless the caller chose otherwise: the ./lidarbench script's setting, for suites started
  // from build/bin directly (docs/performance.md, "FCNN inference backends").
  setenv("OMP_WAIT_POLICY", "passive", 0);
  const fs::path dir = bin_dir();
  check_binaries(dir);
  const fs::path tmp = fs::temp_directory_path() / ("lidarbench_bench_" + std::to_string(getpid()));
  fs::create_directories(tmp);
  BenchInputs in;
  in.lidar = run_suite(kSuites[0], dir, tmp, a.quick);
  in.geometric = run_suite(kSuites[1], dir, tmp, a.quick);
  in.fcnn = run_suite(kSuites[2], dir, tmp, a.quick);
  in.sim = run_suite(kSuites[3], dir, tmp, a.quick);
  in.run = run_scenario_child(tmp, a.quick);
  const BenchFigures f = extract_bench_figures(in);
  const unsigned cores = std::thread::hardware_concurrency();
  std::printf(
      "lidarbench bench (%s): %u cores, %.0f MHz; LiDAR, geometric and sim on 1 core, "
      "FCNN on 2\n",
      a.quick ? "quick" : "full", cores, in.lidar.mhz_per_cpu);
  std::fputs(format_bench_table(f).c_str(), stdout);
  if (!a.json.empty()) {
    write_file_atomic(a.json,
                      bench_figures_json(f, {{"mode", a.quick ? "quick" : "full"},
                                             {"run_default_scenario", in.run->scenario},
                                             {"fcnn_backend", to_string(FcnnConfig{}.backend)},
                                             {"machine_cores", std::to_string(cores)}}));
    std::printf("wrote %s\n", a.json.c_str());
  }
  fs::remove_all(tmp);
}

}  // namespace

void add_bench_command(CLI::App& root) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* cmd = root.add_subcommand(
      "bench", "Run the benchmark suites and the default scenario; one table of figures");
  cmd->add_flag("--quick", args->quick,
                "Short runs (min time 0.05 s, 20 s sim, scenarios/following.yaml)");
  cmd->add_option("--json", args->json, "Write the figures as JSON to FILE");
  cmd->callback([args] { bench_command(*args); });
}

}  // namespace lb::app
