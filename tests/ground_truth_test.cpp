// Exact ground truth per LiDAR frame, and the paper's eq. 1 with epoch interpolation.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <lb/core/pose.hpp>
#include <lb/eval/ego_frame.hpp>
#include <lb/eval/ground_truth.hpp>
#include <string>
#include <vector>

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// ---- eq. 1 ----

TEST(EgoFrame, TargetTenMetresAheadAtAnyHeading) {
  const Eigen::Vector2d ego(519000.0, 5051000.0);
  for (double psi_deg : {0.0, 90.0, 180.0, -45.0}) {
    const double psi = psi_deg * kDeg;
    const Eigen::Vector2d target = ego + 10.0 * Eigen::Vector2d(std::cos(psi), std::sin(psi));
    const Eigen::Vector2d z = lb::absolute_to_ego(target, ego, psi);
    EXPECT_NEAR(z.x(), 10.0, 1e-9) << psi_deg;
    EXPECT_NEAR(z.y(), 0.0, 1e-9) << psi_deg;
  }
  // Hand-computed deltas: heading 90 deg (north), target 10 m north -> ahead.
  EXPECT_NEAR(lb::absolute_to_ego({0, 10}, {0, 0}, 90 * kDeg).x(), 10.0, 1e-12);
  // Heading -45 deg: ahead is (+7.0711, -7.0711).
  const Eigen::Vector2d z =
      lb::absolute_to_ego({7.0710678118654755, -7.0710678118654755}, {0, 0}, -45 * kDeg);
  EXPECT_NEAR(z.x(), 10.0, 1e-12);
  EXPECT_NEAR(z.y(), 0.0, 1e-12);
  // Heading 180 deg (west), target 10 m east -> 10 m behind.
  EXPECT_NEAR(lb::absolute_to_ego({10, 0}, {0, 0}, kPi).x(), -10.0, 1e-12);
}

TEST(EgoFrame, TargetFiveMetresToTheLeft) {
  EXPECT_NEAR(lb::absolute_to_ego({0, 5}, {0, 0}, 0.0).y(), 5.0, 1e-12);  // east-bound: left = N
  const Eigen::Vector2d z = lb::absolute_to_ego({-5, 0}, {0, 0}, 90 * kDeg);  // north: left = W
  EXPECT_NEAR(z.x(), 0.0, 1e-12);
  EXPECT_NEAR(z.y(), 5.0, 1e-12);
  const Eigen::Vector2d back = lb::ego_to_absolute(z, {3, 4}, 90 * kDeg);
  EXPECT_NEAR(back.x(), -2.0, 1e-12);
  EXPECT_NEAR(back.y(), 4.0, 1e-12);
}

TEST(EgoFrame, AntennaToCentre) {
  // Van antenna 1.3 m behind and 0.3 m left of its centre; van parallel 10 m ahead.
  const Eigen::Vector2d c = lb::antenna_to_centre({8.7, 0.3}, {-1.3, 0.3}, 0.0);
  EXPECT_NEAR(c.x(), 10.0, 1e-12);
  EXPECT_NEAR(c.y(), 0.0, 1e-12);
  const Eigen::Vector2d r = lb::antenna_to_centre({0.0, 0.0}, {-1.3, 0.3}, 90 * kDeg);
  EXPECT_NEAR(r.x(), 0.3, 1e-12);  // lever rotated: (-0.3, -1.3)
  EXPECT_NEAR(r.y(), 1.3, 1e-12);
}

std::vector<lb::GnssSample> epochs(std::vector<std::pair<double, double>> t_heading_deg) {
  std::vector<lb::GnssSample> out;
  for (const auto& [t, h] : t_heading_deg) {
    lb::GnssSample s;
    s.t_s = t;
    s.position_m = {10.0 * t, 100.0 - 2.0 * t};
    s.up_m = t;
    s.heading_rad = h * kDeg;
    out.push_back(s);
  }
  return out;
}

TEST(EgoFrame, InterpolatesBetweenBracketingEpochs) {
  const auto e = epochs({{0.0, 170.0}, {0.1, 179.0}, {0.2, -179.0}, {0.3, -170.0}});
  const auto mid = lb::interpolate_epochs(e, 0.15);
  ASSERT_TRUE(mid.has_value());
  EXPECT_NEAR(mid->position_m.x(), 1.5, 1e-12);
  EXPECT_NEAR(mid->position_m.y(), 99.7, 1e-12);
  EXPECT_NEAR(mid->up_m, 0.15, 1e-12);
  ASSERT_TRUE(mid->heading_rad.has_value());
  EXPECT_NEAR(std::abs(*mid->heading_rad), kPi, 1e-12);  // through 180, not through 0
  EXPECT_NEAR(*lb::interpolate_epochs(e, 0.175)->heading_rad, -179.5 * kDeg, 1e-12);
  EXPECT_NEAR(lb::interpolate_epochs(e, 0.3)->position_m.x(), 3.0, 1e-12);  // last epoch
  EXPECT_NEAR(lb::interpolate_epochs(e, 0.0)->position_m.x(), 0.0, 1e-12);
}

TEST(EgoFrame, NoValueOutsideEpochsOrAcrossGaps) {
  EXPECT_FALSE(lb::interpolate_epochs({}, 0.0));
  const auto e = epochs({{0.0, 0.0}, {0.1, 0.0}, {0.6, 0.0}, {0.7, 0.0}});
  EXPECT_FALSE(lb::interpolate_epochs(e, -0.01));
  EXPECT_FALSE(lb::interpolate_epochs(e, 0.71));
  EXPECT_FALSE(lb::interpolate_epochs(e, 0.3));  // 0.5 s gap > 0.25 s
  EXPECT_TRUE(lb::interpolate_epochs(e, 0.3, lb::EpochInterpolationConfig{0.6}));
  EXPECT_TRUE(lb::interpolate_epochs(e, 0.65));
}

TEST(EgoFrame, TargetInEgoFrameAtAFrameTime) {
  auto ego = epochs({{0.0, 90.0}, {0.1, 90.0}});
  auto target = ego;
  for (auto& s : target) s.position_m += Eigen::Vector2d(-1.0, 12.0);  // 12 ahead, 1 left
  const auto z = lb::target_in_ego_frame(ego, target, 0.05);
  ASSERT_TRUE(z.has_value());
  EXPECT_NEAR(z->x(), 12.0, 1e-12);
  EXPECT_NEAR(z->y(), 1.0, 1e-12);
  ego[0].heading_rad.reset();
  EXPECT_FALSE(lb::target_in_ego_frame(ego, target, 0.05));
  EXPECT_FALSE(lb::target_in_ego_frame(target, {}, 0.05));
}

// ---- ground truth ----

constexpr std::uint32_t kEgo = 1;

lb::ActorState actor(std::uint32_t id, const std::string& name, double x, double y, double yaw,
                     double l = 5.0, double w = 2.0, double h = 2.5, double speed = 0.0) {
  lb::ActorState a;
  a.actor_id = id;
  a.name = name;
  a.cls = lb::ObjectClass::kBigMotor;
  a.T_world_vehicle = lb::planar_pose(x, y, 0.0, yaw);
  a.length_m = l;
  a.width_m = w;
  a.height_m = h;
  a.speed_mps = speed;
  return a;
}

// A sensor 1.8 m above the ego's footprint centre, at rest.
lb::LidarFrame frame_at(double x, double y, double yaw) {
  lb::LidarFrame f;
  f.index = 7;
  f.t_start_s = 1.0;
  f.t_end_s = 1.1;
  f.T_world_sensor_start = f.T_world_sensor_end = lb::planar_pose(x, y, 1.8, yaw);
  return f;
}

lb::LidarPoint point(float x, float y, float z, std::uint32_t id, float t = 0.1f) {
  lb::LidarPoint p;
  p.x = x, p.y = y, p.z = z, p.actor_id = id, p.time_s = t;
  return p;
}

TEST(GroundTruth, VanDirectlyAheadShowsItsRear) {
  const auto gt = lb::compute_ground_truth(
      frame_at(0, 0, 0), {actor(kEgo, "ego", 0, 0, 0), actor(2, "van", 10, 0, 0)}, kEgo);
  EXPECT_EQ(gt.frame_index, 7u);
  EXPECT_DOUBLE_EQ(gt.t_s, 1.1);
  ASSERT_EQ(gt.actors.size(), 1u);  // the ego is not its own ground truth
  const auto& r = gt.actors[0];
  EXPECT_EQ(r.actor_id, 2u);
  EXPECT_EQ(r.name, "van");
  EXPECT_NEAR((r.box_world.centre - Eigen::Vector3d(10, 0, 1.25)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((r.box_sensor.centre - Eigen::Vector3d(10, 0, -0.55)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(r.box_sensor.yaw_rad, 0.0, 1e-12);
  EXPECT_NEAR(r.distance_m, 10.0, 1e-12);
  EXPECT_NEAR(r.bearing_rad, 0.0, 1e-12);
  EXPECT_EQ(r.visible_faces, lb::kFaceRear);
  EXPECT_EQ(r.n_points, 0u);
  EXPECT_EQ(r.hit_faces, 0u);
}

TEST(GroundTruth, SameGeometryInARotatedWorld) {
  // Ego heading north at (100, 200); the van 10 m north, heading north, rotated 5 deg left.
  const auto gt = lb::compute_ground_truth(frame_at(100, 200, 90 * kDeg),
                                           {actor(2, "van", 100, 210, 95 * kDeg)}, kEgo);
  ASSERT_EQ(gt.actors.size(), 1u);
  const auto& r = gt.actors[0];
  EXPECT_NEAR((r.box_sensor.centre - Eigen::Vector3d(10, 0, -0.55)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(r.box_sensor.yaw_rad, 5 * kDeg, 1e-12);
  EXPECT_NEAR(r.box_world.yaw_rad, 95 * kDeg, 1e-12);
  EXPECT_EQ(r.visible_faces, lb::kFaceRear);
}

TEST(GroundTruth, VisibleFacesOffAxis) {
  const auto gt = lb::compute_ground_truth(
      frame_at(0, 0, 0),
      {actor(2, "ahead_left", 10, 5, 0), actor(3, "ahead_right", 10, -5, 0),
       actor(4, "beside_left", 0, 5, 0), actor(5, "low_car", 10, 0, 0, 4.0, 1.8, 1.4)},
      kEgo);
  ASSERT_EQ(gt.actors.size(), 4u);
  // Ahead-left of the sensor: the sensor is behind and to the van's right.
  EXPECT_EQ(gt.actors[0].visible_faces, lb::kFaceRear | lb::kFaceRight);
  EXPECT_NEAR(gt.actors[0].bearing_rad, std::atan2(5.0, 10.0), 1e-12);
  EXPECT_NEAR(gt.actors[0].distance_m, std::sqrt(125.0), 1e-12);
  EXPECT_EQ(gt.actors[1].visible_faces, lb::kFaceRear | lb::kFaceLeft);
  EXPECT_LT(gt.actors[1].bearing_rad, 0.0);
  EXPECT_EQ(gt.actors[2].visible_faces, lb::kFaceRight);
  EXPECT_EQ(gt.actors[3].visible_faces, lb::kFaceRear | lb::kFaceTop);  // 1.4 m < 1.8 m
  EXPECT_EQ(lb::faces_to_string(gt.actors[0].visible_faces), "rear|right");
  EXPECT_EQ(lb::faces_to_string(0), "none");
}

TEST(GroundTruth, CountsPointsAndTheFacesTheyHit) {
  lb::LidarFrame f = frame_at(0, 0, 0);
  // Van 2 at (10, 5): rear face at x = 7.5, right face at y = 4 (sensor frame = world here).
  f.points = {
      point(7.5f, 4.5f, -0.5f, 2),  point(7.5f, 5.5f, 0.0f, 2),    point(7.5f, 5.0f, 0.4f, 2),
      point(9.0f, 4.0f, -0.3f, 2),  point(11.0f, 4.0f, 0.2f, 2),   point(10.0f, -5.0f, 0.0f, 3),
      point(20.0f, 0.0f, -1.8f, 0), point(0.5f, 0.0f, 0.0f, kEgo), point(3.0f, 3.0f, 0.0f, 99)};
  const auto gt = lb::compute_ground_truth(f,
                                           {actor(kEgo, "ego", 0, 0, 0), actor(2, "van", 10, 5, 0),
                                            actor(3, "car", 10, -5, 0), actor(4, "far", 80, 0, 0)},
                                           kEgo);
  ASSERT_EQ(gt.actors.size(), 3u);
  EXPECT_EQ(gt.actors[0].n_points, 5u);
  EXPECT_EQ(gt.actors[0].hit_faces, lb::kFaceRear | lb::kFaceRight);
  EXPECT_EQ(gt.actors[1].n_points, 1u);
  EXPECT_EQ(gt.actors[2].n_points, 0u);
  EXPECT_EQ(gt.actors[2].hit_faces, 0u);
}

TEST(GroundTruth, MovingTargetPointsUseTheirFiringTime) {
  // Ego and van both at 20 m/s east; sweep 0.1 s. A point fired at the sweep start hits the
  // van's rear where it was then: 2 m further back in the world, same place relative to the
  // sensor. It must still count as the rear face, and one on the right flank as the right.
  lb::LidarFrame f = frame_at(0, 0, 0);
  f.T_world_sensor_start = lb::planar_pose(-2.0, 0.0, 1.8, 0.0);
  f.points = {point(7.5f, 0.2f, -0.5f, 2, 0.0f), point(9.5f, -1.0f, -0.5f, 2, 0.0f)};
  const auto gt = lb::compute_ground_truth(f, {actor(2, "van", 10, 0, 0, 5, 2, 2.5, 20.0)}, kEgo);
  ASSERT_EQ(gt.actors.size(), 1u);
  EXPECT_EQ(gt.actors[0].n_points, 2u);
  EXPECT_EQ(gt.actors[0].hit_faces, lb::kFaceRear | lb::kFaceRight);
}

TEST(GroundTruth, EmptyFrameAndNoActors) {
  EXPECT_TRUE(lb::compute_ground_truth(frame_at(0, 0, 0), {}, kEgo).actors.empty());
  EXPECT_TRUE(lb::compute_ground_truth(frame_at(0, 0, 0), {actor(kEgo, "ego", 0, 0, 0)}, kEgo)
                  .actors.empty());
  lb::LidarFrame f = frame_at(0, 0, 0);
  f.points = {point(1, 1, 1, 5)};
  EXPECT_TRUE(lb::compute_ground_truth(f, {}, kEgo).actors.empty());
}

TEST(GroundTruth, CsvHasHeaderAndOneRowPerActor) {
  const auto dir = std::filesystem::temp_directory_path() / "lb_gt_test";
  std::filesystem::create_directories(dir);
  const auto path = dir / "gt.csv";
  std::filesystem::remove(path);
  {
    lb::GtCsvWriter w(path);
    w.append(lb::compute_ground_truth(frame_at(0, 0, 0), {actor(2, "van", 10, 0, 0)}, kEgo));
    w.append(lb::compute_ground_truth(frame_at(0, 0, 0), {}, kEgo));
    EXPECT_FALSE(std::filesystem::exists(path));
    w.commit();
  }
  std::ifstream in(path);
  std::string header, row, extra;
  std::getline(in, header);
  std::getline(in, row);
  EXPECT_EQ(header, lb::GtCsvWriter::header());
  EXPECT_EQ(row.rfind("7,1.100000,2,van,", 0), 0u) << row;
  EXPECT_NE(row.find(",10.0000,0.0000,1.2500,5.0000,2.0000,2.5000,"), std::string::npos) << row;
  EXPECT_NE(row.find(",rear,none"), std::string::npos) << row;
  EXPECT_FALSE(std::getline(in, extra));
}

}  // namespace
