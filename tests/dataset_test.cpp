// The synthetic FCNN dataset: file formats with exact values, config errors, determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <lb/core/error.hpp>
#include <lb/scenarios/dataset.hpp>
#include <lb/scenarios/track_yaml.hpp>
#include <sstream>

#include "test_util.hpp"

namespace fs = std::filesystem;

namespace {

using lb_test::slurp;

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("lb_dataset_test_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string write_yaml(const std::string& name, const std::string& text) {
  const fs::path p = temp_dir("yaml") / name;
  std::ofstream(p) << text;
  return p.string();
}

const char* kSplits =
    "splits:\n"
    "  - {name: train, scenes: 2, seed: 1, sections: [Biassono]}\n"
    "  - {name: val, scenes: 1, seed: 2, sections: [Ascari]}\n";

lb::ActorGroundTruth van_at(double x, double y, double yaw) {
  lb::ActorGroundTruth a;
  a.actor_id = 3;
  a.cls = lb::ObjectClass::kBigMotor;
  a.box_sensor.centre = Eigen::Vector3d(x, y, -1.8 + 1.25);
  a.box_sensor.length_m = 5.0;
  a.box_sensor.width_m = 2.0;
  a.box_sensor.height_m = 2.5;
  a.box_sensor.yaw_rad = yaw;
  a.n_points = 10;
  return a;
}

}  // namespace

TEST(Npy, HeaderIsVersion1AlignedWithShape) {
  const std::string b =
      lb::npy_bytes(std::vector<float>{1.0f, 2.0f, 3.0f, 4.0f, 5.0f, 6.0f}, {2, 3});
  ASSERT_EQ(b.substr(0, 8), std::string("\x93NUMPY\x01\x00", 8));
  const std::size_t hlen =
      static_cast<unsigned char>(b[8]) | (static_cast<unsigned char>(b[9]) << 8);
  EXPECT_EQ((10 + hlen) % 64, 0u);
  const std::string header = b.substr(10, hlen);
  EXPECT_NE(header.find("'descr': '<f4'"), std::string::npos);
  EXPECT_NE(header.find("'shape': (2,3)"), std::string::npos);
  EXPECT_EQ(header.back(), '\n');
  ASSERT_EQ(b.size(), 10 + hlen + 24);
  float v[6];
  std::memcpy(v, b.data() + 10 + hlen, sizeof v);
  EXPECT_EQ(v[5], 6.0f);
  const std::string one = lb::npy_bytes(std::vector<std::int32_t>{7}, {1});
  EXPECT_NE(one.find("'shape': (1,)"), std::string::npos);
  EXPECT_NE(one.find("'<i4'"), std::string::npos);
  EXPECT_THROW(lb::npy_bytes(std::vector<float>{1.0f}, {2}), std::invalid_argument);
}

TEST(BevTargets, CellsInsideTheBoxPointAtItsCentre) {
  lb::FcnnGridConfig grid;
  grid.cells = 64;
  grid.range_m = 20.0;  // 0.625 m cells
  lb::FrameGroundTruth gt;
  gt.actors.push_back(van_at(10.0, 0.0, 0.0));
  const std::vector<float> t = lb::bev_targets(gt, {}, grid);
  const int W = 64;
  const std::size_t plane = W * W;
  // Cell (15, 31): centre x = 20 - 15.5 * 0.625 = 10.3125, y = 20 - 31.5 * 0.625 = 0.3125.
  const std::size_t i = 15 * W + 31;
  EXPECT_EQ(t[0 * plane + i], 1.0f);
  EXPECT_NEAR(t[1 * plane + i], 0.3125, 1e-6);  // -(10 - 10.3125)
  EXPECT_NEAR(t[2 * plane + i], 0.3125, 1e-6);
  EXPECT_EQ(t[4 * plane + i], 2.0f);  // big motor
  EXPECT_NEAR(t[5 * plane + i], 1.0, 1e-6);
  EXPECT_NEAR(t[6 * plane + i], 0.0, 1e-6);
  EXPECT_NEAR(t[7 * plane + i], 0.7, 1e-6);  // top of the van in the sensor frame
  // The footprint spans x 7.5..12.5 m (rows 12..19) and y -1..1 m (columns 30..33).
  int count = 0;
  for (std::size_t k = 0; k < plane; ++k) count += t[k] > 0.5f;
  EXPECT_EQ(count, 8 * 4);
  EXPECT_EQ(t[0 * plane + 0], 0.0f);
  EXPECT_EQ(t[4 * plane + 0], -1.0f);
  // No actors: all background.
  const std::vector<float> empty = lb::bev_targets({}, {}, grid);
  for (std::size_t k = 0; k < plane; ++k) ASSERT_EQ(empty[k], 0.0f);
}

TEST(KittiFiles, LabelInCameraFrameAndCalib) {
  lb::FrameGroundTruth gt;
  gt.actors.push_back(van_at(10.0, 2.0, 0.0));
  lb::SceneActor a;
  a.kind = "van";
  a.state.actor_id = 3;
  // Bottom centre (10, 2, -1.8) -> camera (-2, 1.8, 10); ry = -pi/2; alpha = ry - atan2(-2, 10).
  const double alpha = -M_PI / 2 - std::atan2(-2.0, 10.0);
  char want[200];
  std::snprintf(want, sizeof want,
                "Van 0.00 3 %.4f 0.00 0.00 0.00 0.00 2.5000 2.0000 5.0000 -2.0000 1.8000 "
                "10.0000 -1.5708\n",
                alpha);
  EXPECT_EQ(lb::kitti_label_text(gt, {a}), want);
  gt.actors[0].n_points = 0;  // unseen actors are not labelled
  EXPECT_EQ(lb::kitti_label_text(gt, {a}), "");
  lb::SensorMount m;
  m.T_vehicle_sensor.translation() = Eigen::Vector3d(0, 0, 1.75);
  const std::string calib = lb::kitti_calib_text(m);
  for (const char* key :
       {"P0:", "P1:", "P2:", "P3:", "R0_rect:", "Tr_velo_to_cam:", "Tr_imu_to_velo:"})
    EXPECT_NE(calib.find(key), std::string::npos) << key;
  EXPECT_NE(calib.find("-1.750000000000e+00\n"), std::string::npos);
}

TEST(DatasetConfig, ErrorsNameFileLineAndField) {
  const std::string bad_kind =
      write_yaml("kind.yaml", std::string(kSplits) + "scene:\n  kinds: [van, tram]\n");
  try {
    lb::load_dataset_config(bad_kind);
    FAIL() << "no error";
  } catch (const lb::ConfigError& e) {
    EXPECT_EQ(e.field(), "scene.kinds");
    EXPECT_EQ(e.line(), 5);
  }
  const std::string same_seed = write_yaml(
      "seed.yaml",
      "splits:\n  - {name: train, scenes: 1, seed: 3}\n  - {name: val, scenes: 1, seed: 3}\n");
  EXPECT_THROW(lb::load_dataset_config(same_seed), lb::ConfigError);
  const std::string bad_section = write_yaml(
      "sec.yaml", "splits:\n  - {name: train, scenes: 1, seed: 3, sections: [Nowhere]}\n");
  try {
    lb::load_dataset_config(bad_section);
    FAIL() << "no error";
  } catch (const lb::ConfigError& e) {
    EXPECT_EQ(e.field(), "splits[0].sections");
  }
  const std::string typo = write_yaml("typo.yaml", std::string(kSplits) + "scenes: 3\n");
  EXPECT_THROW(lb::load_dataset_config(typo), lb::ConfigError);
}

TEST(DatasetScenes, HeldOutSectionsAndNoOverlaps) {
  const lb::DatasetConfig c =
      lb::load_dataset_config(std::string(LB_SOURCE_DIR) + "/datasets/tiny.yaml");
  const lb::Track track = lb::load_track(c.track);
  const auto scenes = lb::draw_dataset_scenes(c, track);
  ASSERT_EQ(scenes.size(), 4u);
  for (const auto& s : scenes) {
    const lb::TrackSection* sec = track.section_at(s.ego_s_m);
    ASSERT_NE(sec, nullptr);
    EXPECT_EQ(sec->name, s.split == "val" ? "Ascari" : "Biassono");
    EXPECT_LE(s.actors.size(), 4u);
    EXPECT_GE(s.mount.height_above_ground_m, 1.5);
    EXPECT_LE(s.mount.height_above_ground_m, 2.1);
    for (std::size_t i = 0; i < s.actors.size(); ++i)
      for (std::size_t j = i + 1; j < s.actors.size(); ++j) {
        EXPECT_NE(s.actors[i].state.actor_id, s.actors[j].state.actor_id);
        const double d = (s.actors[i].state.T_world_vehicle.translation() -
                          s.actors[j].state.T_world_vehicle.translation())
                             .head<2>()
                             .norm();
        EXPECT_GT(d, 1.0);
      }
  }
}

TEST(DatasetExport, ByteIdenticalBySeed) {
  lb::DatasetConfig c = lb::load_dataset_config(std::string(LB_SOURCE_DIR) + "/datasets/tiny.yaml");
  const fs::path a = temp_dir("a"), b = temp_dir("b");
  const lb::DatasetSummary sa = lb::generate_dataset(c, a);
  lb::generate_dataset(c, b);
  EXPECT_EQ(sa.frames, 4u);
  EXPECT_EQ(sa.train_frames, 3u);
  EXPECT_EQ(sa.val_frames, 1u);
  EXPECT_GT(sa.labelled_objects, 0u);
  EXPECT_EQ(slurp(a / "ImageSets" / "train.txt"), "000000\n000001\n000002\n");
  EXPECT_EQ(slurp(a / "ImageSets" / "val.txt"), "000003\n");
  std::size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(a)) {
    if (!e.is_regular_file()) continue;
    ++files;
    const fs::path rel = fs::relative(e.path(), a);
    ASSERT_EQ(slurp(e.path()), slurp(b / rel)) << rel;
  }
  EXPECT_EQ(files, 4u * 6 + 2);
  // Points: 16 bytes each; the point labels agree in count.
  const std::size_t bin = fs::file_size(a / "velodyne" / "000000.bin");
  EXPECT_EQ(bin % 16, 0u);
  // Another seed: different frames.
  c.lidar.seed += 1;
  const fs::path d = temp_dir("c");
  lb::generate_dataset(c, d);
  EXPECT_NE(slurp(a / "velodyne" / "000000.bin"), slurp(d / "velodyne" / "000000.bin"));
  for (const fs::path& p : {a, b, d}) fs::remove_all(p);
}
