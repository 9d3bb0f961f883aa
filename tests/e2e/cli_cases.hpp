#pragma once
// The bad-input suite's harness (docs/reliability.md), shared by tests/e2e/bad_input_test.cpp and
// tests/e2e/hostile_input_test.cpp: valid inputs the cases break, the real binary run on them as a
// child process, and the check that each case is refused at load time.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "../test_util.hpp"

namespace lb_test {

namespace fs = std::filesystem;

inline const std::string kBin = std::string(LB_TEST_BIN_DIR) + "/lidarbench";

struct Result {
  int exit_code = -1;
  std::string err;
};

inline Result run_cli(const std::string& args, const fs::path& dir) {
  const fs::path err = dir / "stderr.txt";
  const std::string cmd = kBin + " " + args + " >/dev/null 2>" + err.string();
  const int status = std::system(cmd.c_str());
  std::ifstream in(err);
  std::string text((std::istreambuf_iterator<char>(in)), {});
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text};
}

inline std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
    s.replace(at, from.size(), to);
  return s;
}

// ---- valid inputs the cases break -----------------------------------------------------------

inline const char* const kScenario = R"(name: bad
track: monza
start: {section: Serraglio}
duration_s: 2
seed: 7
ego: ego
target: van
vehicles:
  - name: ego
    type: quadricycle
    behaviours:
      - {at: {t_s: 0}, do: follow, target: van, time_gap_s: 1.5}
  - name: van
    type: van
    start: {offset_m: 30}
    gnss: {rate_hz: 10}
sensors:
  lidar: {model: vlp16, return_mode: strongest}
detectors: [geometric]
)";

// A 12-point clockwise ring of radius 100 m (lap 628 m).
inline const char* const kTrack = R"(name: ring
direction: clockwise
lane_count: 2
lane_width_m: 3.5
verge_left_m: 1.0
verge_right_m: 1.0
runoff_left_m: 5.0
runoff_right_m: 5.0
barrier_offset_m: 2.0
origin: {utm_zone: 32, northern: true, easting_m: 500000.0, northing_m: 5000000.0}
sections:
  - {name: North, s_from_m: 10, s_to_m: 209}
polyline:
  - [100.0, 0.0]
  - [86.6, -50.0]
  - [50.0, -86.6]
  - [0.0, -100.0]
  - [-50.0, -86.6]
  - [-86.6, -50.0]
  - [-100.0, 0.0]
  - [-86.6, 50.0]
  - [-50.0, 86.6]
  - [0.0, 100.0]
  - [50.0, 86.6]
  - [86.6, 50.0]
)";

inline const char* const kSpec = R"(name: tiny4
elevation_deg: [-3, -1, 1, 3]
vertical_offset_m: [0.001, 0.0, 0.0, -0.001]
lasers_per_firing: 1
firing_period_s: 2.304e-6
sequence_period_s: 55.296e-6
rotation_hz: {default: 10, min: 5, max: 20}
clockwise: true
min_range_m: 0.5
max_range_m: 100.0
range_resolution_m: 0.002
range_noise_sigma_m: 0.015
beam_divergence_rad: 0.003
return_modes: [strongest, last, dual]
)";

inline const char* const kPcdHeader =
    "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\nHEIGHT 1\n"
    "POINTS 2\n";
inline const char* const kPcdAscii = "DATA ascii\n1 2 3\n4 5 6\n";

inline const char* const kLabel =
    "Car 0.00 0 -1.58 587.0 173.3 614.1 200.1 1.65 1.67 3.64 -0.65 1.71 46.70 -1.59\n";
inline const char* const kCalib =
    "R0_rect: 1 0 0 0 1 0 0 0 1\nTr_velo_to_cam: 0 -1 0 0 0 0 -1 -0.08 1 0 0 -0.27\n";

inline std::string with(std::string s, const std::string& from, const std::string& to) {
  const std::size_t at = s.find(from);
  if (at == std::string::npos) throw std::logic_error("no '" + from + "' in the valid input");
  return s.replace(at, from.size(), to);
}

inline std::string le32(std::uint32_t v) {
  std::string b(4, '\0');
  for (int i = 0; i < 4; ++i) b[std::size_t(i)] = char(v >> (8 * i));
  return b;
}

// A little-endian microsecond pcap header (libpcap format) with the given link type.
inline std::string pcap_header(std::uint32_t link = 1) {
  return le32(0xA1B2C3D4u) + std::string("\x02\x00\x04\x00", 4) + le32(0) + le32(0) + le32(65535) +
         le32(link);
}

inline std::string pcap_record(std::uint32_t incl, std::size_t data_bytes) {
  return le32(1700000000u) + le32(0) + le32(incl) + le32(incl) + std::string(data_bytes, '\0');
}

// Four KITTI points (16 bytes each: float x y z intensity); all bytes zero is a valid cloud.
inline const std::string kBin16x4(64, '\0');

struct BadCase {
  std::string name;
  std::string args;  // {C}: the case folder, {D}: the output folder that must not appear
  std::vector<std::pair<std::string, std::string>> files;  // written under {C} ({C} expanded)
  std::string named_file;  // the file the message must start with, under {C}
  std::string expect;      // in the message: ":LINE: field 'F'" where there is one
};

inline void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

// Runs one case in its own folder under the temporary directory (ctest runs cases in
// parallel) and checks the bad-input rule: exit 2, one stderr line starting with
// "error: <the named file>" and holding `expect`, no output folder.
inline void expect_refused(const BadCase& c, const std::string& folder_prefix) {
  const fs::path dir = fs::temp_directory_path() / (folder_prefix + c.name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto expand = [&](const std::string& s) {
    return replace_all(replace_all(s, "{C}", dir.string()), "{D}", (dir / "out").string());
  };
  for (const auto& [name, content] : c.files) {
    fs::create_directories((dir / name).parent_path());
    std::ofstream(dir / name, std::ios::binary) << expand(content);
  }
  const Result r = run_cli(expand(c.args), dir);
  const std::string named = (dir / c.named_file).string();
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err.rfind("error: " + named, 0), 0u) << "must start with error: " << named << "\n"
                                                   << r.err;
  EXPECT_NE(r.err.find(c.expect), std::string::npos) << "expected '" << c.expect << "' in\n"
                                                     << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out")) << "output folder left behind";
  fs::remove_all(dir);
}

// ---- commands run directly (stdout and stderr kept) -------------------------------------

// The valid scenario with one text replaced; the lidar block with extra keys; the follow
// behaviour replaced; the detector list replaced.
inline std::string scenario_with(const std::string& from, const std::string& to) {
  return with(kScenario, from, to);
}
inline std::string lidar_with(const std::string& extra) {
  return scenario_with("return_mode: strongest}", "return_mode: strongest, " + extra + "}");
}
inline std::string step_with(const std::string& step) {
  return scenario_with("{at: {t_s: 0}, do: follow, target: van, time_gap_s: 1.5}", step);
}
inline std::string detectors_with(const std::string& list) {
  return scenario_with("[geometric]", list);
}

struct Output {
  int exit_code = -1;
  std::string out, err;
};

// An empty folder of its own under the temporary directory.
inline fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("lb_hostile_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

inline void write(const fs::path& p, const std::string& bytes) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << bytes;
}

// `lidarbench ARGS` run in dir (at most 120 s), its exit code, stdout and stderr.
inline Output run_in(const fs::path& dir, const std::string& args) {
  const std::string cmd = "cd " + dir.string() + " && timeout 120 " + kBin + " " + args + " >" +
                          (dir / "o.txt").string() + " 2>" + (dir / "e.txt").string();
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(dir / "o.txt"), slurp(dir / "e.txt")};
}

inline int lines(const std::string& s) {
  return static_cast<int>(std::count(s.begin(), s.end(), '\n'));
}

}  // namespace lb_test
