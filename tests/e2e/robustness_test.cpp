// Determinism across thread counts, kill-and-resume, disk errors and failing parts
// (docs/reliability.md, "Determinism, resume, failures, soak"). Runs go through the lidarbench
// binary as child processes (libsumo allows one simulation per process), except the mid-run
// SUMO failure, which is injected in-process through RunOptions::on_tick.
#include <gtest/gtest.h>
#include <libsumo/libsumo.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <lb/core/atomic_file.hpp>
#include <lb/core/error.hpp>
#include <lb/detectors/fcnn_model.hpp>
#include <lb/runner/runner.hpp>
#include <lb/scenarios/scenario_yaml.hpp>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <thread>

#include "../test_util.hpp"

namespace fs = std::filesystem;
using lb_test::slurp;

namespace {

const std::string kBin = std::string(LB_TEST_BIN_DIR) + "/lidarbench";
const fs::path kDir = fs::temp_directory_path() / ("lb_robust_" + std::to_string(::getpid()));

struct Cli {
  int exit_code;  // -SIGNAL when killed by a signal
  std::string out, err;
};

// `prefix` runs before the binary in the same shell (environment, ulimit, trap).
// `prefix`: shell commands before the run; `launcher`: a command the binary runs under.
Cli run_cli(const std::string& args, const std::string& prefix = "",
            const std::string& launcher = "") {
  fs::create_directories(kDir);
  const fs::path out = kDir / "stdout.txt", err = kDir / "stderr.txt";
  const std::string cmd = "(" + prefix + " exec " + launcher + kBin + " " + args + " --quiet >" +
                          out.string() + " 2>" + err.string() + ")";
  const int st = std::system(cmd.c_str());
  const int code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  // A shell reports a child killed by signal S as 128 + S.
  return {code > 128 ? -(code - 128) : code, slurp(out), slurp(err)};
}

int error_lines(const std::string& err) {
  int n = 0;
  std::istringstream in(err);
  for (std::string line; std::getline(in, line);) n += line.rfind("error:", 0) == 0;
  return n;
}

// A short run at the Serraglio: the ego follows the van; LiDAR at 10 Hz, frames in `format`.
std::string scenario(const std::string& name, double duration_s, const std::string& detectors,
                     const std::string& format = "none") {
  std::ostringstream s;
  s << "name: " << name << "\ntrack: monza\nstart: {section: Serraglio}\nduration_s: " << duration_s
    << "\nseed: 7\nego: ego\ntarget: van\nvehicles:\n"
    << "  - name: ego\n    type: quadricycle\n    start: {lane: 0, speed_mps: 14}\n"
    << "    behaviours:\n      - {at: {t_s: 0}, do: follow, target: van, time_gap_s: 1.5}\n"
    << "  - name: van\n    type: van\n    start: {offset_m: 25, lane: 0, speed_mps: 14}\n"
    << "    behaviours:\n      - {at: {t_s: 0}, do: cruise, speed_mps: 13}\n"
    << "sensors:\n  lidar: {model: vlp16, rotation_hz: 10}\n"
    << "detectors: " << detectors << "\noutputs: {frames: " << format << ", report: false}\n";
  const fs::path file = kDir / (name + ".yaml");
  fs::create_directories(kDir);
  std::ofstream(file) << s.str();
  return file.string();
}

const std::string kFcnn = "{name: fcnn, params: {model: " + std::string(LB_SOURCE_DIR) +
                          "/models/fcnn_compact.onnx, variant: compact, grid: 256, range_m: 40}}";
const std::string kFaulty = std::string("{plugin: ") + LB_FAULTY_PLUGIN + ", name: faulty";

// Wall-clock figures are not outputs of the simulation: they live in their own files
// (timings.json, timings.csv; run.json's wall_s), which are not compared.
bool is_wall_clock(const std::string& rel) {
  return rel == "run.json" || rel == "timings.json" || rel == "timings.csv";
}

// Every output file of two run folders, byte for byte (but the wall-clock ones); returns the
// count.
int expect_same_outputs(const fs::path& a, const fs::path& b) {
  const auto files = [](const fs::path& dir) {
    std::set<std::string> out;
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
      const std::string rel = fs::relative(e.path(), dir).string();
      if (!e.is_regular_file() || is_wall_clock(rel) || rel.rfind("sumo", 0) == 0) continue;
      out.insert(rel);
    }
    return out;
  };
  const std::set<std::string> fa = files(a), fb = files(b);
  EXPECT_EQ(fa, fb);
  for (const std::string& rel : fa)
    EXPECT_TRUE(slurp(a / rel) == slurp(b / rel)) << rel << " differs";
  return static_cast<int>(fa.size());
}

nlohmann::json json_of(const fs::path& file) { return nlohmann::json::parse(slurp(file)); }

// The run folders are large (frames): removed at the end unless LB_KEEP_TEST_OUTPUT is set.
class CleanUp : public ::testing::Environment {
 public:
  void TearDown() override {
    std::error_code ec;
    if (!std::getenv("LB_KEEP_TEST_OUTPUT")) fs::remove_all(kDir, ec);
  }
};
const auto* const kCleanUp = ::testing::AddGlobalTestEnvironment(new CleanUp);

TEST(Determinism, ThreadCountsGiveByteIdenticalOutputs) {
  const std::string s = scenario("det", 2.0, "[geometric, " + kFcnn + "]", "pcd");
  // Threads 1, 1, 2 with the detectors side by side (the default), then serial.
  const char* threads[] = {"1", "1", "2", "2"};
  for (int i = 0; i < 4; ++i) {
    const fs::path out = kDir / ("det_" + std::to_string(i));
    const Cli r = run_cli("run " + s + " --out " + out.string() + " --threads " + threads[i] +
                          (i == 3 ? " --serial-detectors" : ""));
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(json_of(out / "run.json")["threads"], std::stoi(threads[i]));
    EXPECT_EQ(json_of(out / "run.json")["parallel_detectors"], i != 3);
    EXPECT_EQ(json_of(out / "run.json")["fcnn_precision"], nlohmann::json({{"fcnn", "fp32"}}));
  }
  const int n = expect_same_outputs(kDir / "det_0", kDir / "det_1");
  EXPECT_GE(n, 20 + 8);  // 20 frames and the run's own files
  expect_same_outputs(kDir / "det_0", kDir / "det_2");
  expect_same_outputs(kDir / "det_2", kDir / "det_3");      // side by side = one after the other
  EXPECT_FALSE(fs::exists(kDir / "det_0" / "checkpoint"));  // removed when complete
  // The wall-clock figures are in their own files, not in results.json or per_frame.csv.
  const fs::path d0 = kDir / "det_0";
  EXPECT_EQ(slurp(d0 / "results.json").find("_ms\""), std::string::npos);
  EXPECT_EQ(slurp(d0 / "per_frame.csv").find("frame_ms"), std::string::npos);
  EXPECT_TRUE(json_of(d0 / "timings.json")["detectors"]["fcnn"]["frame_ms"]["median"].is_number());
  const std::string timings = slurp(d0 / "timings.csv");
  EXPECT_EQ(timings.rfind("frame,detector,stage,ms\n", 0), 0u) << timings.substr(0, 200);
  EXPECT_NE(timings.find("\n0,geometric,total,"), std::string::npos);
  EXPECT_NE(timings.find("\n0,fcnn,total,"), std::string::npos);
  // run.json splits the run's wall time by stage (`lidarbench bench` prints it); the stages
  // after setup, `detection` (the run's thread in or waiting for the detectors) included, are
  // disjoint parts of wall_s. Serial, `detection` is the detectors' sum.
  for (const int i : {0, 3}) {
    const nlohmann::json info = json_of(kDir / ("det_" + std::to_string(i)) / "run.json");
    const nlohmann::json& split = info["stage_wall_s"];
    double parts_s = 0.0;
    for (const char* stage : {"traffic", "lidar", "gnss", "detection", "evaluation", "writing"}) {
      ASSERT_TRUE(split[stage].is_number()) << stage;
      EXPECT_GE(split[stage].get<double>(), 0.0) << stage;
      parts_s += split[stage].get<double>();
    }
    EXPECT_GT(split["setup"].get<double>(), 0.0);
    EXPECT_LE(parts_s, info["wall_s"].get<double>() + 1e-3);
    ASSERT_EQ(split["detectors"].size(), 2u);
    double detectors_s = 0.0;
    for (const char* name : {"geometric", "fcnn"}) {
      EXPECT_GT(split["detectors"][name].get<double>(), 0.0) << name;
      detectors_s += split["detectors"][name].get<double>();
    }
    if (i == 3) {
      EXPECT_NEAR(split["detection"].get<double>(), detectors_s, 1e-3 + 1e-3 * detectors_s);
    }
  }
}

// `precision: auto` resolves once per machine (bf16 with AVX512_BF16, else fp32): run.json says
// which, and two runs of one seed on this machine give the same outputs byte for byte.
TEST(Determinism, AutoPrecisionRunsAreReproducible) {
  const std::string fcnn = "{name: fcnn, params: {model: " + std::string(LB_SOURCE_DIR) +
                           "/models/fcnn_compact.onnx, variant: compact, grid: 256, range_m: 40, "
                           "precision: auto}}";
  const std::string s = scenario("auto", 1.0, "[" + fcnn + "]");
  for (const char* name : {"auto_0", "auto_1"}) {
    const Cli r = run_cli("run " + s + " --out " + (kDir / name).string());
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const std::string resolved =
      lb::to_string(lb::resolve_fcnn_precision(lb::FcnnPrecision::kAuto, lb::FcnnBackend::kOneDnn));
  EXPECT_EQ(json_of(kDir / "auto_0" / "run.json")["fcnn_precision"],
            nlohmann::json({{"fcnn", resolved}}));
  EXPECT_GE(expect_same_outputs(kDir / "auto_0", kDir / "auto_1"), 8);
}

// Starts lidarbench in the background; the caller signals and reaps it.
pid_t spawn(const std::vector<std::string>& args) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> argv{const_cast<char*>(kBin.c_str())};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    std::freopen("/dev/null", "w", stdout);
    std::freopen((kDir / "spawn_err.txt").c_str(), "w", stderr);
    ::execv(kBin.c_str(), argv.data());
    ::_exit(127);
  }
  return pid;
}

bool has_checkpoint(const fs::path& out) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(out / "checkpoint", ec))
    if (e.path().extension() == ".json") return true;
  return false;
}

TEST(Resume, SigtermThenResumeGivesTheUninterruptedOutputs) {
  const std::string s = scenario("resume", 8.0, "[geometric, " + kFcnn + "]", "bin");
  const fs::path ref = kDir / "resume_ref", out = kDir / "resume_cut";
  ASSERT_EQ(run_cli("run " + s + " --out " + ref.string()).exit_code, 0);
  const pid_t pid = spawn({"run", s, "--out", out.string(), "--quiet"});
  const auto t0 = std::chrono::steady_clock::now();
  while (!has_checkpoint(out) && std::chrono::steady_clock::now() - t0 < std::chrono::minutes(3))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_TRUE(has_checkpoint(out)) << "no checkpoint after 3 minutes";
  ::kill(pid, SIGTERM);
  int st = 0;
  ::waitpid(pid, &st, 0);
  ASSERT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 1) << "the run ended before SIGTERM";
  EXPECT_EQ(json_of(out / "run.json")["status"], "incomplete");
  const Cli r = run_cli("run " + s + " --out " + out.string() + " --resume");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("resumed: "), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("resumed: 0 frames"), std::string::npos) << r.out;
  const nlohmann::json info = json_of(out / "run.json");
  EXPECT_EQ(info["status"], "complete");
  EXPECT_GE(info["resumed_frames"].get<int>(), 20);
  EXPECT_GE(expect_same_outputs(ref, out), 80);
}

TEST(Resume, RefusesNothingACompleteRunAndAnotherScenario) {
  const std::string a = scenario("refuse_a", 1.0, "[geometric]");
  const std::string b = scenario("refuse_b", 1.5, "[geometric]");
  const fs::path empty = kDir / "refuse_empty", done = kDir / "refuse_done";
  fs::create_directories(empty);
  Cli r = run_cli("run " + a + " --out " + empty.string() + " --resume");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("field '--resume': no run to resume"), std::string::npos) << r.err;
  ASSERT_EQ(run_cli("run " + a + " --out " + done.string()).exit_code, 0);
  r = run_cli("run " + a + " --out " + done.string() + " --resume");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("the run is complete"), std::string::npos) << r.err;
  nlohmann::json info = json_of(done / "run.json");
  info["status"] = "incomplete";
  std::ofstream(done / "run.json") << info.dump(2);
  r = run_cli("run " + b + " --out " + done.string() + " --resume");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("another scenario"), std::string::npos) << r.err;
  EXPECT_EQ(error_lines(r.err), 1) << r.err;
}

TEST(DiskErrors, OutUnderARegularFile) {
  const std::string s = scenario("disk_file", 1.0, "[geometric]");
  std::ofstream(kDir / "a_file") << "x";
  const Cli r = run_cli("run " + s + " --out " + (kDir / "a_file" / "run").string());
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("cannot create run folder"), std::string::npos) << r.err;
  EXPECT_EQ(error_lines(r.err), 1) << r.err;
}

// chmod does not stop root writing: as root (CI), the run goes as user nobody (util-linux's
// setpriv) into a folder that only its owner, root, may read.
TEST(DiskErrors, ReadOnlyFolder) {
  const bool root = ::geteuid() == 0;
  const std::string s = scenario("disk_ro", 1.0, "[geometric]");
  const fs::path ro = kDir / "read_only";
  fs::create_directories(ro);
  fs::permissions(ro,
                  fs::perms::owner_read | fs::perms::owner_exec |
                      (root ? fs::perms::others_read | fs::perms::others_exec : fs::perms::none));
  const std::string launcher = root ? "setpriv --reuid=65534 --regid=65534 --clear-groups " : "";
  const Cli r = run_cli("run " + s + " --out " + (ro / "run").string(), "", launcher);
  fs::permissions(ro, fs::perms::owner_all);
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(error_lines(r.err), 1) << r.err;
}

// A full disk, portably: a file-size limit (RLIMIT_FSIZE, SIGXFSZ ignored) makes every write
// past 64 KiB fail with EFBIG as ENOSPC would. The first frame (~450 KiB) cannot be written:
// exit 1, one line naming it, no temporaries, run.json "failed", and the files of the earlier
// complete run in the same folder untouched.
TEST(DiskErrors, FullDiskLeavesNoPartialFiles) {
  const std::string s = scenario("disk_full", 1.0, "[geometric]", "bin");
  const fs::path out = kDir / "disk_full";
  ASSERT_EQ(run_cli("run " + s + " --out " + out.string()).exit_code, 0);
  const std::string frame0 = slurp(out / "frames" / "000000.bin");
  const Cli r = run_cli("run " + s + " --out " + out.string(), "trap '' XFSZ; ulimit -f 64;");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(error_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("000000.bin: write failed"), std::string::npos) << r.err;
  EXPECT_EQ(slurp(out / "frames" / "000000.bin"), frame0);
  for (const auto& e : fs::recursive_directory_iterator(out))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  const nlohmann::json info = json_of(out / "run.json");
  EXPECT_EQ(info["status"], "failed");
  EXPECT_NE(info["error"].get<std::string>().find("write failed"), std::string::npos);
}

// The atomic writer itself: an open and a rename that fail each throw naming the file and
// leave no temporary behind (a failing write: FullDiskLeavesNoPartialFiles).
TEST(DiskErrors, AtomicWriterReportsEveryFailure) {
  const fs::path dir = kDir / "atomic";
  fs::create_directories(dir / "busy" / "inside");
  const auto expect_throw = [&](const fs::path& target, const std::string& what) {
    try {
      lb::write_file_atomic(target, "data");
      ADD_FAILURE() << "no error for " << target;
    } catch (const lb::RuntimeError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(target.string()), std::string::npos) << e.what();
    }
  };
  expect_throw(dir / "missing" / "x.txt", "cannot write");
  expect_throw(dir / "busy", "cannot rename");  // a non-empty folder under the final name
  for (const auto& e : fs::recursive_directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

TEST(FailingParts, CorruptSumoNetFailsWithOneLine) {
  const std::string s = scenario("bad_net", 1.0, "[geometric]");
  const fs::path out = kDir / "bad_net";
  ASSERT_EQ(run_cli("run " + s + " --out " + out.string()).exit_code, 0);
  for (const auto& e : fs::directory_iterator(out / "sumo"))
    if (e.path().string().find(".net.xml") != std::string::npos)
      std::ofstream(e.path()) << "<net> this is not a SUMO network";
  const Cli r = run_cli("run " + s + " --out " + out.string());
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_EQ(error_lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("error: SUMO: cannot start"), std::string::npos) << r.err;
  EXPECT_EQ(json_of(out / "run.json")["status"], "failed");
}

// SUMO raising mid-run (here: the target removed behind the runner's back at t = 1 s).
TEST(FailingParts, SumoRaisingMidRunMarksTheRunFailed) {
  const fs::path out = kDir / "sumo_mid_run";
  const lb::ScenarioConfig cfg = lb::load_scenario_file(scenario("mid_run", 3.0, "[geometric]"));
  lb::RunOptions opt;
  opt.out_dir = out;
  opt.progress = false;
  opt.on_tick = [](double t_s) {
    if (t_s >= 1.0 && t_s < 1.01) libsumo::Vehicle::remove("van");
  };
  try {
    lb::run_scenario(cfg, opt);
    FAIL() << "the run went on without its target";
  } catch (const lb::RuntimeError& e) {
    // SUMO itself raises on the next command for the van: "SUMO: ...: Vehicle 'van' is not known".
    EXPECT_EQ(std::string(e.what()).rfind("SUMO: ", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find("'van'"), std::string::npos) << e.what();
  }
  const nlohmann::json info = json_of(out / "run.json");
  EXPECT_EQ(info["status"], "failed");
  EXPECT_NE(info["error"].get<std::string>().find("'van'"), std::string::npos);
}

TEST(FailingParts, ThrowingPluginFailsItsFramesOnly) {
  const std::string both =
      scenario("throw", 2.0, "[geometric, " + kFaulty + ", params: {throw_every: 3}}]");
  const std::string alone = scenario("alone", 2.0, "[geometric]");
  const fs::path out = kDir / "throw", ref = kDir / "alone";
  const Cli r = run_cli("run " + both + " --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string log = r.out + r.err;  // spdlog writes its warnings to stderr
  EXPECT_NE(log.find("detector 'faulty' failed on frame 3: faulty plugin: frame 3"),
            std::string::npos)
      << log;
  const nlohmann::json d = json_of(out / "results.json")["detectors"];
  EXPECT_EQ(d["faulty"]["failed_frames"], 7);  // frames 0, 3, ..., 18 of 20
  EXPECT_EQ(d["faulty"]["failed_frame_indices"], nlohmann::json::array({0, 3, 6, 9, 12, 15, 18}));
  EXPECT_EQ(d["geometric"]["failed_frames"], 0);
  EXPECT_EQ(d["geometric"]["failed_frame_indices"], nlohmann::json::array());
  ASSERT_EQ(run_cli("run " + alone + " --out " + ref.string()).exit_code, 0);
  EXPECT_EQ(slurp(out / "detections" / "geometric.jsonl"),
            slurp(ref / "detections" / "geometric.jsonl"));
}

// A plugin that crashes takes the process with it (no in-process recovery from SIGSEGV); the
// checkpointed frames survive and the run resumes to the outputs it would have had.
TEST(FailingParts, CrashingPluginKillsTheRunWhichThenResumes) {
  const std::string s =
      scenario("crash", 5.0, "[geometric, " + kFaulty + ", params: {crash_at_frame: 30}}]");
  const fs::path out = kDir / "crash", ref = kDir / "crash_ref";
  // handle_segv=0: under AddressSanitizer (.ci/run stage 2) the signal must kill the process as
  // it does in a normal build, not end in ASan's report and exit code 1.
  const Cli crashed =
      run_cli("run " + s + " --out " + out.string(),
              "LB_FAULTY_PLUGIN_CRASH=1 ASAN_OPTIONS=${ASAN_OPTIONS}:handle_segv=0");
  EXPECT_EQ(crashed.exit_code, -SIGSEGV) << crashed.err;
  EXPECT_EQ(json_of(out / "run.json")["status"], "incomplete");
  EXPECT_TRUE(has_checkpoint(out));
  bool stale_temporaries = false;  // the crashed process's open files
  for (const auto& e : fs::recursive_directory_iterator(out))
    stale_temporaries |= e.path().filename().string().find(".tmp") != std::string::npos;
  EXPECT_TRUE(stale_temporaries);
  const Cli r = run_cli("run " + s + " --out " + out.string() + " --resume");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("resumed: 20 frames"), std::string::npos) << r.out;
  ASSERT_EQ(run_cli("run " + s + " --out " + ref.string()).exit_code, 0);
  expect_same_outputs(ref, out);
}

}  // namespace
