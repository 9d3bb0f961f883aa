// The synthetic dataset and the KITTI writers: file formats with exact values, the camera's
// boxes, occlusion and difficulty, config errors, determinism, a run's tracking sequence.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <lb/core/error.hpp>
#include <lb/dataset/dataset.hpp>
#include <lb/runner/runner.hpp>
#include <lb/scenarios/scenario_yaml.hpp>
#include <lb/scenarios/track_yaml.hpp>
#include <lb/sim/ray_scene.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "test_util.hpp"

namespace fs = std::filesystem;

namespace {

using lb_test::slurp;

// Per process: ctest runs this file's tests as parallel processes, and each write_yaml clears
// the folder (two of them racing failed one with "Directory not empty").
fs::path temp_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("lb_dataset_test_" + std::to_string(::getpid()) + "_" + name);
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
  // Corners: camera x in {-3, -1}, y in {-0.7, 1.8}, z in {7.5, 12.5}; all inside the image.
  const double alpha = -M_PI / 2 - std::atan2(-2.0, 10.0);
  const double f = lb::kCameraFocalPx, cx = lb::kCameraCxPx, cy = lb::kCameraCyPx;
  char want[200];
  std::snprintf(want, sizeof want,
                "Van 0.00 0 %.4f %.2f %.2f %.2f %.2f 2.5000 2.0000 5.0000 -2.0000 1.8000 "
                "10.0000 -1.5708\n",
                alpha, cx - 3 * f / 7.5, cy - 0.7 * f / 7.5, cx - f / 12.5, cy + 1.8 * f / 7.5);
  const lb::DatasetCameraConfig cam;
  EXPECT_EQ(lb::kitti_label_text(lb::kitti_objects(gt, {a}, {1.0}, cam)), want);
  // Without a visible fraction the occlusion is unknown (3).
  EXPECT_EQ(lb::kitti_objects(gt, {a}, {}, cam).at(0).occluded, 3);
  EXPECT_EQ(lb::kitti_objects(gt, {a}, {0.5}, cam).at(0).occluded, 1);
  gt.actors[0].n_points = 0;  // unseen actors are not labelled
  EXPECT_EQ(lb::kitti_label_text(lb::kitti_objects(gt, {a}, {1.0}, cam)), "");
  EXPECT_EQ(lb::kitti_label_text({}), "");
  EXPECT_TRUE(lb::kitti_objects({}, {}, {}, cam).empty());
  lb::SensorMount m;
  m.T_vehicle_sensor.translation() = Eigen::Vector3d(0, 0, 1.75);
  const std::string calib = lb::kitti_calib_text(m);
  for (const char* key :
       {"P0:", "P1:", "P2:", "P3:", "R0_rect:", "Tr_velo_to_cam:", "Tr_imu_to_velo:"})
    EXPECT_NE(calib.find(key), std::string::npos) << key;
  EXPECT_NE(calib.find("-1.750000000000e+00\n"), std::string::npos);
  // P2 is the second row block: focal length, principal point.
  EXPECT_NE(calib.find("P2: 7.215377000000e+02 0.000000000000e+00 6.095593000000e+02"),
            std::string::npos);
}

TEST(KittiFiles, OnlyObjectsInTheImageAreLabelled) {
  lb::SceneActor a;
  a.kind = "van";
  a.state.actor_id = 3;
  lb::FrameGroundTruth gt;
  gt.actors.push_back(van_at(-10.0, 0.0, 0.0));  // behind the camera
  gt.actors.push_back(van_at(0.0, 10.0, 0.0));   // beside it, left of the image
  lb::DatasetCameraConfig cam;
  EXPECT_TRUE(lb::kitti_objects(gt, {a}, {1.0, 1.0}, cam).empty());
  cam.labels_outside_camera = true;
  const auto all = lb::kitti_objects(gt, {a}, {1.0, 1.0}, cam);
  ASSERT_EQ(all.size(), 2u);
  // Bottom centre at camera (0, 1.8, -10): alpha = -pi/2 - atan2(0, -10) = pi/2 (wrapped).
  EXPECT_EQ(lb::kitti_label_text({all[0]}).substr(0, 37), "Van 1.00 3 1.5708 0.00 0.00 0.00 0.00");
  EXPECT_EQ(all[1].truncated, 1.0);
  EXPECT_EQ(all[1].occluded, 3);
  a.state.actor_id = 4;  // the labelled actor missing from the scene's list: an error
  EXPECT_THROW(lb::kitti_objects(gt, {a}, {}, cam), std::invalid_argument);
}

TEST(Camera, BoxProjectsToCornersClippedToTheImage) {
  const double f = lb::kCameraFocalPx, cx = lb::kCameraCxPx, cy = lb::kCameraCyPx;
  // Straight ahead at 10 m: the near face (x = 7.5) spans camera x -1..1, y -0.7..1.8.
  const auto ahead = lb::project_box_to_image(van_at(10.0, 0.0, 0.0).box_sensor);
  ASSERT_TRUE(ahead);
  EXPECT_NEAR(ahead->left, cx - f / 7.5, 1e-9);
  EXPECT_NEAR(ahead->right, cx + f / 7.5, 1e-9);
  EXPECT_NEAR(ahead->top, cy - 0.7 * f / 7.5, 1e-9);
  EXPECT_NEAR(ahead->bottom, cy + 1.8 * f / 7.5, 1e-9);
  EXPECT_EQ(ahead->truncated, 0.0);
  EXPECT_EQ(lb::kitti_difficulty(ahead->bottom - ahead->top, 0, ahead->truncated), 0);
  // 8 m to the left: camera x -9..-7, the left part leaves the image at u = 0.
  const auto left = lb::project_box_to_image(van_at(10.0, 8.0, 0.0).box_sensor);
  ASSERT_TRUE(left);
  const double u0 = cx - 9 * f / 7.5, u1 = cx - 7 * f / 12.5;
  EXPECT_EQ(left->left, 0.0);
  EXPECT_NEAR(left->right, u1, 1e-9);
  EXPECT_NEAR(left->truncated, 1.0 - u1 / (u1 - u0), 1e-12);
  // Far away and small: below the 25 px of moderate and hard.
  const auto far = lb::project_box_to_image(van_at(80.0, 0.0, 0.0).box_sensor);
  ASSERT_TRUE(far);
  EXPECT_NEAR(far->bottom - far->top, 2.5 * f / 77.5, 1e-9);
  EXPECT_EQ(lb::kitti_difficulty(far->bottom - far->top, 0, 0.0), -1);
  // Behind the camera, beside the image: nothing.
  EXPECT_FALSE(lb::project_box_to_image(van_at(-10.0, 0.0, 0.0).box_sensor));
  EXPECT_FALSE(lb::project_box_to_image(van_at(0.0, 10.0, 0.0).box_sensor));
  EXPECT_FALSE(lb::project_box_to_image(lb::Box3{}));  // an empty box has no area
  // A box around the camera: clipped at the near plane, its image covers the whole image.
  const auto around = lb::project_box_to_image(van_at(0.0, 0.0, 0.0).box_sensor);
  ASSERT_TRUE(around);
  EXPECT_EQ(around->left, 0.0);
  EXPECT_EQ(around->right, lb::kImageWidthPx - 1.0);
  EXPECT_GT(around->truncated, 0.5);
}

TEST(Camera, OcclusionAndDifficultyLevels) {
  const lb::DatasetCameraConfig cam;  // 0.8 and 0.4
  EXPECT_EQ(lb::occlusion_level(1.0, cam), 0);
  EXPECT_EQ(lb::occlusion_level(0.8, cam), 0);
  EXPECT_EQ(lb::occlusion_level(0.79, cam), 1);
  EXPECT_EQ(lb::occlusion_level(0.4, cam), 1);
  EXPECT_EQ(lb::occlusion_level(0.39, cam), 2);
  EXPECT_EQ(lb::occlusion_level(0.0, cam), 2);
  EXPECT_EQ(lb::occlusion_level(-1.0, cam), 3);
  EXPECT_EQ(lb::kitti_difficulty(40.0, 0, 0.15), 0);
  EXPECT_EQ(lb::kitti_difficulty(39.9, 0, 0.0), 1);
  EXPECT_EQ(lb::kitti_difficulty(40.0, 0, 0.16), 1);
  EXPECT_EQ(lb::kitti_difficulty(40.0, 1, 0.0), 1);
  EXPECT_EQ(lb::kitti_difficulty(25.0, 1, 0.30), 1);
  EXPECT_EQ(lb::kitti_difficulty(25.0, 1, 0.31), 2);
  EXPECT_EQ(lb::kitti_difficulty(25.0, 2, 0.50), 2);
  EXPECT_EQ(lb::kitti_difficulty(25.0, 2, 0.51), -1);
  EXPECT_EQ(lb::kitti_difficulty(24.9, 0, 0.0), -1);
  EXPECT_EQ(lb::kitti_difficulty(500.0, 3, 0.0), -1);  // unknown occlusion: no level
}

TEST(Camera, VisibilityCountsRaysThatReachTheActorUnblocked) {
  // A 2 m cube 10 m ahead of a camera at the origin; a wall at x = 5 m hides what lies below
  // z = 0: the lower 10 of the 20 ray rows (all of which reach the cube's near face).
  auto run = [](double wall_top_m, bool with_wall, std::uint32_t asked_id) {
    lb::TriangleMesh wall;
    if (with_wall)
      wall.add_box({5.0f, -10.0f, -10.0f}, {5.1f, 10.0f, static_cast<float>(wall_top_m)},
                   lb::Material::kConcrete);
    lb::RayScene scene(std::make_shared<lb::RayDevice>(), wall);
    lb::TriangleMesh cube;
    cube.add_box({-1, -1, -1}, {1, 1, 1}, lb::Material::kVehicleBody);
    scene.add_actor(7, cube);
    lb::Pose T = lb::Pose::Identity();
    T.translation() = Eigen::Vector3d(10, 0, 0);
    scene.set_actor_pose(7, T);
    scene.commit();
    lb::Box3 box;
    box.centre = Eigen::Vector3d(10, 0, 0);
    box.length_m = box.width_m = box.height_m = 2.0;
    const auto image = lb::project_box_to_image(box);
    EXPECT_TRUE(image);
    return lb::camera_visibility(scene, lb::Pose::Identity(), box, asked_id, *image, 20);
  };
  EXPECT_EQ(run(0.0, false, 7), 1.0);
  EXPECT_EQ(run(0.0, true, 7), 0.5);
  EXPECT_EQ(run(10.0, true, 7), 0.0);
  EXPECT_EQ(run(0.0, false, 8), -1.0);  // no such actor: no ray reaches it
}

TEST(Camera, PlaceholderImageIsABlackPngOfTheImageSize) {
  const std::string png = lb::placeholder_png_bytes();
  EXPECT_LT(png.size(), 4096u);
  const cv::Mat img =
      cv::imdecode(std::vector<uchar>(png.begin(), png.end()), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(img.cols, lb::kImageWidthPx);
  EXPECT_EQ(img.rows, lb::kImageHeightPx);
  EXPECT_EQ(img.channels(), 3);
  EXPECT_EQ(cv::countNonZero(img.reshape(1)), 0);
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
  const std::string rays =
      write_yaml("rays.yaml", std::string(kSplits) + "camera:\n  visibility_rays: 0\n");
  try {
    lb::load_dataset_config(rays);
    FAIL() << "no error";
  } catch (const lb::ConfigError& e) {
    EXPECT_EQ(e.field(), "camera.visibility_rays");
    EXPECT_EQ(e.line(), 5);
  }
  const std::string levels =
      write_yaml("levels.yaml", std::string(kSplits) +
                                    "camera: {fully_visible_min: 0.3, partly_visible_min: 0.5}\n");
  try {
    lb::load_dataset_config(levels);
    FAIL() << "no error";
  } catch (const lb::ConfigError& e) {
    EXPECT_EQ(e.field(), "camera.fully_visible_min");
  }
  const std::string split_name =
      write_yaml("split.yaml", "splits:\n  - {name: tset, scenes: 1, seed: 3}\n");
  try {
    lb::load_dataset_config(split_name);
    FAIL() << "no error";
  } catch (const lb::ConfigError& e) {
    EXPECT_EQ(e.field(), "splits[0].name");
  }
  const std::string three = write_yaml(
      "three.yaml",
      "splits:\n  - {name: train, scenes: 1, seed: 3}\n  - {name: val, scenes: 1, seed: 4}\n"
      "  - {name: test, scenes: 1, seed: 3}\n");
  EXPECT_THROW(lb::load_dataset_config(three), lb::ConfigError);  // test reuses train's seed
  const lb::DatasetConfig ok = lb::load_dataset_config(
      write_yaml("camera.yaml", std::string(kSplits) + "camera: {labels_outside_camera: true}\n"));
  EXPECT_TRUE(ok.camera.labels_outside_camera);
  EXPECT_TRUE(ok.camera.write_images);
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

// scene.headings: with no jitter every actor's heading is the track direction turned by exactly
// one class's angle (0, 180, +-angled_deg, +-90 deg), every class occurs, and a mix with only
// `along` draws nothing more than the default (the same scenes as before the option).
double heading_off_track(const lb::SceneActor& a, const lb::Track& track) {
  const Eigen::Matrix3d R = a.state.T_world_vehicle.linear();
  const double d = std::atan2(R(1, 0), R(0, 0)) - track.at(a.state.s_m).heading_rad;
  return std::remainder(d, 2 * M_PI);  // (-pi, pi]
}

TEST(DatasetScenes, HeadingClassesTurnActorsByExactAngles) {
  lb::DatasetConfig c = lb::load_dataset_config(std::string(LB_SOURCE_DIR) + "/datasets/tiny.yaml");
  const lb::Track track = lb::load_track(c.track);
  c.yaw_jitter_deg = 0.0;
  c.splits[0].scenes = 40;
  c.headings = {1.0, 1.0, 1.0, 1.0, 30.0};
  const double deg = M_PI / 180.0;
  const double classes[6] = {0.0, M_PI, 30 * deg, -30 * deg, 90 * deg, -90 * deg};
  int seen[6] = {};
  std::size_t actors = 0;
  for (const lb::DatasetScene& s : lb::draw_dataset_scenes(c, track))
    for (const lb::SceneActor& a : s.actors) {
      const double d = heading_off_track(a, track);
      int k = 0;
      while (k < 6 && std::abs(std::remainder(d - classes[k], 2 * M_PI)) > 1e-6) ++k;
      ASSERT_LT(k, 6) << "heading " << d / deg << " deg off the track";
      ++seen[k];
      ++actors;
    }
  ASSERT_GT(actors, 60u);
  for (int k = 0; k < 6; ++k) EXPECT_GT(seen[k], 0) << "class " << classes[k] / deg << " deg";

  c.headings = {0.0, 1.0, 0.0, 0.0, 45.0};  // oncoming only
  for (const lb::DatasetScene& s : lb::draw_dataset_scenes(c, track))
    for (const lb::SceneActor& a : s.actors)
      EXPECT_NEAR(std::abs(heading_off_track(a, track)), M_PI, 1e-6);

  lb::DatasetConfig along = c, plain = c;
  along.headings = {3.0, 0.0, 0.0, 0.0, 45.0};
  plain.headings = lb::DatasetHeadingMix{};
  const auto a = lb::draw_dataset_scenes(along, track), b = lb::draw_dataset_scenes(plain, track);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(a[i].actors.size(), b[i].actors.size());
    for (std::size_t j = 0; j < a[i].actors.size(); ++j) {
      EXPECT_TRUE(
          a[i].actors[j].state.T_world_vehicle.isApprox(b[i].actors[j].state.T_world_vehicle, 0.0));
      EXPECT_NEAR(heading_off_track(a[i].actors[j], track), 0.0, 1e-9);
    }
  }
  std::mt19937_64 r1(7), r2(7);
  EXPECT_EQ(lb::draw_heading_offset_rad(r1, along.headings), 0.0);
  EXPECT_EQ(r1(), r2());  // no draw was made
}

TEST(DatasetConfig, HeadingMixIsValidated) {
  const auto field_of = [](const std::string& name, const std::string& block) {
    try {
      lb::load_dataset_config(write_yaml(name, std::string(kSplits) + block));
    } catch (const lb::ConfigError& e) {
      return e.field() + "@" + std::to_string(e.line());
    }
    return std::string("no error");
  };
  EXPECT_EQ(field_of("neg.yaml", "scene:\n  headings: {oncoming: -1}\n"),
            "scene.headings.oncoming@5");
  EXPECT_EQ(field_of("zero.yaml", "scene:\n  headings: {along: 0}\n"), "scene.headings.along@5");
  EXPECT_EQ(field_of("angle.yaml", "scene:\n  headings: {angled: 1, angled_deg: 90}\n"),
            "scene.headings.angled_deg@5");
  EXPECT_EQ(field_of("typo.yaml", "scene:\n  headings: {parked: 1}\n"), "scene.headings.parked@5");
  const lb::DatasetConfig ok = lb::load_dataset_config(write_yaml(
      "mix.yaml", std::string(kSplits) + "scene:\n  headings: {crossing: 2, angled_deg: 60}\n"));
  EXPECT_EQ(ok.headings.along, 1.0);
  EXPECT_EQ(ok.headings.crossing, 2.0);
  EXPECT_EQ(ok.headings.oncoming, 0.0);
  EXPECT_EQ(ok.headings.angled_deg, 60.0);
  const lb::DatasetConfig apollo =
      lb::load_dataset_config(std::string(LB_SOURCE_DIR) + "/datasets/fcnn_apollo_train.yaml");
  EXPECT_EQ(apollo.lidar.spec.name, "hdl64e");
  EXPECT_EQ(apollo.lidar.spec.lasers.size(), 64u);
  EXPECT_EQ(apollo.grid.cells, 672);
  EXPECT_EQ(apollo.grid.range_m, 70.0);
  EXPECT_EQ(apollo.grid.channels, 6);
}

TEST(DatasetExport, ByteIdenticalBySeed) {
  lb::DatasetConfig c = lb::load_dataset_config(std::string(LB_SOURCE_DIR) + "/datasets/tiny.yaml");
  const fs::path a = temp_dir("a"), b = temp_dir("b");
  const lb::DatasetSummary sa = lb::generate_dataset(c, a);
  lb::generate_dataset(c, b);
  EXPECT_EQ(sa.frames, 4u);
  EXPECT_EQ(sa.train_frames, 3u);
  EXPECT_EQ(sa.val_frames, 1u);
  EXPECT_EQ(sa.test_frames, 0u);
  EXPECT_GT(sa.labelled_objects, 0u);
  EXPECT_LE(sa.difficulty[0] + sa.difficulty[1] + sa.difficulty[2], sa.labelled_objects);
  // The KITTI object layout of OpenPCDet's create_kitti_infos and mmdet3d's create_data.py.
  for (const char* d : {"velodyne", "label_2", "calib", "image_2"})
    EXPECT_TRUE(fs::is_directory(a / "training" / d)) << d;
  EXPECT_FALSE(fs::exists(a / "testing"));
  EXPECT_EQ(slurp(a / "ImageSets" / "train.txt"), "000000\n000001\n000002\n");
  EXPECT_EQ(slurp(a / "ImageSets" / "val.txt"), "000003\n");
  EXPECT_TRUE(fs::is_regular_file(a / "ImageSets" / "test.txt"));
  EXPECT_EQ(slurp(a / "ImageSets" / "test.txt"), "");
  EXPECT_EQ(slurp(a / "training" / "image_2" / "000003.png"), lb::placeholder_png_bytes());
  std::size_t files = 0, lines = 0;
  for (const auto& e : fs::recursive_directory_iterator(a)) {
    if (!e.is_regular_file()) continue;
    ++files;
    const fs::path rel = fs::relative(e.path(), a);
    ASSERT_EQ(slurp(e.path()), slurp(b / rel)) << rel;
    if (rel.parent_path() != fs::path("training") / "label_2") continue;
    // Every label lies in front of the camera with its 2D box inside the image.
    std::istringstream in(slurp(e.path()));
    std::string type;
    double trunc, alpha, l, t, r, btm, h, w, len, x, y, z, ry;
    int occ;
    while (in >> type >> trunc >> occ >> alpha >> l >> t >> r >> btm >> h >> w >> len >> x >> y >>
           z >> ry) {
      ++lines;
      EXPECT_GE(l, 0.0);
      EXPECT_LT(l, r);
      EXPECT_LE(r, lb::kImageWidthPx - 1.0);
      EXPECT_GE(t, 0.0);
      EXPECT_LT(t, btm);
      EXPECT_LE(btm, lb::kImageHeightPx - 1.0);
      EXPECT_GT(z, 0.0);
      EXPECT_GE(occ, 0);
      EXPECT_LE(occ, 3);
      EXPECT_LE(trunc, 1.0);
    }
  }
  EXPECT_EQ(lines, sa.labelled_objects);
  // velodyne, label_2, calib, image_2, targets, features, point_labels per frame; 3 ImageSets.
  EXPECT_EQ(files, 4u * 7 + 3);
  // Points: 16 bytes each; the point labels agree in count.
  const std::size_t bin = fs::file_size(a / "training" / "velodyne" / "000000.bin");
  EXPECT_EQ(bin % 16, 0u);
  // Another seed: different frames.
  c.lidar.seed += 1;
  const fs::path d = temp_dir("c");
  lb::generate_dataset(c, d);
  EXPECT_NE(slurp(a / "training" / "velodyne" / "000000.bin"),
            slurp(d / "training" / "velodyne" / "000000.bin"));
  for (const fs::path& p : {a, b, d}) fs::remove_all(p);
}

TEST(DatasetExport, TestSplitGoesToTestingAndImagesCanBeSkipped) {
  lb::DatasetConfig c = lb::load_dataset_config(std::string(LB_SOURCE_DIR) + "/datasets/tiny.yaml");
  c.splits[0].scenes = 1;
  c.splits[1].name = "test";
  c.camera.write_images = false;
  c.write_features = false;
  const fs::path a = temp_dir("test_split");
  const lb::DatasetSummary s = lb::generate_dataset(c, a, false);
  EXPECT_EQ(s.train_frames, 1u);
  EXPECT_EQ(s.val_frames, 0u);
  EXPECT_EQ(s.test_frames, 1u);
  EXPECT_EQ(slurp(a / "ImageSets" / "train.txt"), "000000\n");
  EXPECT_EQ(slurp(a / "ImageSets" / "val.txt"), "");
  EXPECT_EQ(slurp(a / "ImageSets" / "test.txt"), "000001\n");
  EXPECT_TRUE(fs::is_regular_file(a / "training" / "velodyne" / "000000.bin"));
  EXPECT_TRUE(fs::is_regular_file(a / "testing" / "velodyne" / "000001.bin"));
  EXPECT_TRUE(fs::is_regular_file(a / "testing" / "calib" / "000001.txt"));
  EXPECT_FALSE(fs::exists(a / "training" / "velodyne" / "000001.bin"));
  EXPECT_FALSE(fs::exists(a / "training" / "image_2"));
  EXPECT_FALSE(fs::exists(a / "testing" / "image_2"));
  EXPECT_TRUE(fs::is_regular_file(a / "targets" / "000001.npy"));
  fs::remove_all(a);
}

TEST(KittiTracking, LabelLinesAndCalibKeys) {
  lb::FrameGroundTruth gt;
  gt.actors.push_back(van_at(10.0, 2.0, 0.0));
  lb::SceneActor a;
  a.kind = "van";
  a.state.actor_id = 3;
  const auto objects = lb::kitti_objects(gt, {a}, {0.5}, {});
  const double alpha = -M_PI / 2 - std::atan2(-2.0, 10.0);
  const double f = lb::kCameraFocalPx, cx = lb::kCameraCxPx, cy = lb::kCameraCyPx;
  char want[200];
  std::snprintf(want, sizeof want,
                "7 3 Van 0 1 %.4f %.2f %.2f %.2f %.2f 2.5000 2.0000 5.0000 -2.0000 1.8000 "
                "10.0000 -1.5708\n",
                alpha, cx - 3 * f / 7.5, cy - 0.7 * f / 7.5, cx - f / 12.5, cy + 1.8 * f / 7.5);
  EXPECT_EQ(lb::kitti_tracking_label_text(7, objects), want);
  EXPECT_EQ(lb::kitti_tracking_label_text(7, {}), "");
  EXPECT_EQ(lb::kitti_tracking_truncation(0.0), 0);
  EXPECT_EQ(lb::kitti_tracking_truncation(0.3), 1);
  EXPECT_EQ(lb::kitti_tracking_truncation(1.0), 2);
  lb::SensorMount m;
  m.T_vehicle_sensor.translation() = Eigen::Vector3d(0, 0, 1.75);
  const std::string calib = lb::kitti_tracking_calib_text(m);
  EXPECT_NE(calib.find("\nR_rect 1.000000000000e+00 "), std::string::npos);
  EXPECT_NE(calib.find("\nTr_velo_cam 0.000000000000e+00 -1.0"), std::string::npos);
  EXPECT_NE(calib.find("\nTr_imu_velo "), std::string::npos);
  EXPECT_EQ(calib.find("R0_rect"), std::string::npos);
  EXPECT_EQ(calib.substr(0, 40), lb::kitti_calib_text(m).substr(0, 40));  // the same P0
}

TEST(KittiTracking, ARunWritesOneLabelledSequence) {
  lb::ScenarioConfig cfg =
      lb::load_scenario_file(std::string(LB_SOURCE_DIR) + "/scenarios/ci/following.yaml");
  cfg.duration_s = 1.0;  // about 10 sweeps at 10 Hz
  cfg.detectors.clear();
  cfg.assertions.clear();
  cfg.outputs.kitti_tracking = true;
  lb::RunOptions opt;
  opt.out_dir = temp_dir("tracking_run");
  opt.progress = false;
  lb::run_scenario(cfg, opt);
  const fs::path t = opt.out_dir / "kitti_tracking" / "training";
  // As many clouds as the run has LiDAR frames, numbered from 0.
  const auto frames =
      nlohmann::json::parse(slurp(opt.out_dir / "lidar_frames.json"))["frames"].size();
  ASSERT_GT(frames, 5u);
  std::size_t bins = 0;
  for (const auto& e : fs::directory_iterator(t / "velodyne" / "0000")) bins += e.is_regular_file();
  EXPECT_EQ(bins, frames);
  char last[16];
  std::snprintf(last, sizeof last, "%06zu", frames - 1);
  EXPECT_TRUE(fs::is_regular_file(t / "velodyne" / "0000" / (std::string(last) + ".bin")));
  EXPECT_TRUE(fs::is_regular_file(t / "image_02" / "0000" / (std::string(last) + ".png")));
  EXPECT_EQ(slurp(t / "calib" / "0000.txt"), lb::kitti_tracking_calib_text(cfg.lidar.mount));
  // The van (vehicle 2, track id 2) 25 m ahead: one line per frame, never the ego (id 1).
  std::istringstream in(slurp(t / "label_02" / "0000.txt"));
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    int frame = -1, id = -1;
    std::string type;
    ls >> frame >> id >> type;
    EXPECT_EQ(frame, n) << line;
    EXPECT_EQ(id, 2) << line;
    EXPECT_EQ(type, "Van") << line;
    ++n;
  }
  EXPECT_EQ(n, static_cast<int>(frames));
  fs::remove_all(opt.out_dir);
}

TEST(KittiTracking, RunsMergeIntoNumberedSequences) {
  const fs::path root = temp_dir("merge");
  auto fake_run = [&](const std::string& name, const std::string& labels, bool images) {
    const fs::path t = root / name / "kitti_tracking" / "training";
    fs::create_directories(t / "velodyne" / "0000");
    fs::create_directories(t / "label_02");
    fs::create_directories(t / "calib");
    std::ofstream(t / "velodyne" / "0000" / "000000.bin") << name;
    std::ofstream(t / "label_02" / "0000.txt") << labels;
    std::ofstream(t / "calib" / "0000.txt") << "calib " << name;
    if (images) {
      fs::create_directories(t / "image_02" / "0000");
      std::ofstream(t / "image_02" / "0000" / "000000.png") << "png " << name;
    }
    return root / name;
  };
  const fs::path a = fake_run("a", "0 2 Van\n", true), b = fake_run("b", "", false);
  const fs::path out = root / "out";
  EXPECT_EQ(lb::merge_kitti_tracking({a, b}, out), 2u);
  const fs::path t = out / "training";
  EXPECT_EQ(slurp(t / "velodyne" / "0000" / "000000.bin"), "a");
  EXPECT_EQ(slurp(t / "velodyne" / "0001" / "000000.bin"), "b");
  EXPECT_EQ(slurp(t / "label_02" / "0000.txt"), "0 2 Van\n");
  EXPECT_EQ(slurp(t / "label_02" / "0001.txt"), "");
  EXPECT_TRUE(fs::is_regular_file(t / "label_02" / "0001.txt"));
  EXPECT_EQ(slurp(t / "calib" / "0001.txt"), "calib b");
  EXPECT_EQ(slurp(t / "image_02" / "0000" / "000000.png"), "png a");
  EXPECT_FALSE(fs::exists(t / "image_02" / "0001"));
  // A folder that is no tracking run: an error naming it, and nothing written.
  const fs::path out2 = root / "out2";
  try {
    lb::merge_kitti_tracking({a, root / "nope"}, out2);
    FAIL() << "no error";
  } catch (const lb::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("nope"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(out2));
  EXPECT_EQ(lb::merge_kitti_tracking({}, out2), 0u);
  EXPECT_FALSE(fs::exists(out2));
  fs::remove_all(root);
}
