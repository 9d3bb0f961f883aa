// Replay of recorded clouds (lidarbench detect): input formats, intensity scaling, rings from
// elevation, KITTI label/calib conversion, a detect run with scoring, malformed inputs.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <lb/core/error.hpp>
#include <lb/core/pose.hpp>
#include <lb/eval/results.hpp>
#include <lb/formats/cloud_io.hpp>
#include <lb/replay/replay.hpp>
#include <lb/scenarios/lidar_yaml.hpp>
#include <lb/sensors/vlp16_pcap.hpp>
#include <nlohmann/json.hpp>
#include <sstream>

#include <lb/testing/synthetic_scene.hpp>

namespace fs = std::filesystem;

namespace {

fs::path fresh_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / "lb_replay_test" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write_text(const fs::path& p, const std::string& s) { std::ofstream(p) << s; }

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// The 5 x 2 x 2.5 m van at (10, 3) on flat ground 1.8 m below a VLP-16.
lb::LidarFrame van_frame() {
  lb::test::SyntheticScene scene;
  scene.boxes.push_back(lb::test::van(10.0, 3.0, 0.0));
  return lb::test::cast_vlp16(scene);
}

// KITTI's axes: camera x = -velo y, y = -velo z, z = velo x, then translation t.
std::string calib_text(const Eigen::Vector3d& t, const std::string& r0 = "1 0 0 0 1 0 0 0 1") {
  std::ostringstream s;
  s << "P0: 7.2e+02 0 6.0e+02 0 0 7.2e+02 1.7e+02 0 0 0 1 0\n"
    << "R0_rect: " << r0 << "\n"
    << "Tr_velo_to_cam: 0 -1 0 " << t.x() << " 0 0 -1 " << t.y() << " 1 0 0 " << t.z() << "\n"
    << "Tr_imu_to_velo: 1 0 0 0 0 1 0 0 0 0 1 0\n";
  return s.str();
}

lb::ReplayOptions geometric_options(const std::vector<std::string>& inputs, const fs::path& out) {
  lb::ReplayOptions o;
  o.detector = "geometric";
  o.params["tracking"] = "false";
  o.inputs = inputs;
  o.out_dir = out;
  o.mount_height_m = 1.8;
  return o;
}

std::string config_error(const lb::ReplayOptions& o) {
  try {
    lb::run_replay(o);
  } catch (const lb::ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST(ReplayInputs, PcdReadWithFieldsAndMount) {
  const fs::path d = fresh_dir("pcd");
  const lb::LidarFrame f = van_frame();
  lb::write_pcd(f, d / "000000.pcd");
  const auto inputs = lb::discover_inputs({d.string()});
  ASSERT_EQ(inputs.size(), 1u);
  EXPECT_EQ(inputs[0].format, lb::CloudFormat::kPcd);
  lb::ReplaySensor sensor;
  sensor.mount_height_m = 1.73;
  const auto frames = lb::read_replay_input(inputs[0], sensor);
  ASSERT_EQ(frames.size(), 1u);
  const lb::LidarFrame& g = frames[0].frame;
  ASSERT_EQ(g.points.size(), f.points.size());
  for (std::size_t i = 0; i < f.points.size(); i += 97) {
    EXPECT_FLOAT_EQ(g.points[i].x, f.points[i].x);
    EXPECT_FLOAT_EQ(g.points[i].z, f.points[i].z);
    EXPECT_EQ(g.points[i].ring, f.points[i].ring);
    EXPECT_FLOAT_EQ(g.points[i].intensity, f.points[i].intensity);
  }
  EXPECT_DOUBLE_EQ(g.mount.height_above_ground_m, 1.73);
  EXPECT_DOUBLE_EQ(g.mount.T_vehicle_sensor.translation().z(), 1.73);
  EXPECT_FALSE(frames[0].rings_assigned);  // the PCD has rings
}

TEST(ReplayInputs, KittiBinIntensityScalesDetected) {
  const fs::path d = fresh_dir("bin");
  lb::LidarFrame f;
  for (float i : {0.0f, 100.0f, 255.0f}) f.points.push_back({1.0f, 2.0f, -1.0f, i});
  lb::write_kitti_bin(f, d / "unit.bin");  // stored as 0..1
  {
    std::ofstream out(d / "byte.bin", std::ios::binary);  // stored as 0..255
    for (float i : {0.0f, 100.0f, 255.0f}) {
      const float v[4] = {1.0f, 2.0f, -1.0f, i};
      out.write(reinterpret_cast<const char*>(v), sizeof v);
    }
  }
  const auto inputs = lb::discover_inputs({d.string()});
  ASSERT_EQ(inputs.size(), 2u);
  EXPECT_EQ(inputs[0].path.filename(), "byte.bin");  // sorted
  for (const auto& in : inputs) {
    const auto rf = lb::read_replay_input(in, {});
    ASSERT_EQ(rf.size(), 1u);
    ASSERT_EQ(rf[0].frame.points.size(), 3u);
    EXPECT_EQ(*rf[0].intensity_scale,
              in.path.stem() == "unit" ? lb::IntensityScale::kUnit : lb::IntensityScale::k255);
    EXPECT_FLOAT_EQ(rf[0].frame.points[1].intensity, 100.0f) << in.path;
    EXPECT_FLOAT_EQ(rf[0].frame.points[2].intensity, 255.0f) << in.path;
    EXPECT_FLOAT_EQ(rf[0].frame.points[1].y, 2.0f);
    EXPECT_EQ(rf[0].frame.points[1].ring, 0);  // no spec: rings stay 0
  }
}

TEST(ReplayInputs, RingsFromElevationWithSpec) {
  const lb::LidarSpec spec = lb::load_lidar_spec("vlp16");
  lb::LidarFrame f;
  for (int k = 0; k < spec.laser_count(); ++k) {
    const double el = spec.lasers[std::size_t(k)].elevation_deg * M_PI / 180.0;
    const double r = 12.0;
    f.points.push_back({float(r), 0.0f,
                        float(r * std::tan(el) + spec.lasers[std::size_t(k)].vertical_offset_m),
                        10.0f});
  }
  ASSERT_TRUE(lb::assign_rings_from_elevation(f, spec));
  // The ring by elevation of laser k: the VLP-16's even ids are -15..-1 deg, the odd +1..+15.
  for (int k = 0; k < spec.laser_count(); ++k)
    EXPECT_EQ(f.points[std::size_t(k)].ring, k % 2 == 0 ? k / 2 : 8 + k / 2) << k;
  EXPECT_FALSE(lb::assign_rings_from_elevation(f, spec));  // rings present now: left alone
  lb::LidarFrame empty;
  EXPECT_TRUE(lb::assign_rings_from_elevation(empty, spec));
}

TEST(ReplayInputs, PcapOneFramePerRevolution) {
  const fs::path d = fresh_dir("pcap");
  const lb::LidarFrame f = van_frame();
  lb::LidarConfig cfg;
  {
    lb::Vlp16PcapWriter w(d / "cap.pcap", cfg);
    for (int i = 0; i < 3; ++i) {
      lb::LidarFrame fi = f;
      fi.index = std::uint64_t(i);
      fi.t_start_s = 0.1 * i;
      fi.t_end_s = 0.1 * (i + 1);
      w.write_frame(fi);
    }
    w.close();
  }
  const auto inputs = lb::discover_inputs({(d / "cap.pcap").string()});
  lb::ReplaySensor sensor;
  sensor.mount_height_m = 1.8;
  const auto frames = lb::read_replay_input(inputs[0], sensor);
  const auto cap = lb::read_vlp16_pcap(d / "cap.pcap");
  ASSERT_EQ(frames.size(), cap.frames.size());
  ASSERT_GE(frames.size(), 1u);
  for (std::size_t i = 0; i < frames.size(); ++i) {
    EXPECT_EQ(frames[i].source_frame, i);
    EXPECT_EQ(frames[i].frame.points.size(), cap.frames[i].points.size());
    EXPECT_DOUBLE_EQ(frames[i].frame.mount.height_above_ground_m, 1.8);
  }
}

TEST(ReplayRun, DetectsTheVanAndScoresAgainstLabels) {
  const fs::path d = fresh_dir("run");
  fs::create_directories(d / "velodyne");
  fs::create_directories(d / "label_2");
  fs::create_directories(d / "calib");
  // A second, unlabelled van behind the sensor: outside the camera's view, so not scored.
  lb::test::SyntheticScene scene;
  scene.boxes.push_back(lb::test::van(10.0, 3.0, 0.0));
  scene.boxes.push_back(lb::test::van(-12.0, 0.0, 0.0, 2));
  const lb::LidarFrame f = lb::test::cast_vlp16(scene);
  for (const char* stem : {"000000", "000001"}) {
    lb::write_kitti_bin(f, d / "velodyne" / (std::string(stem) + ".bin"));
    write_text(d / "calib" / (std::string(stem) + ".txt"), calib_text({0, 0, 0}));
    // The van: velo bottom centre (10, 3, -1.8) -> camera (-3, 1.8, 10); yaw 0 -> ry = -pi/2.
    write_text(d / "label_2" / (std::string(stem) + ".txt"),
               "Van 0 0 0 0 0 1 1 2.50 2.00 5.00 -3.00 1.80 10.00 -1.5707963\n");
  }
  lb::ReplayOptions o = geometric_options({(d / "velodyne").string()}, d / "out");
  o.labels_dir = d / "label_2";
  o.calib_dir = d / "calib";
  const lb::ReplaySummary s = lb::run_replay(o);
  EXPECT_EQ(s.frames, 2u);
  EXPECT_TRUE(s.scored);
  std::istringstream lines(read_text(d / "out" / "detections.jsonl"));
  std::string line;
  int near_van = 0, behind = 0;
  while (std::getline(lines, line)) {
    const auto j = nlohmann::json::parse(line);
    const Eigen::Vector2d c(j["centre"][0].get<double>(), j["centre"][1].get<double>());
    if ((c - Eigen::Vector2d(10.0, 3.0)).norm() < 1.5) ++near_van;
    if ((c - Eigen::Vector2d(-12.0, 0.0)).norm() < 3.0) ++behind;
    EXPECT_TRUE(j["yaw"].is_null());  // the paper's detector has axis-aligned boxes
    EXPECT_GT(j["points"].get<int>(), 0);
  }
  EXPECT_EQ(near_van, 2);
  EXPECT_EQ(behind, 2);  // detected and written, but not scored
  EXPECT_NE(read_text(d / "out" / "timings.csv").find("0,ground,"), std::string::npos);
  const auto run = nlohmann::json::parse(read_text(d / "out" / "run.json"));
  EXPECT_EQ(run["status"], "complete");
  EXPECT_EQ(run["frames"], 2);
  const auto res = nlohmann::json::parse(read_text(d / "out" / "results.json"));
  const auto& ex = res["detectors"]["geometric"]["exact"];
  EXPECT_EQ(ex["hits"], 2);
  EXPECT_EQ(ex["misses"], 0);
  EXPECT_EQ(ex["false_positives"], 0);
  const auto& bins = res["replay"]["range_errors"]["geometric"];
  EXPECT_EQ(bins[1]["gt"], 2);  // the van at 10.4 m lies in [10, 20)
  EXPECT_EQ(bins[1]["matched"], 2);
  EXPECT_LT(std::abs(bins[1]["x_error_m"]["mean"].get<double>()), 1.5);
  EXPECT_TRUE(fs::exists(d / "out" / "report.html"));
  EXPECT_EQ(config_error(o).find("not an empty folder") != std::string::npos, true);
}

TEST(ReplayRun, EmptyCloudIsANormalFrame) {
  const fs::path d = fresh_dir("empty");
  lb::write_kitti_bin(lb::LidarFrame{}, d / "000000.bin");
  const lb::ReplaySummary s =
      lb::run_replay(geometric_options({(d / "000000.bin").string()}, d / "out"));
  EXPECT_EQ(s.frames, 1u);
  EXPECT_EQ(s.obstacles, 0u);
  EXPECT_EQ(read_text(d / "out" / "detections.jsonl"), "");
}

// With the detector's defaults (tracking on, a track confirmed after 3 hits) one frame would
// give nothing: a single frame runs without temporal state and says so.
TEST(ReplayRun, OneFrameWithDefaultsRunsWithoutTrackingAndFindsTheVan) {
  const fs::path d = fresh_dir("one_frame");
  lb::write_kitti_bin(van_frame(), d / "000000.bin");
  lb::ReplayOptions o = geometric_options({(d / "000000.bin").string()}, d / "out");
  o.params.clear();
  const lb::ReplaySummary s = lb::run_replay(o);
  EXPECT_EQ(s.frames, 1u);
  EXPECT_EQ(s.obstacles, 1u);
  ASSERT_EQ(s.notes.size(), 1u);
  EXPECT_EQ(s.notes[0],
            "geometric: tracking off on one frame (a track needs a time-ordered sequence; --param "
            "tracking=true to keep it)");
  const auto run = nlohmann::json::parse(read_text(d / "out" / "run.json"));
  EXPECT_EQ(run["detector"]["params"]["tracking"], "false");
}

// Unrelated frames (--independent-frames): tracking off as well; asked for explicitly, it stays
// on and the summary says plainly why nothing came out.
TEST(ReplayRun, IndependentFramesAndExplicitTracking) {
  const fs::path d = fresh_dir("independent");
  fs::create_directories(d / "in");
  for (const char* stem : {"000000", "000001"})
    lb::write_kitti_bin(van_frame(), d / "in" / (std::string(stem) + ".bin"));
  lb::ReplayOptions o = geometric_options({(d / "in").string()}, d / "out");
  o.params.clear();
  o.independent_frames = true;
  EXPECT_EQ(lb::run_replay(o).obstacles, 2u);
  o.params["tracking"] = "true";
  o.out_dir = d / "out_tracking";
  const lb::ReplaySummary s = lb::run_replay(o);
  EXPECT_EQ(s.obstacles, 0u);
  ASSERT_EQ(s.notes.size(), 2u);
  EXPECT_EQ(s.notes[0],
            "tracking needs a time-ordered sequence: on independent frames "
            "(--independent-frames) geometric confirms no track (it needs 3 sweeps)");
  EXPECT_EQ(s.notes[1], "no obstacle in 2 frame(s) of geometric");
  // A sequence (two files without the flag) keeps the defaults: the tracker's own business.
  o.params.clear();
  o.independent_frames = false;
  o.out_dir = d / "out_sequence";
  EXPECT_EQ(lb::run_replay(o).notes,
            std::vector<std::string>{"no obstacle in 2 frame(s) of geometric: it reports a track "
                                     "after 3 sweeps of one time-ordered sequence (unrelated "
                                     "frames: --independent-frames)"});
}

TEST(ReplayRun, MalformedInputsAreConfigErrorsAndLeaveNoFolder) {
  const fs::path d = fresh_dir("bad");
  write_text(d / "short.bin", std::string(17, '\0'));
  write_text(d / "header.pcd", "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4\nWIDTH ten\n");
  lb::LidarConfig cfg;
  {
    lb::Vlp16PcapWriter w(d / "good.pcap", cfg);
    w.write_frame(van_frame());
    w.close();
  }
  const std::string pcap = read_text(d / "good.pcap");
  write_text(d / "truncated.pcap", pcap.substr(0, pcap.size() - 100));
  const fs::path out = d / "out";
  EXPECT_NE(config_error(geometric_options({(d / "short.bin").string()}, out)).find("17 bytes"),
            std::string::npos);
  EXPECT_NE(config_error(geometric_options({(d / "header.pcd").string()}, out)).find("PCD"),
            std::string::npos);
  write_text(d / "text.pcd", "not a pcd\n");  // PCL 1.13 itself crashes on this one
  EXPECT_NE(config_error(geometric_options({(d / "text.pcd").string()}, out)).find("PCD header"),
            std::string::npos);
  EXPECT_NE(
      config_error(geometric_options({(d / "truncated.pcap").string()}, out)).find("truncated"),
      std::string::npos);
  lb::ReplayOptions o = geometric_options({(d / "good.pcap").string()}, out);
  o.detector = "no_such_detector";
  EXPECT_NE(config_error(o).find("unknown detector 'no_such_detector'"), std::string::npos);
  o = geometric_options({(d / "nothing.pcd").string()}, out);
  EXPECT_NE(config_error(o).find("no such file"), std::string::npos);
  EXPECT_FALSE(fs::exists(out));
  for (const auto& e : fs::directory_iterator(d))  // no temporary folder left either
    EXPECT_EQ(e.path().filename().string().find(".out"), std::string::npos) << e.path();
}

TEST(ReplayConfig, YamlFieldsWithLines) {
  const fs::path d = fresh_dir("config");
  write_text(d / "ok.yaml",
             "detector:\n  name: geometric\n  params: {tracking: false, cell_size_m: 0.3}\n"
             "sensor: vlp16\nmount_height_m: 1.73\n");
  lb::ReplayOptions o;
  lb::read_replay_config((d / "ok.yaml").string(), o);
  EXPECT_EQ(o.detector, "geometric");
  EXPECT_EQ(o.params.at("tracking"), "false");
  EXPECT_EQ(o.params.at("cell_size_m"), "0.3");
  EXPECT_EQ(o.sensor, "vlp16");
  EXPECT_DOUBLE_EQ(*o.mount_height_m, 1.73);
  write_text(d / "bad.yaml", "detector:\n  name: geometric\nmount_hieght_m: 1.73\n");
  try {
    lb::read_replay_config((d / "bad.yaml").string(), o);
    FAIL();
  } catch (const lb::ConfigError& e) {
    EXPECT_EQ(e.line(), 3);
    EXPECT_NE(std::string(e.what()).find("mount_hieght_m"), std::string::npos);
  }
  write_text(d / "unknown.yaml", "detector:\n  name: nope\n");
  try {
    lb::read_replay_config((d / "unknown.yaml").string(), o);
    FAIL();
  } catch (const lb::ConfigError& e) {
    EXPECT_EQ(e.line(), 2);
  }
}

// detect --config reads its detector block with the scenarios' reader: a relative model path is
// the config file's folder's (it was the working directory's), bad params fail at load, and a
// plugin is refused by name.
TEST(ReplayConfig, DetectorBlockAsAScenarioReadsIt) {
  const fs::path d = fresh_dir("config_block");
  fs::copy_file(fs::path(LB_SOURCE_DIR) / "models" / "fcnn_compact.onnx", d / "mine.onnx");
  write_text(d / "fcnn.yaml", "detector:\n  name: fcnn\n  params: {model: mine.onnx}\n");
  lb::ReplayOptions o;
  lb::read_replay_config((d / "fcnn.yaml").string(), o);
  EXPECT_EQ(o.params.at("model"), (d / "mine.onnx").lexically_normal().string());
  const auto error_line = [&](const std::string& name, const std::string& text) -> std::string {
    write_text(d / name, text);
    try {
      lb::read_replay_config((d / name).string(), o);
    } catch (const lb::ConfigError& e) {
      return std::to_string(e.line()) + " " + e.field() + ": " + e.what();
    }
    return "accepted";
  };
  EXPECT_NE(error_line("bad.yaml", "detector:\n  name: geometric\n  params: {cell_size_m: nan}\n")
                .find("cell_size_m: 'nan' is not a number"),
            std::string::npos);
  const std::string plugin = error_line("plugin.yaml", "detector:\n  name: x\n  plugin: libx.so\n");
  EXPECT_EQ(plugin.substr(0, 18), "3 detector.plugin:") << plugin;
  EXPECT_NE(plugin.find("built-in detectors only"), std::string::npos) << plugin;
}

// The built binary: exit 2 and no output folder for each bad input.
TEST(ReplayCli, BadInputsExitTwoWithoutOutput) {
  const std::string bin = std::string(LB_TEST_BIN_DIR) + "/lidarbench";
  const fs::path d = fresh_dir("cli");
  write_text(d / "short.bin", std::string(17, '\0'));
  write_text(d / "header.pcd", "not a pcd\n");
  lb::LidarFrame one;
  one.points.push_back({5.0f, 0.0f, -1.0f, 10.0f});
  lb::write_kitti_bin(one, d / "ok.bin");
  const fs::path out = d / "out";
  const auto run = [&](const std::string& args) {
    const std::string cmd =
        bin + " detect " + args + " --out " + out.string() + " 2> " + (d / "stderr.txt").string();
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  EXPECT_EQ(run("--detector geometric " + (d / "short.bin").string()), 2);
  EXPECT_NE(read_text(d / "stderr.txt").find("17 bytes"), std::string::npos);
  EXPECT_EQ(run("--detector geometric " + (d / "header.pcd").string()), 2);
  EXPECT_EQ(run("--detector nope " + (d / "ok.bin").string()), 2);
  EXPECT_EQ(run("--detector geometric --param bogus_key=1 " + (d / "ok.bin").string()), 2);
  EXPECT_NE(read_text(d / "stderr.txt").find("bogus_key: unknown"), std::string::npos);
  EXPECT_FALSE(fs::exists(out));
  write_text(d / "detect.yaml", "detector: {name: geometric, params: {tracking: false}}\n");
  EXPECT_EQ(run("--config " + (d / "detect.yaml").string() + " --mount-height 1.73 " +
                (d / "ok.bin").string() + " " + (d / "ok.bin").string()),
            0);
  const auto info = nlohmann::json::parse(read_text(out / "run.json"));
  EXPECT_EQ(info["frames"], 2);
  EXPECT_EQ(info["mount_height_m"], 1.73);
  EXPECT_EQ(info["detector"]["params"]["tracking"], "false");
}

TEST(ReplayShared, MrptCaptureGivesThreeFrames) {
  const fs::path cap = fs::path(LB_SHARED_DIR) / "data" / "vlp16-captures" / "mrpt_vlp16_gps.pcap";
  if (!fs::exists(cap)) GTEST_SKIP() << cap << " absent (shared reference data)";
  const fs::path out = fresh_dir("mrpt") / "out";
  lb::ReplayOptions o;
  o.detector = "geometric";
  o.inputs = {cap.string()};
  o.out_dir = out;
  o.sensor = "vlp16";
  const lb::ReplaySummary s = lb::run_replay(o);
  EXPECT_EQ(s.frames, 3u);
  const auto run = nlohmann::json::parse(read_text(out / "run.json"));
  EXPECT_EQ(run["frames"], 3);
  EXPECT_NE(read_text(out / "timings.csv").find("2,total,"), std::string::npos);
}
