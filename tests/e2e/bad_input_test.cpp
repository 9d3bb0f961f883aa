// The bad-input suite (docs/reliability.md): malformed files of every kind the binary reads, each
// run through the real `lidarbench` binary. Every case must fail at load time with exit code 2,
// exactly one stderr line "error: FILE[:LINE][: field 'F']: why" naming the bad file, and no
// output folder left behind. tests/e2e/cli_test.cpp has further scenario cases (not repeated here).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <lb/core/error.hpp>
#include <lb/detectors/detector.hpp>
#include <lb/formats/cloud_io.hpp>
#include <lb/replay/replay.hpp>
#include <string>
#include <utility>
#include <vector>

#include "cli_cases.hpp"

namespace fs = std::filesystem;

namespace {

using namespace lb_test;  // NOLINT: the suite's harness (tests/e2e/cli_cases.hpp)

BadCase scenario(const std::string& name, const std::string& text, const std::string& expect) {
  return {
      "scenario_" + name, "run {C}/s.yaml --out {D} --quiet", {{"s.yaml", text}}, "s.yaml", expect};
}

// The track through a scenario that names it by path (the output folder must not appear).
BadCase track(const std::string& name, const std::string& text, const std::string& expect) {
  const std::string s =
      with(with(kScenario, "track: monza", "track: {C}/t.yaml"), "Serraglio", "North");
  return {"track_" + name,
          "run {C}/s.yaml --out {D} --quiet",
          {{"s.yaml", s}, {"t.yaml", text}},
          "t.yaml",
          expect};
}

BadCase sensor(const std::string& name, const std::string& text, const std::string& expect) {
  return {"sensor_" + name,
          "detect {C}/c.pcd --sensor {C}/l.yaml --detector geometric --out {D}",
          {{"c.pcd", std::string(kPcdHeader) + kPcdAscii}, {"l.yaml", text}},
          "l.yaml",
          expect};
}

BadCase cloud(const std::string& name, const std::string& file, const std::string& bytes,
              const std::string& expect) {
  return {name,
          "detect {C}/" + file + " --detector geometric --out {D}",
          {{file, bytes}},
          file,
          expect};
}

BadCase pcap_to_pcd(const std::string& name, const std::string& bytes, const std::string& expect) {
  return {
      "pcap_" + name, "pcap to-pcd {C}/c.pcap --out {D}", {{"c.pcap", bytes}}, "c.pcap", expect};
}

// A labelled replay: the bad file is label_2/000000.txt or calib/000000.txt.
BadCase kitti(const std::string& name, const std::string& label, const std::string& calib,
              const std::string& named, const std::string& expect) {
  return {"kitti_" + name,
          "detect {C}/000000.bin --labels {C}/label_2 --calib {C}/calib --detector geometric "
          "--out {D}",
          {{"000000.bin", kBin16x4}, {"label_2/000000.txt", label}, {"calib/000000.txt", calib}},
          named,
          expect};
}

// A study over the scenario above (base.yaml beside it); every point is validated at load.
const char* kStudy = "name: bad\nbase: base.yaml\naxes:\n  seed: [1, 2]\n";

BadCase study(const std::string& name, const std::string& text, const std::string& expect) {
  return {"study_" + name,
          "sweep {C}/study.yaml --out {D}",
          {{"study.yaml", text}, {"base.yaml", kScenario}},
          "study.yaml",
          expect};
}

// A hand-made run folder with no frames (what `lidarbench eval` reads before the detections).
const char* kRunFrames =
    R"({"ego": "ego", "target": "van", "frames_format": "none", "frames": [],
  "mount": {"height_above_ground_m": 1.5,
            "T_vehicle_sensor": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 1.5, 0, 0, 0, 1]}})";
const char* kGtHeader =
    "frame,actor_id,name,class,sensor_x_m,sensor_y_m,sensor_z_m,sensor_yaw_rad,length_m,"
    "width_m,height_m,n_points\n";
const char* kDetHeader =
    "frame,id,x_m,y_m,z_m,length_m,width_m,height_m,yaw_rad,class,confidence\n";
const char* kDetRow = "0,1,12.5,-0.3,-0.9,4.2,1.8,1.6,0.05,small_motor,0.9\n";

BadCase detections(const std::string& name, const std::string& file, const std::string& text,
                   const std::string& expect) {
  const bool csv = file == "det.csv";
  return {"detections_" + name,
          "eval {C}/run --detections {C}/" + (csv ? file : std::string("det")) + " --format " +
              (csv ? "csv" : "kitti") + " --out {D}",
          {{"run/lidar_frames.json", kRunFrames}, {"run/gt.csv", kGtHeader}, {file, text}},
          file,
          expect};
}

// "geometric, geometric_lshape, ...": the registry's names, as the loader lists them.
std::string builtin_detectors() {
  std::string out;
  for (const std::string& n : lb::detector_registry().names()) out += (out.empty() ? "" : ", ") + n;
  return out;
}

std::vector<BadCase> bad_cases() {
  const std::string pcd = kPcdHeader;
  const std::string pcd_big =
      with(with(pcd, "WIDTH 2", "WIDTH 4000000000"), "POINTS 2", "POINTS 4000000000");
  return {
      scenario("not_a_mapping", "- a\n- b\n", ":1: field '(top level)': expected a mapping"),
      scenario("empty_file", "", "field '(top level)': expected a mapping"),
      scenario("unknown_ego", with(kScenario, "ego: ego", "ego: nobody"),
               ":6: field 'ego': no vehicle named 'nobody'"),
      scenario("vehicle_unknown_key", with(kScenario, "type: van", "type: van\n    colour: red"),
               ":15: field 'vehicles[1].colour': unknown key (known: accel_mps2, behaviours, "
               "decel_mps2, gnss, height_m, length_m, max_speed_mps, name, start, type, "
               "width_m)\n"),
      scenario("unknown_behaviour", with(kScenario, "do: follow", "do: fly"),
               ":12: field 'vehicles[0].behaviours[0].do': unknown behaviour 'fly' (cruise, "
               "follow, overtake, let_overtake, side_by_side, change_lane)\n"),
      // Every unknown name lists the valid ones (issue 26, item 12).
      scenario("unknown_trigger", with(kScenario, "{t_s: 0}", "{t_sec: 0}"),
               ":12: field 'vehicles[0].behaviours[0].at.t_sec': unknown key (known: "
               "gap_above_m, gap_below_m, s_m, t_s)\n"),
      scenario("unknown_section", with(kScenario, "section: Serraglio", "section: Nowhere"),
               ":3: field 'start.section': no section 'Nowhere' on track 'monza' (sections: Main "
               "straight, Rettifilo, Biassono, Roggia, Lesmo 1, Lesmo 2, Serraglio, Curva del "
               "Serraglio, Ascari, Parabolica)\n"),
      scenario("unknown_track", with(kScenario, "track: monza", "track: imola"),
               ":2: field 'track': no track 'imola' (tracks: monza; or a track file path)\n"),
      scenario(
          "unknown_lidar_model", with(kScenario, "model: vlp16", "model: vlp17"),
          ":18: field 'sensors.lidar.model': cannot load 'vlp17': " + std::string(LB_SOURCE_DIR) +
              "/sensors/models/vlp17.yaml: no such model (models: hdl32e, hdl64e, os1_64, "
              "vlp16; or a spec file path)\n"),
      scenario("unknown_detector", with(kScenario, "[geometric]", "[geometrik]"),
               ":19: field 'detectors': unknown detector 'geometrik' (built in: " +
                   builtin_detectors() + "; or plugin: FILE)\n"),
      scenario("unknown_vehicle_type", with(kScenario, "type: van", "type: bus"),
               ":14: field 'vehicles[1].type': unknown vehicle type 'bus' (quadricycle, van, "
               "car, truck)\n"),
      scenario("mcap_without_frames", std::string(kScenario) + "outputs: {mcap: true}\n",
               ":20: field 'outputs.mcap': needs outputs.frames: pcd or bin"),
      scenario("negative_seed", with(kScenario, "seed: 7", "seed: -3"), ":5: field 'seed'"),
      scenario("detectors_not_a_list", with(kScenario, "[geometric]", "5"),
               ":19: field 'detectors': expected a list"),
      scenario("assertion_without_bound",
               std::string(kScenario) + "assertions:\n  - {detector: geometric, metric: recall}\n",
               ":21: field 'assertions[0]': needs at least one of min, max, max_abs"),
      scenario("assertion_metric_typo",
               std::string(kScenario) +
                   "assertions:\n  - {detector: geometric, metric: availabilty, min: 0.9}\n",
               ":21: field 'assertions[0].metric': no metric 'availabilty': no 'availabilty' "
               "(valid: availability,"),
      scenario(
          "assertion_unknown_detector",
          std::string(kScenario) + "assertions:\n  - {detector: fcnn, metric: recall, min: 0.9}\n",
          ":21: field 'assertions[0].detector': no detector 'fcnn' in this scenario"),
      scenario("negative_time_gap", with(kScenario, "time_gap_s: 1.5", "time_gap_s: -1"),
               ":12: field 'vehicles[0].behaviours[0].time_gap_s': must not be negative"),
      scenario("duplicate_vehicle", with(kScenario, "- name: van", "- name: ego"),
               "field 'vehicles': duplicate vehicle name 'ego'"),
      scenario("gnss_initial_state", with(kScenario, "rate_hz: 10", "initial_state: perfect"),
               ":16: field 'vehicles[1].gnss.initial_state'"),
      scenario("lidar_return_mode", with(kScenario, "return_mode: strongest", "return_mode: first"),
               ":18: field 'sensors.lidar.return_mode': 'first' is not strongest, last or dual"),
      // Sensor faults (issue 25, item 3).
      scenario("lidar_dead_ring_out_of_range",
               with(kScenario, "return_mode: strongest", "faults: {dead_rings: [2, 16]}"),
               ":18: field 'sensors.lidar.faults.dead_rings': ring 16 is not in [0, 15] (0 = the "
               "lowest beam)\n"),
      scenario("lidar_window_transmission",
               with(kScenario, "return_mode: strongest", "faults: {window_transmission: 1.5}"),
               ":18: field 'sensors.lidar.faults.window_transmission': must be in [0"),
      scenario("lidar_ring_gain_count",
               with(kScenario, "return_mode: strongest", "faults: {ring_gain: [1, 2]}"),
               ":18: field 'sensors.lidar.faults.ring_gain': needs 16 gains, one per ring\n"),
      scenario("lidar_empty_sector",
               with(kScenario, "return_mode: strongest",
                    "faults: {blocked_sector: {from_deg: 10, to_deg: -350}}"),
               ":18: field 'sensors.lidar.faults.blocked_sector.to_deg': the same direction as "
               "from_deg: an empty sector\n"),
      scenario("weather_visibility", std::string(kScenario) + "weather: {visibility_m: 5}\n",
               ":20: field 'weather.visibility_m': must be in [10"),
      scenario("weather_unknown_key", std::string(kScenario) + "weather: {snow_mmph: 5}\n",
               ":20: field 'weather.snow_mmph': unknown key (known: rain_rate_mmph, "
               "spray, visibility_m, wet_road)\n"),
      scenario("weather_negative_rain", std::string(kScenario) + "weather: {rain_rate_mmph: -1}\n",
               ":20: field 'weather.rain_rate_mmph': must be in [0"),
      scenario("weather_spray_dry_road",
               std::string(kScenario) + "weather: {spray: {enabled: true}}\n",
               ":20: field 'weather.spray': spray needs a wet road: set weather.wet_road: true\n"),
      scenario("weather_spray_drop_size",
               std::string(kScenario) +
                   "weather: {wet_road: true, spray: {enabled: true, mean_drop_mm: -0.3}}\n",
               ":20: field 'weather.spray.mean_drop_mm': must be in [0.05"),
      scenario("world_tree_rows", std::string(kScenario) + "world: {vegetation: {tree_rows: 9}}\n",
               ":20: field 'world.vegetation.tree_rows': must be in [0, 8]\n"),
      scenario("world_pass_probability",
               std::string(kScenario) + "world: {catch_fences: {pass_probability: 1.5}}\n",
               ":20: field 'world.catch_fences.pass_probability': must be in [0"),
      scenario("world_unknown_key", std::string(kScenario) + "world: {trees: false}\n",
               ":20: field 'world.trees': unknown key (known: buildings, catch_fences, "
               "marshal_posts, overpass, poles, runoff, seed, signs, vegetation)\n"),
      scenario("complex_key", std::string(kScenario) + "? [a, b]\n: 1\n",
               ":20: field '(top level)': keys must be plain names"),
      scenario("complex_detector_param_key",
               with(kScenario, "[geometric]", "[{name: geometric, params: {? [a]: 1}}]"),
               ":19: field 'detectors[0].params': keys must be plain names"),
      track("three_points",
            std::string(kTrack).substr(0, std::string(kTrack).find("polyline:")) +
                "polyline:\n  - [0, 0]\n  - [10, 0]\n  - [10, 10]\n",
            ":13: field 'polyline': needs at least 4 points, has 3"),
      track("zero_lane_width", with(kTrack, "lane_width_m: 3.5", "lane_width_m: 0"),
            ":4: field 'lane_width_m': must be positive"),
      track("utm_zone_61", with(kTrack, "utm_zone: 32", "utm_zone: 61"),
            ":10: field 'origin.utm_zone': must be in [1"),
      track("section_reversed", with(kTrack, "s_from_m: 10", "s_from_m: 300"),
            ":12: field 'sections[0].s_to_m': must be greater than s_from_m"),
      track("direction_mismatch",
            with(kTrack, "direction: clockwise", "direction: counter-clockwise"),
            ":2: field 'direction'"),
      track("zero_lanes", with(kTrack, "lane_count: 2", "lane_count: 0"),
            ":3: field 'lane_count': must be at least 1"),
      track("point_not_numbers", with(kTrack, "[100.0, 0.0]", "[100.0, abc]"),
            ":14: field 'polyline[0]': wrong type"),
      track("point_at_1e300_m", with(kTrack, "[100.0, 0.0]", "[1e300, 0.0]"),
            ":13: field 'polyline': the closed polyline is"),
      track("easting_outside_utm", with(kTrack, "easting_m: 500000.0", "easting_m: 1e308"),
            ":10: field 'origin.easting_m': must be in"),
      track("northing_outside_utm", with(kTrack, "northing_m: 5000000.0", "northing_m: -1e9"),
            ":10: field 'origin.northing_m': must be in"),
      sensor("offsets_per_laser", with(kSpec, "[0.001, 0.0, 0.0, -0.001]", "[0.001, 0.0]"),
             ":3: field 'vertical_offset_m': needs 4 values, one per laser"),
      sensor("negative_max_range", with(kSpec, "max_range_m: 100.0", "max_range_m: -5"),
             ":10: field 'max_range_m': must be in"),
      sensor("rotation_min_above_max", with(kSpec, "min: 5, max: 20", "min: 25, max: 20"),
             ":7: field 'rotation_hz.max'"),
      {"detect_config_complex_param_key",
       "detect {C}/c.pcd --config {C}/d.yaml --out {D}",
       {{"c.pcd", std::string(kPcdHeader) + kPcdAscii},
        {"d.yaml", "detector:\n  name: geometric\n  params:\n    ? [a]\n    : 1\n"}},
       "d.yaml",
       ":4: field 'detector.params': keys must be plain names"},
      sensor("unknown_key", with(kSpec, "clockwise: true", "clockwise: true\ncolour: red"),
             ":9: field 'colour': unknown key"),
      study("unknown_key", std::string(kStudy) + "colour: red\n",
            ":5: field 'colour': unknown key"),
      study("empty_axis", with(kStudy, "[1, 2]", "[]"), ":4: field 'axes.seed': empty list"),
      study("zero_step", with(kStudy, "[1, 2]", "{from: 1, to: 2, step: 0}"), "must be positive"),
      study("value_fails_the_scenario", with(kStudy, "seed: [1, 2]", "duration_s: [2, -1]"),
            ":4: field 'axes.duration_s': value -1"),
      study("missing_base", with(kStudy, "base.yaml", "nowhere.yaml"),
            ":2: field 'base': no such file"),
      study("name_axis", with(kStudy, "seed: [1, 2]", "name: [a, b]"),
            "the sweep sets each point's name"),
      detections("csv_header", "det.csv", "frame,id\n" + std::string(kDetRow),
                 ":1: field 'header'"),
      detections("csv_not_a_number", "det.csv", kDetHeader + with(kDetRow, "12.5", "abc"),
                 ":2: field 'x_m': not a number"),
      detections("csv_confidence", "det.csv", kDetHeader + with(kDetRow, ",0.9\n", ",1.5\n"),
                 ":2: field 'confidence': must be in [0, 1]"),
      detections("csv_unknown_class", "det.csv", kDetHeader + with(kDetRow, "small_motor", "tank"),
                 ":2: field 'class': unknown class 'tank'"),
      detections("kitti_too_few_fields", "det/000000.txt", "Car 0 0 0\n", ":1: field 'label'"),
      pcap_to_pcd("shorter_than_header", pcap_header().substr(0, 10),
                  "not a pcap file: shorter than its 24-byte header"),
      pcap_to_pcd("bad_magic", le32(0x33221100u) + pcap_header().substr(4),
                  "not a pcap file (magic 0x33221100)"),
      pcap_to_pcd("pcapng", le32(0x0A0D0D0Au) + pcap_header().substr(4), "pcapng is not supported"),
      pcap_to_pcd("record_of_2gb", pcap_header() + pcap_record(0x80000000u, 100),
                  ": field 'record 1': record length 2147483648 bytes is absurd"),
      pcap_to_pcd("truncated_record", pcap_header() + pcap_record(1248, 960),
                  ": field 'record 1': truncated capture: the record needs 1248 bytes, 960"),
      pcap_to_pcd("truncated_record_header", pcap_header() + pcap_record(0, 0).substr(0, 6),
                  ": field 'record 1': truncated capture: the record header is cut off"),
      cloud("pcap_not_ethernet", "c.pcap", pcap_header(101) + pcap_record(10, 10),
            "link type 101 is not Ethernet (1)"),
      cloud("mcap_not_a_bag", "c.mcap", "PCD v0.7, not a ROS 2 bag at all\n",
            ": field 'magic': not an MCAP file"),
      cloud("mcap_cut_short", "c.mcap", std::string("\x89MCAP0\r\n\x01\x10\0\0\0\0\0\0\0", 17),
            ": field 'magic': truncated or unfinished MCAP file"),
      cloud("pcd_no_data_line", "c.pcd", pcd + "1 2 3\n", ":9: field '1': not a PCD header line"),
      cloud("pcd_sizes_for_fields", "c.pcd", with(pcd, "SIZE 4 4 4", "SIZE 4 4") + kPcdAscii,
            ":3: field 'SIZE': 2 values for 3 FIELDS"),
      cloud("pcd_width_not_a_number", "c.pcd", with(pcd, "WIDTH 2", "WIDTH two") + kPcdAscii,
            ":6: field 'WIDTH': not a whole number"),
      cloud("pcd_4e9_points_in_24_bytes", "c.pcd",
            pcd_big + "DATA binary\n" + std::string(24, '\0'),
            ":8: field 'POINTS': 4000000000 points claimed"),
      cloud("pcd_more_points_than_data", "c.pcd",
            with(with(pcd, "WIDTH 2", "WIDTH 1000"), "POINTS 2", "POINTS 1000") + "DATA binary\n" +
                std::string(24, '\0'),
            ":8: field 'POINTS': 1000 points claimed, but the binary data"),
      cloud("pcd_width_height_not_points", "c.pcd", with(pcd, "POINTS 2", "POINTS 3") + kPcdAscii,
            ":8: field 'POINTS': WIDTH x HEIGHT is not POINTS"),
      cloud("pcd_no_xyz", "c.pcd", with(pcd, "FIELDS x y z", "FIELDS a b c") + kPcdAscii,
            ": field 'FIELDS': no x, y and z fields"),
      cloud("pcd_unknown_key", "c.pcd", with(pcd, "VERSION 0.7", "COLOUR red") + kPcdAscii,
            ":1: field 'COLOUR': not a PCD header line"),
      cloud("pcd_bad_data_kind", "c.pcd", pcd + "DATA zip\n1 2 3\n4 5 6\n",
            ":9: field 'DATA': 'zip': expected ascii, binary or binary_compressed"),
      cloud("pcd_bad_size", "c.pcd", with(pcd, "SIZE 4 4 4", "SIZE 4 4 3") + kPcdAscii,
            ":3: field 'SIZE': '3': expected 1, 2, 4 or 8"),
      cloud("bin_17_bytes", "c.bin", std::string(17, '\0'),
            "KITTI .bin of 17 bytes: not a whole number of 16-byte points"),
      kitti("label_too_few_fields", "Car 0.00 0 -1.58 1.65 1.67 3.64\n", kCalib,
            "label_2/000000.txt", ":1: field 'label': 15 or 16 fields expected"),
      kitti("label_not_a_number", with(kLabel, "46.70", "far"), kCalib, "label_2/000000.txt",
            ":1: field 'Car': not a number: 'far'"),
      kitti("label_zero_height", std::string(kLabel) + with(kLabel, "1.65", "0"), kCalib,
            "label_2/000000.txt", ":2: field 'dimensions': h, w and l must be > 0"),
      kitti("calib_without_r0", kLabel, "Tr_velo_to_cam: 0 -1 0 0 0 0 -1 -0.08 1 0 0 -0.27\n",
            "calib/000000.txt", ": field 'R0_rect': missing"),
      kitti("calib_eleven_numbers", kLabel, with(kCalib, " -0.27", ""), "calib/000000.txt",
            ":2: field 'Tr_velo_to_cam': 12 numbers expected, got 11"),
  };
}

class BadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadInput, ExitsTwoWithOneLineNamingTheFileAndNoOutput) {
  expect_refused(GetParam(), "lb_bad_input_");
}

INSTANTIATE_TEST_SUITE_P(Files, BadInput, ::testing::ValuesIn(bad_cases()),
                         [](const auto& info) { return info.param.name; });

TEST(BadInput, AtLeastThirtyCases) { EXPECT_GE(bad_cases().size(), 30u); }

// ---- regressions of parser fixes (docs/reliability.md), through the library ---------------

fs::path write_file(const std::string& name, const std::string& bytes) {
  const fs::path dir = fs::temp_directory_path() / "lb_bad_input_regressions";
  fs::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary) << bytes;
  return dir / name;
}

std::string config_error_field(const fs::path& pcd) {
  try {
    lb::check_pcd_header(pcd);
  } catch (const lb::ConfigError& e) {
    return e.field();
  }
  return "(accepted)";
}

// PCL sizes its buffer from the header before it reads the data: the check must refuse a
// claim the file cannot hold, and accept the exact size.
TEST(PcdHeaderRegression, ClaimedPointsMustFitTheData) {
  const std::string h = "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n";
  const auto cloud = [&](const std::string& n, const std::string& data, std::size_t bytes) {
    return h + "WIDTH " + n + "\nHEIGHT 1\nPOINTS " + n + "\nDATA " + data + "\n" +
           std::string(bytes, '\0');
  };
  EXPECT_EQ(config_error_field(write_file("exact.pcd", cloud("2", "binary", 24))), "(accepted)");
  EXPECT_EQ(config_error_field(write_file("short.pcd", cloud("2", "binary", 23))), "POINTS");
  EXPECT_EQ(config_error_field(write_file("4e9.pcd", cloud("4000000000", "binary", 24))), "POINTS");
  EXPECT_EQ(config_error_field(write_file("4e9a.pcd", cloud("4000000000", "ascii", 24))), "POINTS");
  EXPECT_EQ(config_error_field(write_file("1e11.pcd", cloud("99999999999", "binary", 0))),
            "POINTS");
  // binary_compressed: LZF cannot expand 24 bytes to 4e9 points x 12 bytes.
  EXPECT_EQ(
      config_error_field(write_file("4e9c.pcd", cloud("4000000000", "binary_compressed", 24))),
      "POINTS");
  EXPECT_EQ(config_error_field(write_file("empty.pcd", cloud("0", "binary", 0))), "(accepted)");
}

// pcd_fuzz (CI, 2026-12-21): a SIZE line before FIELDS and again after it made PCL 1.13
// crash (SIGSEGV); the format's order, each line once, is required.
TEST(PcdHeaderRegression, HeaderLinesInTheFormatsOrderOnce) {
  const std::string tail =
      "TYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n";
  EXPECT_EQ(config_error_field(
                write_file("ordered.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\n" + tail)),
            "(accepted)");
  EXPECT_EQ(config_error_field(write_file(
                "size_first.pcd", "SIZE 4 4 4\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\n" + tail)),
            "VERSION");
  EXPECT_EQ(config_error_field(write_file(
                "repeated.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nSIZE 4 4 4\n" + tail)),
            "SIZE");
}

// pcd_fuzz (CI, 2026-12-21): PCL 1.13's header loop goes on after DATA while lines start with a
// header word, so a SIZE or COUNT line after DATA changed the layout the checks were made for
// (SIGSEGV; a 128 GB allocation). A vertical tab splits a stream's values but not PCL's.
TEST(PcdHeaderRegression, NothingAfterDataThatPclReadsAsHeader) {
  const std::string h =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\n"
      "POINTS 1\nDATA ascii\n";
  EXPECT_EQ(config_error_field(write_file("data_ok.pcd", h + "\n# note\n1 2 3\n")), "(accepted)");
  EXPECT_EQ(config_error_field(write_file("data_size.pcd", h + "SIZE 4 4 5\n1 2 3\n")), "SIZE");
  EXPECT_EQ(config_error_field(write_file("data_count.pcd", h + "\n# c\n  COUNT 99 1 1\n1 2 3\n")),
            "COUNT");
  EXPECT_EQ(config_error_field(write_file("data_prefix.pcd", h + "WIDTH6HIG\n1 2 3\n")), "WIDTH");
  EXPECT_EQ(config_error_field(write_file("data_columns.pcd", h + "COLUMNS a b\n1 2 3\n")),
            "COLUMNS");
  EXPECT_EQ(config_error_field(
                write_file("vtab.pcd",
                           "VERSION 0.7\nFIELDS x\vy z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                           "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n")),
            "");
}

// pcd_fuzz (2026-12-21): PCL ends its header at a line of blanks (a lone CR), not at an empty
// line, and then read a cloud without fields (SIGSEGV).
TEST(PcdHeaderRegression, BlankLineEndsPclsHeader) {
  const std::string body =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\nHEIGHT 1\n"
      "POINTS 1\nDATA ascii\n1 2 3\n";
  EXPECT_EQ(config_error_field(write_file("empty_line.pcd", "\n# c\n" + body)), "(accepted)");
  EXPECT_EQ(config_error_field(write_file("cr_line.pcd", "\n\r\n# c\n" + body)), "");
  EXPECT_EQ(
      config_error_field(write_file("blank_line.pcd", "VERSION 0.7\n  \t\n" + body.substr(12))),
      "");
}

// pcd_fuzz: an empty binary_compressed cloud whose sizes claim 1.1 GB uncompressed (PCL
// allocates what the file claims, whatever WIDTH says).
TEST(PcdHeaderRegression, EmptyCompressedCloudMustClaimNoBytes) {
  const std::string h =
      "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 0\n"
      "HEIGHT 1\nPOINTS 0\nDATA binary_compressed\n";
  const std::string zero(8, '\0');
  std::string huge = zero;
  huge[4] = '\x30';
  huge[7] = '\x46';  // 0x46000030 uncompressed bytes
  EXPECT_EQ(config_error_field(write_file("empty_c.pcd", h)), "(accepted)");
  EXPECT_EQ(config_error_field(write_file("empty_c0.pcd", h + zero)), "(accepted)");
  EXPECT_EQ(config_error_field(write_file("empty_c_huge.pcd", h + huge)), "DATA");
}

// pcd_fuzz: `SIZE 2` with `TYPE F` gave PCL a 2-byte field that the float read overran.
TEST(PcdReadRegression, FieldSmallerThanItsTypeIsAConfigError) {
  const fs::path p =
      write_file("small_field.pcd",
                 "VERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4 4 2\nTYPE F F F F\nCOUNT 1 1 1 1\n"
                 "WIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3 4\n");
  try {
    lb::check_pcd_header(p);
    lb::read_pcd(p);
    ADD_FAILURE() << "accepted";
  } catch (const lb::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("intensity"), std::string::npos) << e.what();
  }
}

// Integer fields stored as floats out of their type's range (a plain cast is undefined
// behaviour): NaN and negatives read as 0, too large as the maximum.
TEST(PcdReadRegression, OutOfRangeIntegerFieldsSaturate) {
  const fs::path p =
      write_file("saturate.pcd",
                 "VERSION 0.7\nFIELDS x y z ring actor_id material\nSIZE 4 4 4 4 4 4\n"
                 "TYPE F F F F F F\nCOUNT 1 1 1 1 1 1\nWIDTH 3\nHEIGHT 1\nPOINTS 3\nDATA ascii\n"
                 "1 2 3 1e9 -5 nan\n4 5 6 7 4294967296 300\n7 8 9 -1 12 -0.5\n");
  lb::check_pcd_header(p);
  const lb::LidarFrame f = lb::read_pcd(p);
  ASSERT_EQ(f.points.size(), 3u);
  EXPECT_EQ(f.points[0].ring, 65535);
  EXPECT_EQ(f.points[0].actor_id, 0u);
  EXPECT_EQ(f.points[0].material, 0);
  EXPECT_EQ(f.points[1].ring, 7);
  EXPECT_EQ(f.points[1].actor_id, 4294967295u);
  EXPECT_EQ(f.points[1].material, 255);
  EXPECT_EQ(f.points[2].ring, 0);
  EXPECT_EQ(f.points[2].actor_id, 12u);
  EXPECT_EQ(f.points[2].material, 0);
}

}  // namespace
