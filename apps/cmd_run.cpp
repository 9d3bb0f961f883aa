// `lidarbench run [SCENARIO] [--out DIR] [--threads N] [--serial-detectors] [--resume]`: the
// default scenario (the paper's run) end to end; --resume continues a stopped run
// (docs/reliability.md).
#include <atomic>
#include <csignal>
#include <cstdio>
#include <lb/core/error.hpp>
#include <lb/core/limits.hpp>
#include <lb/runner/runner.hpp>
#include <lb/scenarios/assertions.hpp>
#include <lb/scenarios/scenario_yaml.hpp>
#include <memory>

#include "commands.hpp"

namespace lb::app {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop = true; }

struct RunArgs {
  std::string scenario;
  std::string out;
  bool quiet = false;
  int threads = 0;
  bool serial_detectors = false;
  bool resume = false;
};

void run_command(const RunArgs& a) {
  // The whole scenario is validated before anything is written.
  const ScenarioConfig cfg =
      load_scenario_file(a.scenario.empty() ? default_scenario_path() : a.scenario);
  for (const std::string& w : cfg.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  RunOptions opt;
  opt.out_dir = a.out;
  opt.progress = !a.quiet;
  opt.threads = a.threads;
  opt.parallel_detectors = !a.serial_detectors;
  opt.resume = a.resume;
  // SIGINT / SIGTERM stop the run cleanly between ticks.
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  opt.should_stop = [] { return g_stop.load(); };
  const RunSummary s = run_scenario(cfg, opt);
  std::printf(
      "%s: %.1f s simulated in %.1f s wall, %d ticks, %d LiDAR frames, %d order swaps, "
      "%zu collisions -> %s\n",
      cfg.name.c_str(), s.sim_time_s, s.wall_s, s.ticks, s.lidar_frames, s.order_swaps,
      s.collisions, s.out_dir.string().c_str());
  if (a.resume) std::printf("resumed: %d frames from the checkpoint\n", s.resumed_frames);
  if (s.interrupted)
    throw RuntimeError(cfg.name + ": interrupted at t = " + std::to_string(s.sim_time_s) +
                       " s; the run folder is marked incomplete");
  // Scenario CI: the pass/fail table, junit.xml, and exit 1 when any check fails.
  if (!cfg.assertions.empty() && check_run_assertions(s.out_dir, cfg.assertions, cfg.name) != 0)
    throw RuntimeError(cfg.name + ": assertions failed");
}

}  // namespace

void add_run_command(CLI::App& root) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* cmd =
      root.add_subcommand("run", "Run a scenario end to end (default: the paper's run)");
  cmd->add_option("scenario", args->scenario,
                  "Scenario file (default: scenarios/monza_serraglio_parabolica.yaml)");
  cmd->add_option("--out", args->out, "Run folder (default: out/<scenario name>/)");
  cmd->add_flag("--quiet", args->quiet, "No progress line");
  cmd->add_option("--threads", args->threads,
                  "Threads of the libraries' pools (OpenCV, for the FCNN); 0 = their defaults")
      ->check(CLI::Range(0, kMaxThreads));
  cmd->add_flag("--serial-detectors", args->serial_detectors,
                "Run a frame's detectors one after the other on the run's thread, not each on a "
                "thread of its own beside the simulation (the outputs are the same)");
  cmd->add_flag("--resume", args->resume,
                "Continue the stopped (incomplete) run in --out DIR; outputs as if never stopped");
  cmd->callback([args] { run_command(*args); });
}

}  // namespace lb::app
