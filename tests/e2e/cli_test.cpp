// The lidarbench binary on bad input: one line naming the file (and line and field where there
// is one), exit code 2, and no output folder left behind.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace fs = std::filesystem;

namespace {

const std::string kBin = std::string(LB_TEST_BIN_DIR) + "/lidarbench";
const fs::path kDir = fs::temp_directory_path() / "lb_cli_test";

struct Result {
  int exit_code;
  std::string err;
};

Result run_cli(const std::string& args) {
  fs::create_directories(kDir);
  // Each ctest process has its own file (tests run in parallel).
  const fs::path err = kDir / ("stderr_" + std::to_string(::getpid()) + ".txt");
  const std::string cmd = kBin + " " + args + " >/dev/null 2>" + err.string();
  const int status = std::system(cmd.c_str());
  std::ifstream in(err);
  std::string text((std::istreambuf_iterator<char>(in)), {});
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text};
}

std::string write(const std::string& name, const std::string& text) {
  fs::create_directories(kDir);
  std::ofstream(kDir / name) << text;
  return (kDir / name).string();
}

const char* kScenario = R"(name: cli
track: monza
start: {section: Serraglio}
duration_s: 2
vehicles:
  - name: ego
    type: quadricycle
  - name: van
    start: {offset_m: 20}
)";

std::string scenario_with(const std::string& from, const std::string& to) {
  std::string s = kScenario;
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  s.replace(at, from.size(), to);
  return s;
}

struct BadScenario {
  const char* name;
  const char* from;
  const char* to;
  const char* expect;  // in the one-line message
};

class BadScenarioRun : public ::testing::TestWithParam<BadScenario> {};

TEST_P(BadScenarioRun, ExitsTwoWithOneLineAndNoOutput) {
  const BadScenario& b = GetParam();
  const std::string file = write(std::string(b.name) + ".yaml", scenario_with(b.from, b.to));
  const fs::path out = kDir / (std::string("out_") + b.name);
  fs::remove_all(out);
  const Result r = run_cli("run " + file + " --out " + out.string() + " --quiet");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(file), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(b.expect), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(out)) << "output folder left behind";
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadScenarioRun,
    ::testing::Values(
        BadScenario{"unknown_key", "duration_s: 2", "duration_s: 2\nspeed: 3", ":5: field 'speed'"},
        BadScenario{"wrong_type", "duration_s: 2", "duration_s: two", ":4: field 'duration_s'"},
        BadScenario{"negative_duration", "duration_s: 2", "duration_s: -1", "must be positive"},
        BadScenario{"unknown_section", "Serraglio", "Nowhere", "field 'start.section'"},
        BadScenario{"unknown_track", "track: monza", "track: imola", ":2: field 'track'"},
        BadScenario{"bad_type", "type: quadricycle", "type: tank", "field 'vehicles[0].type'"},
        BadScenario{"bad_lane", "{offset_m: 20}", "{offset_m: 20, lane: 9}",
                    "vehicles[1].start.lane"},
        BadScenario{"no_vehicles", "vehicles:", "cars:", "field 'vehicles'"},
        BadScenario{"bad_step", "duration_s: 2", "duration_s: 2\nstep_s: 0", "field 'step_s'"},
        BadScenario{"bad_lidar", "duration_s: 2", "duration_s: 2\nsensors: {lidar: {model: vlp99}}",
                    "vlp99"},
        BadScenario{"bad_rotation", "duration_s: 2",
                    "duration_s: 2\nsensors: {lidar: {model: vlp16, rotation_hz: 50}}",
                    "rotation_hz"},
        BadScenario{"bad_gnss", "type: quadricycle", "type: quadricycle\n    gnss: {rate_hz: -5}",
                    "gnss.rate_hz"},
        BadScenario{"bad_detector", "duration_s: 2", "duration_s: 2\ndetectors: [magic]", "magic"},
        BadScenario{"syntax", "duration_s: 2", "duration_s: [2", "YAML syntax error"}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(Cli, MissingScenarioFile) {
  const Result r = run_cli("run /nonexistent/s.yaml --out " + (kDir / "never").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("/nonexistent/s.yaml: no such file"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(kDir / "never"));
}

TEST(Cli, UsageErrorsExitTwo) {
  EXPECT_EQ(run_cli("").exit_code, 2);
  EXPECT_EQ(run_cli("frobnicate").exit_code, 2);
  EXPECT_EQ(run_cli("lidar frame --time 1").exit_code, 2);  // --out missing
  EXPECT_EQ(run_cli("run --help").exit_code, 0);
}

TEST(Cli, BadTrackFileExitsTwo) {
  const std::string track = write("bad_track.yaml", "name: x\npolyline: [[0, 0], [1, 1]]\n");
  const Result r = run_cli("track info --track " + track);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find(track), std::string::npos) << r.err;
}

TEST(Cli, LidarFrameOutsideTheScenario) {
  const std::string s = write("short.yaml", kScenario);
  const Result r =
      run_cli("lidar frame --scenario " + s + " --time 99 --out " + (kDir / "f.pcd").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("field '--time'"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(kDir / "f.pcd"));
}

TEST(Cli, NotAPcapExitsTwo) {
  const std::string f = write("not.pcap", "this is not a capture");
  const Result r = run_cli("pcap to-pcd " + f + " --out " + (kDir / "pcds").string());
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find(f), std::string::npos) << r.err;
}

}  // namespace

namespace {

// SIGINT stops a run cleanly: what was complete is kept (well-formed CSVs, no temporaries) and
// run.json stays "incomplete", marked interrupted.
TEST(Cli, InterruptedRunKeepsCompleteFilesAndIsMarkedIncomplete) {
  const fs::path out = kDir / "interrupted";
  fs::remove_all(out);
  const std::string scenario =
      std::string(LB_SOURCE_DIR) + "/scenarios/monza_serraglio_parabolica.yaml";
  const fs::path err = kDir / ("interrupt_" + std::to_string(::getpid()) + ".txt");
  const std::string cmd = "(" + kBin + " run " + scenario + " --out " + out.string() +
                          " --quiet >/dev/null 2>" + err.string() +
                          " & pid=$!; sleep 5; kill -INT $pid; wait $pid; exit $?)";
  const int status = std::system(cmd.c_str());
  std::ifstream err_in(err);
  const Result r{WIFEXITED(status) ? WEXITSTATUS(status) : -1,
                 std::string((std::istreambuf_iterator<char>(err_in)), {})};
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("interrupted"), std::string::npos) << r.err;
  std::ifstream info(out / "run.json");
  const std::string json((std::istreambuf_iterator<char>(info)), {});
  EXPECT_NE(json.find("\"status\": \"incomplete\""), std::string::npos) << json;
  EXPECT_NE(json.find("\"interrupted\": true"), std::string::npos) << json;
  std::ifstream traj(out / "trajectories.csv");
  std::string line, last;
  std::getline(traj, line);
  EXPECT_EQ(line, "t_s,vehicle,x_m,y_m,z_m,yaw_rad,speed_mps,lane,s_m");
  int rows = 0;
  while (std::getline(traj, line)) last = line, ++rows;
  EXPECT_GE(rows, 2);  // at least the state after insertion
  EXPECT_EQ(std::count(last.begin(), last.end(), ','), 8) << last;  // no half-written row
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

}  // namespace
