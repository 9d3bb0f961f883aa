// Offline evaluation (`lidarbench eval`, docs/offline_eval.md): the detections readers, and a
// short simulated run whose exported frames go through the geometric detector here, are
// written as KITTI and CSV detections and scored offline; the metrics must equal the
// in-process geometric results of the same run.
#include <gtest/gtest.h>
#include <unistd.h>

#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <lb/core/error.hpp>
#include <lb/detectors/detector.hpp>
#include <lb/eval/results.hpp>
#include <lb/formats/cloud_io.hpp>
#include <lb/formats/kitti_classes.hpp>
#include <lb/offline_eval/offline_eval.hpp>
#include <lb/runner/runner.hpp>
#include <lb/scenarios/scenario_yaml.hpp>
#include <random>
#include <sstream>

#include "test_util.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// One folder per process: ctest runs each test case as its own process, in parallel, and every
// process builds the fixture run in SetUpTestSuite.
const fs::path kDir =
    fs::temp_directory_path() / ("lb_offline_eval_test_" + std::to_string(::getpid()));

std::string error_of(const std::string& text, lb::DetectionsFormat f) {
  try {
    lb::read_detections_text(text, "det.txt", f);
  } catch (const lb::ConfigError& e) {
    return e.what();
  }
  return "";
}

const std::string kCsvHead =
    "frame,id,x_m,y_m,z_m,length_m,width_m,height_m,yaw_rad,class,confidence\n";

}  // namespace

TEST(DetectionsReader, KittiLidarFrameLine) {
  const auto d = lb::read_detections_text(
      "Car 0 0 0 0 0 0 0 1.5 2.0 4.0 10.0 -2.0 -1.8 0.25 0.9\n"
      "DontCare -1 -1 -10 0 0 0 0 1 1 1 0 0 0 0\n\n"
      "Van -1 -1 -10 -1 -1 -1 -1 2.5 2.1 5.2 20 3 -1.8 nan\n",
      "000007.txt", lb::DetectionsFormat::kKitti);
  ASSERT_EQ(d.n_obstacles, 2u);
  const auto& obs = d.by_frame.at(0);
  ASSERT_EQ(obs.size(), 2u);
  EXPECT_EQ(obs[0].cls, lb::ObjectClass::kSmallMotor);
  EXPECT_DOUBLE_EQ(obs[0].centre.x(), 10.0);
  EXPECT_DOUBLE_EQ(obs[0].centre.y(), -2.0);
  EXPECT_DOUBLE_EQ(obs[0].centre.z(), -1.8 + 0.75);  // bottom centre + h/2
  EXPECT_DOUBLE_EQ(obs[0].length_m, 4.0);
  EXPECT_DOUBLE_EQ(obs[0].width_m, 2.0);
  EXPECT_DOUBLE_EQ(obs[0].height_m, 1.5);
  ASSERT_TRUE(obs[0].yaw_rad.has_value());
  EXPECT_DOUBLE_EQ(*obs[0].yaw_rad, 0.25);
  EXPECT_DOUBLE_EQ(obs[0].confidence, 0.9);
  EXPECT_EQ(obs[0].id, 0);
  EXPECT_EQ(obs[1].id, 1);
  EXPECT_EQ(obs[1].cls, lb::ObjectClass::kBigMotor);
  EXPECT_FALSE(obs[1].yaw_rad.has_value());
  EXPECT_DOUBLE_EQ(obs[1].confidence, 1.0);
}

TEST(DetectionsReader, CsvLines) {
  const auto d = lb::read_detections_text(
      kCsvHead +
          "3,7,10.5,-1,0.2,4.1,1.9,1.6,,small_motor,\n3,8,1,2,3,1,1,1,0.5,Van,0.25\n"
          "# comment\n5,1,1,1,1,1,1,1,0,,1\n",
      "d.csv", lb::DetectionsFormat::kCsv);
  EXPECT_EQ(d.n_obstacles, 3u);
  ASSERT_EQ(d.by_frame.at(3).size(), 2u);
  const lb::Obstacle& a = d.by_frame.at(3)[0];
  EXPECT_EQ(a.id, 7);
  EXPECT_DOUBLE_EQ(a.centre.x(), 10.5);
  EXPECT_DOUBLE_EQ(a.centre.z(), 0.2);  // the CSV gives the box centre
  EXPECT_FALSE(a.yaw_rad.has_value());
  EXPECT_DOUBLE_EQ(a.confidence, 1.0);
  EXPECT_EQ(d.by_frame.at(3)[1].cls, lb::ObjectClass::kBigMotor);
  EXPECT_EQ(d.by_frame.at(5)[0].cls, lb::ObjectClass::kUnknown);
  EXPECT_EQ(d.origin.at(5).line, 5);
}

TEST(DetectionsReader, EmptyInputIsNoDetections) {
  EXPECT_EQ(lb::read_detections_text("", "e.txt", lb::DetectionsFormat::kKitti).n_obstacles, 0u);
  EXPECT_EQ(lb::read_detections_text(kCsvHead, "e.csv", lb::DetectionsFormat::kCsv).n_obstacles,
            0u);
}

TEST(DetectionsReader, BadLinesNameFileLineAndField) {
  using F = lb::DetectionsFormat;
  const std::string ok = "Car 0 0 0 0 0 0 0 1.5 2.0 4.0 10.0 -2.0 -1.8 0.25\n";
  EXPECT_NE(error_of(ok + "Car 0 0 0 0 0 0 0 1.5 2 4 10\n", F::kKitti).find("det.txt:2"),
            std::string::npos);
  EXPECT_NE(error_of(ok + "Car 0 0 0 0 0 0 0 -1.5 2 4 10 0 0 0\n", F::kKitti).find("'h'"),
            std::string::npos);
  EXPECT_NE(error_of("Car 0 0 0 0 0 0 0 1.5 2 4 ten 0 0 0\n", F::kKitti).find("'x'"),
            std::string::npos);
  EXPECT_NE(error_of("Car 0 0 0 0 0 0 0 1.5 2 4 inf 0 0 0\n", F::kKitti).find("finite"),
            std::string::npos);
  EXPECT_NE(error_of("Bus 0 0 0 0 0 0 0 1.5 2 4 1 0 0 0\n", F::kKitti).find("'class'"),
            std::string::npos);
  EXPECT_NE(error_of(ok.substr(0, ok.size() - 1) + " 1.5\n", F::kKitti).find("confidence"),
            std::string::npos);
  EXPECT_NE(error_of("1,2,3\n", F::kCsv).find("det.txt:1: field 'header'"), std::string::npos)
      << error_of("1,2,3\n", F::kCsv);
  EXPECT_NE(
      error_of(kCsvHead + "-1,0,1,1,1,1,1,1,0,,1\n", F::kCsv).find("det.txt:2: field 'frame'"),
      std::string::npos);
  EXPECT_NE(error_of(kCsvHead + "1,0,1,1,1,1,1,1,0,,1,9\n", F::kCsv).find("11 fields"),
            std::string::npos);
  EXPECT_NE(error_of(kCsvHead + "1,0.5,1,1,1,1,1,1,0,,1\n", F::kCsv).find("'id'"),
            std::string::npos);
  EXPECT_NE(error_of(kCsvHead + "1,0,1,1,1,0,1,1,0,,1\n", F::kCsv).find("'length_m'"),
            std::string::npos);
  EXPECT_NE(error_of(std::string("Car\0 1", 6), F::kKitti).find("NUL"), std::string::npos);
}

// Arbitrary bytes (seeded) are either read or rejected with a ConfigError, nothing else.
TEST(DetectionsReader, GarbageIsAConfigErrorNeverACrash) {
  std::mt19937_64 rng(20261212);
  const std::string alphabet = "0123456789.,-e nainfCarVan\n\r#";
  for (int i = 0; i < 2000; ++i) {
    std::string text = i % 2 ? kCsvHead : "";
    const std::size_t n = rng() % 200;
    for (std::size_t k = 0; k < n; ++k)
      text += i % 3 ? alphabet[rng() % alphabet.size()] : static_cast<char>(rng() % 256);
    for (auto f : {lb::DetectionsFormat::kKitti, lb::DetectionsFormat::kCsv}) {
      try {
        lb::read_detections_text(text, "fuzz", f);
      } catch (const lb::ConfigError&) {
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// End to end: a 3 s run with PCD frames and the in-process geometric detector.

class OfflineEval : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    fs::remove_all(kDir);
    lb::ScenarioConfig cfg =
        lb::load_scenario_file(std::string(LB_SOURCE_DIR) + "/scenarios/ci/following.yaml");
    cfg.duration_s = 3.0;
    cfg.outputs.frames = lb::FrameFormat::kPcd;
    cfg.detectors = {{"geometric", "", {}}};
    lb::RunOptions opt;
    opt.out_dir = kDir / "run";
    opt.progress = false;
    lb::run_scenario(cfg, opt);
    write_external_detections();
  }
  static void TearDownTestSuite() { fs::remove_all(kDir); }

  // The geometric detector on the exported frame files, as an external program would run it.
  static void write_external_detections() {
    const lb::RunFrames rf = lb::load_run_frames(kDir / "run");
    auto det = lb::detector_registry().create("geometric", {});
    fs::create_directories(kDir / "kitti");
    std::ofstream csv(kDir / "det.csv");
    csv << kCsvHead;
    for (std::size_t i = 0; i < rf.frames.size(); ++i) {
      char name[32];
      std::snprintf(name, sizeof name, "%06llu",
                    static_cast<unsigned long long>(rf.frames[i].frame));
      lb::LidarFrame f = lb::read_pcd(kDir / "run" / "frames" / (std::string(name) + ".pcd"));
      f.index = rf.frames[i].frame;
      f.t_start_s = rf.sweeps[i].t_start_s;
      f.t_end_s = rf.sweeps[i].t_end_s;
      f.T_world_sensor_end = rf.sweeps[i].T_world_sensor_end;
      f.mount = rf.mount;
      const lb::DetectionResult r = det->detect(f);
      if (r.obstacles.empty() && i % 2) continue;  // missing file = no detections
      std::ofstream k(kDir / "kitti" / (std::string(name) + ".txt"));
      char line[512];
      for (const lb::Obstacle& o : r.obstacles) {
        const double yaw = o.yaw_rad ? *o.yaw_rad : std::nan("");
        std::snprintf(line, sizeof line,
                      "%s 0 0 0 0 0 0 0 %.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g\n",
                      lb::kitti_type_of(o.cls), o.height_m, o.width_m, o.length_m, o.centre.x(),
                      o.centre.y(), o.centre.z() - o.height_m / 2, yaw, o.confidence);
        k << line;
        std::snprintf(line, sizeof line, "%llu,%d,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,",
                      static_cast<unsigned long long>(f.index), o.id, o.centre.x(), o.centre.y(),
                      o.centre.z(), o.length_m, o.width_m, o.height_m);
        csv << line << (o.yaw_rad ? std::to_string(*o.yaw_rad) : "") << ',' << lb::to_string(o.cls)
            << ',' << o.confidence << '\n';
      }
    }
  }

  static json results(const fs::path& dir) { return lb::eval::read_run_results(dir); }
};

namespace {

// Every number of `b` equals `a`'s within `tol` (yaw in the CSV is printed to 1e-6).
void expect_near_json(const json& a, const json& b, const std::string& path, double tol,
                      const std::vector<std::string>& skip = {}) {
  if (a.is_number() && b.is_number()) {
    EXPECT_NEAR(a.get<double>(), b.get<double>(), tol) << path;
  } else if (a.is_object() && b.is_object()) {
    for (const auto& [k, v] : a.items()) {
      if (k == "frame_ms" || k == "stage_ms") continue;  // the external program's time is unknown
      if (std::find(skip.begin(), skip.end(), k) != skip.end()) continue;
      ASSERT_TRUE(b.contains(k)) << path << "." << k;
      expect_near_json(v, b[k], path + "." + k, tol, skip);
    }
  } else if (a.is_array() && b.is_array()) {
    ASSERT_EQ(a.size(), b.size()) << path;
    for (std::size_t i = 0; i < a.size(); ++i)
      expect_near_json(a[i], b[i], path + "[" + std::to_string(i) + "]", tol, skip);
  } else {
    EXPECT_EQ(a, b) << path;
  }
}

}  // namespace

TEST_F(OfflineEval, RunFolderHoldsTheFrameIndex) {
  const lb::RunFrames rf = lb::load_run_frames(kDir / "run");
  const json run = results(kDir / "run");
  EXPECT_EQ(rf.frames.size(), run["frames"].get<std::size_t>());
  EXPECT_GE(rf.frames.size(), 25u);  // 3 s at 10 Hz, less the first partial sweep
  EXPECT_EQ(rf.target, "van");
  EXPECT_TRUE(fs::exists(kDir / "run" / "point_stats.json"));
}

TEST_F(OfflineEval, KittiDetectionsGiveTheInProcessMetrics) {
  lb::OfflineEvalOptions o;
  o.run_dir = kDir / "run";
  o.detections = kDir / "kitti";
  o.name = "geometric";
  const lb::OfflineEvalSummary s = lb::run_offline_eval(o);
  EXPECT_EQ(s.out_dir, fs::absolute(kDir / "run" / "offline" / "geometric"));
  for (const char* f : {"results.json", "per_frame.csv", "report.html", "offline_eval.json"})
    EXPECT_TRUE(fs::exists(s.out_dir / f)) << f;
  const json in = results(kDir / "run"), off = results(s.out_dir);
  ASSERT_TRUE(off["detectors"].contains("geometric"));
  EXPECT_GT(off["detectors"]["geometric"]["exact"]["availability"].get<double>(), 0.5);
  EXPECT_TRUE(off["detectors"]["geometric"]["exact"]["frame_ms"]["median"].is_null());
  // Same frames and detections: every metric equal within the files' print precision.
  // KITTI lines carry no ids (obstacles are numbered by line), so the geometric detector's
  // track ids and with them id_switches and the tracking metrics are the one thing the format
  // loses. The run's warm-up, ROI and static objects are scored alike.
  expect_near_json(in["detectors"]["geometric"], off["detectors"]["geometric"], "geometric", 2e-3,
                   {"id_switches", "tracking"});
  EXPECT_TRUE(off["detectors"]["geometric"]["exact"]["tracking"].is_null());
  EXPECT_TRUE(off["detectors"]["geometric"]["exact"]["roi"].is_object());
  EXPECT_EQ(in["warmup"], off["warmup"]);
  EXPECT_EQ(in["frames_with_rtk"], off["frames_with_rtk"]);
  EXPECT_EQ(in["frames_with_target"], off["frames_with_target"]);
}

TEST_F(OfflineEval, CsvDetectionsGiveTheInProcessMetrics) {
  lb::OfflineEvalOptions o;
  o.run_dir = kDir / "run";
  o.detections = kDir / "det.csv";
  o.format = lb::DetectionsFormat::kCsv;
  o.name = "mine";
  o.out_dir = kDir / "csv_out";
  lb::run_offline_eval(o);
  const json in = results(kDir / "run"), off = results(kDir / "csv_out");
  expect_near_json(in["detectors"]["geometric"], off["detectors"]["mine"], "mine", 2e-3);
  lb::run_offline_eval(o);  // an earlier evaluation is replaced
  EXPECT_TRUE(fs::exists(kDir / "csv_out" / "report.html"));
}

TEST_F(OfflineEval, EmptyDetectionsScoreZeroAvailability) {
  fs::create_directories(kDir / "empty");
  lb::OfflineEvalOptions o;
  o.run_dir = kDir / "run";
  o.detections = kDir / "empty";
  o.name = "nothing";
  const lb::OfflineEvalSummary s = lb::run_offline_eval(o);
  EXPECT_EQ(s.obstacles, 0u);
  const json m = results(s.out_dir)["detectors"]["nothing"];
  EXPECT_DOUBLE_EQ(m["exact"]["availability"].get<double>(), 0.0);
  EXPECT_EQ(m["exact"]["false_positives"].get<int>(), 0);
  EXPECT_TRUE(m["exact"]["x_loc"]["mean_offset_m"].is_null());
}

TEST_F(OfflineEval, BadInputIsAConfigErrorAndLeavesNoFolder) {
  fs::create_directories(kDir / "bad");
  std::ofstream(kDir / "bad" / "000003.txt") << "Car 0 0 0 0 0 0 0 1.5 2.0 4.0 10.0\n";
  lb::OfflineEvalOptions o;
  o.run_dir = kDir / "run";
  o.detections = kDir / "bad";
  o.out_dir = kDir / "bad_out";
  try {
    lb::run_offline_eval(o);
    FAIL() << "accepted a short line";
  } catch (const lb::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("000003.txt:1: field 'label'"), std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(kDir / "bad_out"));
  // A frame the run does not have.
  fs::remove(kDir / "bad" / "000003.txt");
  std::ofstream(kDir / "bad" / "009999.txt") << "";
  EXPECT_THROW(lb::run_offline_eval(o), lb::ConfigError);
  EXPECT_FALSE(fs::exists(kDir / "bad_out"));
  o.detections = kDir / "kitti";
  o.name = "a,b";
  EXPECT_THROW(lb::run_offline_eval(o), lb::ConfigError);
  o.name = "mine";
  o.run_dir = kDir / "no_such_run";
  EXPECT_THROW(lb::run_offline_eval(o), lb::ConfigError);
  EXPECT_FALSE(fs::exists(kDir / "bad_out"));
}

// gt.csv counts (frame, actor id, points) out of range or fractional are refused by name, before
// any cast to an integer type (undefined behaviour on such values).
TEST_F(OfflineEval, CorruptGroundTruthCountsNameTheField) {
  for (const auto& [field, value] : {std::pair<std::string, std::string>{"actor_id", "-5"},
                                     {"n_points", "1e30"},
                                     {"frame", "2.5"}}) {
    const fs::path dir = kDir / "gt_bad";
    fs::remove_all(dir);
    fs::copy(kDir / "run", dir, fs::copy_options::recursive);
    std::ifstream in(dir / "gt.csv");
    std::string head, row, rest, line;
    std::getline(in, head);
    std::getline(in, row);
    while (std::getline(in, line)) rest += line + "\n";
    in.close();
    const auto split = [](const std::string& l) {
      std::vector<std::string> v;
      std::stringstream ss(l);
      for (std::string c; std::getline(ss, c, ',');) v.push_back(c);
      return v;
    };
    const std::vector<std::string> names = split(head);
    std::vector<std::string> cells = split(row);
    const auto col = std::find(names.begin(), names.end(), field) - names.begin();
    ASSERT_LT(std::size_t(col), cells.size()) << field;
    cells[std::size_t(col)] = value;
    std::string joined;
    for (std::size_t i = 0; i < cells.size(); ++i) joined += (i ? "," : "") + cells[i];
    std::ofstream(dir / "gt.csv") << head << "\n" << joined << "\n" << rest;
    try {
      lb::load_run_frames(dir);
      ADD_FAILURE() << "accepted " << field << " = " << value;
    } catch (const lb::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("gt.csv:2: field '" + field + "'"), std::string::npos)
          << e.what();
    }
  }
}
