// Hostile input (issue 26, findings 1-8): values each loader must refuse at load time (exit 2,
// one line naming file, line and field, nothing written), resource limits derived from one
// buffer's budget (docs/reliability.md, "Resource limits"), pcap edges. Signals and checkpoints:
// tests/e2e/run_interrupt_test.cpp; `validate`: tests/e2e/validate_test.cpp; the harness:
// tests/e2e/cli_cases.hpp.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <lb/core/error.hpp>
#include <lb/formats/cloud_io.hpp>
#include <lb/formats/pcap.hpp>
#include <lb/replay/replay.hpp>
#include <lb/runner/run_folder.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../../runner/src/checkpoint.hpp"
#include "../test_util.hpp"
#include "cli_cases.hpp"

namespace {

using namespace lb_test;  // NOLINT: the suite's harness (tests/e2e/cli_cases.hpp)

BadCase scenario(const std::string& name, const std::string& text, const std::string& expect) {
  return {
      "scenario_" + name, "run {C}/s.yaml --out {D} --quiet", {{"s.yaml", text}}, "s.yaml", expect};
}

BadCase sensor(const std::string& name, const std::string& text, const std::string& expect) {
  return {"sensor_" + name,
          "detect {C}/c.pcd --sensor {C}/l.yaml --detector geometric --out {D}",
          {{"c.pcd", std::string(kPcdHeader) + "DATA ascii\n1 2 3\n4 5 6\n"}, {"l.yaml", text}},
          "l.yaml",
          expect};
}

const char* kDataset =
    "track: monza\nsplits:\n  - {name: train, scenes: 1, seed: 1, sections: [\"Biassono\"]}\n"
    "scene:\n  min_actors: 2\n  max_actors: 4\nlidar:\n  model: vlp16\n  seed: 5\ngrid:\n"
    "  cells: 8192\n  range_m: 20.0\n";

std::vector<BadCase> crash_and_memory_cases() {
  const std::string pcd = kPcdHeader;
  return {
      // 1. crashes: Embree's ray validity assert (SIGABRT); TBB's teardown (SIGSEGV).
      scenario("mount_nan", lidar_with("mount: {x_m: .nan}"),
               ":18: field 'sensors.lidar.mount.x_m': must be a finite number"),
      sensor("azimuth_offset_nan",
             with(kSpec,
                  "vertical_offset_m:", "azimuth_offset_deg: [.nan, 0, 0, 0]\nvertical_offset_m:"),
             ":3: field 'azimuth_offset_deg': must be a finite number"),
      sensor("vertical_offset_1e300", with(kSpec, "[0.001, 0.0, 0.0, -0.001]", "[1e300, 0, 0, 0]"),
             ":3: field 'vertical_offset_m': offsets must be in [-1, 1] m"),
      scenario("fcnn_threads_100000", detectors_with("[{name: fcnn, params: {threads: 100000}}]"),
               ":19: field 'detectors': threads: 100000 outside [0, 256]"),
      // 2. memory without bound.
      {"pcd_compressed_claims_4gb",
       "detect {C}/c.pcd --detector geometric --out {D}",
       {{"c.pcd", pcd + "DATA binary_compressed\n" + le32(300) + le32(0xFFFFFFF0u) +
                      std::string(300, '\x1f')}},
       "c.pcd",
       ":9: field 'DATA': binary_compressed claims 4294967280 uncompressed bytes"},
      scenario(
          "geometric_grid_over_budget",
          detectors_with("[{name: geometric, params: {cell_size_m: 0.01, grid_range_m: 300}}]"),
          ":19: field 'detectors': cell_size_m: 0.010000 m over grid_range_m 300.000000 m is "
          "60001 x 60001 cells, over the 2048 MiB budget"),
      scenario("fcnn_grid_32000", detectors_with("[{name: fcnn, params: {grid: 32000}}]"),
               ":19: field 'detectors': grid: 32000 cells a side need"),
      {"dataset_grid_8192",
       "dataset --config {C}/d.yaml --out {D}",
       {{"d.yaml", kDataset}},
       "d.yaml",
       ":11: field 'grid.cells': grid: 8192 cells a side need 44800 MiB of network activations, "
       "over the 2048 MiB budget of one buffer (at most 1728)"},
      sensor("sequences_per_revolution_1e6",
             with(kSpec, "sequence_period_s: 55.296e-6", "sequences_per_revolution: 1000000"),
             ":6: field 'sequences_per_revolution': gives 80000000 rays a second, over the limit "
             "of 4000000"),
      sensor(
          "firing_0_sequence_1e_minus_9",
          with(with(kSpec, "firing_period_s: 2.304e-6", "firing_period_s: 0"), "55.296e-6", "1e-9"),
          ":6: field 'sequence_period_s': gives 4000000000 rays a second"),
      scenario("yaml_over_32_mib",
               std::string(kScenario) + "# " + std::string(33u << 20, 'x') + "\n",
               ": larger than 32 MiB (the limit of a YAML file)"),
  };
}

std::vector<BadCase> path_and_sumo_cases() {
  return {
      // 3. the name is a folder under the output folder.
      scenario("name_climbs_out", scenario_with("name: bad", "name: ../../../x"),
               ":1: field 'name': must not start with '.' or '-'"),
      scenario("name_dot_dot", scenario_with("name: bad", "name: \"..\""), ":1: field 'name'"),
      scenario("name_with_slash", scenario_with("name: bad", "name: a/b"),
               ":1: field 'name': '/' is not allowed"),
      {"ci_member_name_climbs_out",
       "ci {C}/suite --out {D}",
       {{"suite/a.yaml", scenario_with("name: bad", "name: ../escape")}},
       "suite/a.yaml",
       ":1: field 'name'"},
      // 4. what SUMO refused at run time (exit 1, a failed folder).
      scenario("step_1e_minus_9", scenario_with("seed: 7", "seed: 7\nstep_s: 1e-9"),
               ":6: field 'step_s': must be in [0.001, 1] s"),
      scenario("start_speed_1e6", scenario_with("{offset_m: 30}", "{offset_m: 30, speed_mps: 1e6}"),
               ":15: field 'vehicles[1].start.speed_mps': must be at most 150 m/s"),
      scenario("length_inf", scenario_with("type: van\n", "type: van\n    length_m: .inf\n"),
               ":15: field 'vehicles[1].length_m': must be a finite number"),
      scenario("start_offset_inf", scenario_with("offset_m: 30", "offset_m: .inf"),
               ":15: field 'vehicles[1].start.offset_m': must be a finite number"),
      scenario("start_s_nan", scenario_with("{section: Serraglio}", "{s_m: .nan}"),
               ":3: field 'start.s_m': must be a finite number"),
      scenario("lane_change_duration_inf",
               scenario_with("seed: 7", "seed: 7\nlane_change_duration_s: .inf"),
               ":6: field 'lane_change_duration_s': must be a finite number"),
  };
}

std::vector<BadCase> nonsense_cases() {
  return {
      // 5. nonsense that ran with exit 0.
      scenario("duration_inf", scenario_with("duration_s: 2", "duration_s: .inf"),
               ":4: field 'duration_s': must be a finite number"),
      scenario("duration_1e12", scenario_with("duration_s: 2", "duration_s: 1e12"),
               ":4: field 'duration_s': must be at most 86400 s (a day)"),
      scenario("time_gap_nan", scenario_with("time_gap_s: 1.5", "time_gap_s: .nan"),
               ":12: field 'vehicles[0].behaviours[0].time_gap_s': must be a finite number"),
      scenario("cruise_speed_nan", step_with("{at: {t_s: 0}, do: cruise, speed_mps: .nan}"),
               ":12: field 'vehicles[0].behaviours[0].speed_mps': must be a finite number"),
      scenario("t_s_nan", scenario_with("t_s: 0", "t_s: .nan"),
               ":12: field 'vehicles[0].behaviours[0].at.t_s': must be a finite number"),
      scenario("offset_1e300", scenario_with("offset_m: 30", "offset_m: 1e300"),
               ":15: field 'vehicles[1].start.offset_m': more than one lap (5790.88 m)"),
      scenario("target_is_ego", scenario_with("target: van\nvehicles", "target: ego\nvehicles"),
               ":7: field 'target': must not be the ego ('ego')"),
      scenario("change_lane_minus_7", step_with("{at: {t_s: 0}, do: change_lane, lane: -7}"),
               ":12: field 'vehicles[0].behaviours[0].lane': must be -1 (keep) or in [0, 2]: the "
               "track has 3 lanes"),
      scenario("lateral_accel_negative",
               scenario_with("seed: 7", "seed: 7\nlateral_accel_mps2: -5"),
               ":6: field 'lateral_accel_mps2': must be positive"),
      scenario("mount_1e9_high", lidar_with("mount: {z_m: 1e9, height_above_ground_m: 1.5}"),
               ":18: field 'sensors.lidar.mount.z_m': must be in"),
      sensor("rotation_min_1e_minus_6", with(kSpec, "min: 5", "min: 1e-6"),
             ":7: field 'rotation_hz.min': must be in"),
      sensor("sequence_period_1e_minus_300",
             with(with(kSpec, "firing_period_s: 2.304e-6", "firing_period_s: 0"), "55.296e-6",
                  "1e-300"),
             ":6: field 'sequence_period_s': gives 1000000000000000000 rays a second"),
      scenario("time_trigger_goes_back",
               step_with("{at: {t_s: 1}, do: follow, target: van}\n      - {at: {t_s: 0.5}, do: "
                         "cruise}"),
               ":13: field 'vehicles[0].behaviours[1].at.t_s': goes back in time"),
      // 6. errors that came late or wrong.
      scenario("duplicate_detector", detectors_with("[geometric, geometric]"),
               ":19: field 'detectors[1]': duplicate detector name 'geometric'"),
      scenario("invalid_utf8", scenario_with("seed: 7", "seed: 7  # caf\xe9"),
               ":5: not valid UTF-8 text"),
      scenario("utf16", std::string("\xFF\xFE", 2) + kScenario, ":1: UTF-16 text"),
      {"study_base_is_itself",
       "sweep {C}/study.yaml --out {D}",
       {{"study.yaml", "name: bad\nbase: study.yaml\n"}},
       "study.yaml",
       ":2: field 'base': names the study itself"},
      {"scenario_garbage_onnx",
       "run {C}/s.yaml --out {D} --quiet",
       {{"s.yaml", detectors_with("[{name: fcnn, params: {model: g.onnx}}]")},
        {"g.onnx", "not a network\n"}},
       "s.yaml",
       ":19: field 'detectors': "},
      {"report_of_a_non_run_folder",
       "report {C}/notrun",
       {{"notrun/notes.txt", "x"}},
       "notrun",
       ": field 'DIR': not a run folder (no results.json)"},
      // 7. a capture without one valid packet.
      {"pcap_no_valid_packet",
       "pcap to-pcd {C}/c.pcap --out {D}",
       {{"c.pcap", pcap_header() + pcap_record(60, 60)}},
       "c.pcap",
       ": no valid VLP-16 data packet (1 skipped, 0 position packets)"},
  };
}

std::vector<BadCase> hostile_cases() {
  std::vector<BadCase> all = crash_and_memory_cases();
  for (auto* part : {&path_and_sumo_cases, &nonsense_cases})
    for (BadCase& c : (*part)()) all.push_back(std::move(c));
  return all;
}

class HostileInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(HostileInput, ExitsTwoWithOneLineNamingTheFileAndNoOutput) {
  expect_refused(GetParam(), "lb_hostile_");
}

INSTANTIATE_TEST_SUITE_P(Files, HostileInput, ::testing::ValuesIn(hostile_cases()),
                         [](const auto& info) { return info.param.name; });

TEST(HostileCli, RunThreadsOverTheLimitIsAUsageError) {
  const fs::path dir = fresh_dir("threads");
  write(dir / "s.yaml", kScenario);
  const Output r = run_in(dir, "run s.yaml --out out --threads 100000 --quiet");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--threads"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(HostileCli, ShardBeyondUnsignedLongIsOneLineNamingTheOption) {
  const fs::path dir = fresh_dir("shard");
  write(dir / "base.yaml", kScenario);
  write(dir / "study.yaml", "name: bad\nbase: base.yaml\naxes:\n  seed: [1, 2]\n");
  const Output r = run_in(dir, "sweep study.yaml --shard 1/99999999999999999999 --out out");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err,
            "error: lidarbench sweep: field '--shard': '1/99999999999999999999' is not K/N with 0 "
            "<= K < N\n");
  EXPECT_FALSE(fs::exists(dir / "out"));
}

// Finding 8: --count reads the study file alone; at 10,000 points it loaded every point's
// scenario (~50 ms each, minutes in all).
TEST(HostileCli, CountOfTenThousandPointsIsCheap) {
  const fs::path dir = fresh_dir("count");
  write(dir / "base.yaml", kScenario);
  write(dir / "study.yaml",
        "name: big\nbase: base.yaml\naxes:\n  seed: {from: 1, to: 100, step: 1}\n"
        "  duration_s: {from: 1, to: 10.9, step: 0.1}\n");
  const auto t0 = std::chrono::steady_clock::now();
  const Output r = run_in(dir, "sweep study.yaml --count");
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "10000\n");
  EXPECT_LT(s, 20.0) << "counting took " << s << " s";
  // The study file's own checks still hold.
  write(dir / "bad.yaml", "name: big\nbase: nowhere.yaml\n");
  const Output bad = run_in(dir, "sweep bad.yaml --count");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("bad.yaml:2: field 'base': no such file"), std::string::npos) << bad.err;
}

// A degenerate cloud (every point in one place): each ground segment's RANSAC fails, and
// PCL printed one line per failure (1,000 lines for one frame).
TEST(HostileCli, DegenerateKittiFramePrintsNoPclLines) {
  const fs::path dir = fresh_dir("degenerate");
  std::string bin;
  for (int i = 0; i < 2000; ++i) {
    const float p[4] = {5.0f, 1.0f, -1.0f, 0.5f};
    bin.append(reinterpret_cast<const char*>(p), sizeof p);
  }
  write(dir / "000000.bin", bin);
  const Output r = run_in(dir, "detect 000000.bin --detector geometric --out out");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err.find("pcl::"), std::string::npos) << r.err.substr(0, 400);
  EXPECT_LE(lines(r.err), 2) << r.err.substr(0, 400);
}

// The size check must keep real binary_compressed files: the corpus seed (literal-only LZF,
// fuzz/make_corpus.py) reads back its four points.
TEST(HostilePcd, CompressedSizesThatMatchAreRead) {
  const fs::path good = fs::path(LB_SOURCE_DIR) / "fuzz/corpus/pcd/compressed.pcd";
  lb::check_pcd_header(good);
  const lb::LidarFrame f = lb::read_pcd(good);
  ASSERT_EQ(f.points.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_FLOAT_EQ(f.points[std::size_t(i)].x, 1.0f + float(i));
    EXPECT_FLOAT_EQ(f.points[std::size_t(i)].y, -0.5f * float(i));
  }
  EXPECT_THROW(
      lb::check_pcd_header(fs::path(LB_SOURCE_DIR) / "fuzz/corpus/pcd/compressed_claims_4g.pcd"),
      lb::ConfigError);
}

// ---- pcap to-pcd edges ----------------------------------------------------------------------

// One pcap record holding one VLP-16 data packet (all blocks at `azimuth_cdeg`); laser ids
// 0 and 1 of every block's first sequence return at 10 m when `with_returns`.
std::string vlp16_record(std::uint16_t azimuth_cdeg, bool with_returns = false) {
  std::vector<std::uint8_t> payload(1206, 0);
  for (int b = 0; b < 12; ++b) {
    std::uint8_t* block = payload.data() + std::size_t(b) * 100;
    block[0] = 0xFF;
    block[1] = 0xEE;
    block[2] = std::uint8_t(azimuth_cdeg);
    block[3] = std::uint8_t(azimuth_cdeg >> 8);
    for (int laser = 0; with_returns && laser < 2; ++laser) {
      block[4 + 3 * laser] = 5000 & 0xFF;  // 5000 x 2 mm
      block[5 + 3 * laser] = 5000 >> 8;
      block[6 + 3 * laser] = std::uint8_t(40 + laser);  // reflectivity
    }
  }
  payload[1204] = 0x37;
  payload[1205] = 0x22;
  const std::vector<std::uint8_t> frame =
      lb::make_udp_frame(payload.data(), payload.size(), 2368, 2368, 0xC0A801C9u);
  const auto n = static_cast<std::uint32_t>(frame.size());
  return le32(1700000000u) + le32(0) + le32(n) + le32(n) + std::string(frame.begin(), frame.end());
}

TEST(HostilePcap, Azimuth65535IsSkippedWithAWarningOnStderr) {
  const fs::path dir = fresh_dir("azimuth");
  write(dir / "c.pcap", pcap_header() + vlp16_record(65535) + vlp16_record(65535));
  const Output r = run_in(dir, "pcap to-pcd c.pcap --out out");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.out, "");  // warnings are not the command's output
  EXPECT_NE(r.err.find("azimuth 65535 is over 35999"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("error: c.pcap: no valid VLP-16 data packet (2 skipped"), std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(HostilePcap, ValidAzimuthsStillDecode) {
  const fs::path dir = fresh_dir("azimuth_ok");
  write(dir / "c.pcap", pcap_header() + vlp16_record(35999) + vlp16_record(100));
  const Output r = run_in(dir, "pcap to-pcd c.pcap --out out --include-partial");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err, "");
}

// A decoded capture holds what a VLP-16 sends: no ground-truth labels; rings by elevation with
// the laser id beside them (laser 0 = -15 deg is ring 0, laser 1 = +1 deg is ring 8).
TEST(HostilePcap, ToPcdWritesOnlyWhatACaptureHolds) {
  const fs::path dir = fresh_dir("pcap_fields");
  write(dir / "c.pcap", pcap_header() + vlp16_record(35999, true) + vlp16_record(100, true));
  const Output r = run_in(dir, "pcap to-pcd c.pcap --out out --include-partial");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string pcd = slurp(dir / "out" / "000000.pcd");
  EXPECT_NE(pcd.find("\nFIELDS x y z intensity ring time laser_id\nSIZE 4 4 4 4 2 4 2\n"
                     "TYPE F F F F U F U\n"),
            std::string::npos)
      << pcd.substr(0, 300);
  const std::size_t data = pcd.find("DATA binary\n");
  ASSERT_NE(data, std::string::npos);
  const std::string bytes = pcd.substr(data + 12);
  ASSERT_EQ(bytes.size(), 24u * 24u);  // 12 blocks x 2 lasers, 24-byte points
  for (std::size_t i = 0; i < 24; ++i) {
    std::uint16_t ring = 0, laser = 0;
    float intensity = 0;
    std::memcpy(&intensity, bytes.data() + i * 24 + 12, 4);
    std::memcpy(&ring, bytes.data() + i * 24 + 16, 2);
    std::memcpy(&laser, bytes.data() + i * 24 + 22, 2);
    EXPECT_EQ(laser, i % 2);
    EXPECT_EQ(ring, laser == 0 ? 0 : 8);
    EXPECT_EQ(intensity, 40.0f + float(laser));
  }
}

TEST(HostilePcap, NonEmptyOutputFolderIsRefused) {
  const fs::path dir = fresh_dir("pcap_out");
  write(dir / "c.pcap", pcap_header() + vlp16_record(35999) + vlp16_record(100));
  write(dir / "out" / "mine.txt", "keep");
  const Output r = run_in(dir, "pcap to-pcd c.pcap --out out --include-partial");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err, "error: out: field '--out': exists and is not an empty folder\n");
  EXPECT_EQ(slurp(dir / "out" / "mine.txt"), "keep");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir / "out"), fs::directory_iterator()), 1);
}

TEST(HostilePcap, FifoIsRefusedInsteadOfBlocking) {
  const fs::path dir = fresh_dir("fifo");
  ASSERT_EQ(::mkfifo((dir / "c.pcap").c_str(), 0600), 0);
  const Output r = run_in(dir, "pcap to-pcd c.pcap --out out");
  EXPECT_EQ(r.exit_code, 2) << r.err;  // timeout(1) would give 124
  EXPECT_EQ(r.err, "error: c.pcap: not a regular file (a capture is read from a file)\n");
  EXPECT_FALSE(fs::exists(dir / "out"));
}

}  // namespace
