// The geometric detectors on frames from the Embree LiDAR emulator (VLP-16 at 10 Hz, with its
// range noise), the van mesh at known poses on a flat road.
#include <gtest/gtest.h>

#include <lb/core/pose.hpp>
#include <lb/detectors/geometric.hpp>
#include <lb/sensors/lidar_scanner.hpp>
#include <lb/sim/ray_scene.hpp>
#include <lb/sim/vehicle_mesh.hpp>

#include <lb/testing/lidar_scenes.hpp>

namespace {

constexpr std::uint32_t kVan = 1;

lb::LidarFrame scan_van(double x, double y, double yaw_deg) {
  lb::RayScene scene(lb_test::device(), lb_test::ground());
  scene.add_actor(kVan, lb::make_van_mesh());
  scene.set_actor_pose(kVan, lb::planar_pose(x, y, 0.0, yaw_deg * M_PI / 180.0));
  scene.commit();
  lb::LidarConfig cfg;  // VLP-16, 10 Hz, default noise
  const lb::LidarScanner scanner(cfg);
  const lb::Pose T = lb_test::at(0, 0, 1.8);
  return scanner.scan(scene, T, T, 0.0, 0);
}

Eigen::Vector2d centroid_of(const lb::LidarFrame& f, std::uint32_t actor) {
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  int n = 0;
  for (const auto& p : f.points)
    if (p.actor_id == actor) c += Eigen::Vector2d(p.x, p.y), ++n;
  return n ? Eigen::Vector2d(c / n) : c;
}

lb::DetectionResult detect(const std::string& name, const lb::LidarFrame& f) {
  // One frame: raw clusters (with tracking on, only confirmed tracks are output).
  return lb::detector_registry().create(name, {{"tracking", "false"}})->detect(f);
}

struct Case {
  const char* name;
  double x, y, yaw_deg;
};

class EmulatedVan : public ::testing::TestWithParam<Case> {};

TEST_P(EmulatedVan, GeometricFindsTheVanAtItsVisiblePoints) {
  const Case& c = GetParam();
  const lb::LidarFrame f = scan_van(c.x, c.y, c.yaw_deg);
  const auto r = detect("geometric", f);
  // The van is found once; nothing else in an empty flat world.
  int on_van = 0;
  const lb::Obstacle* van = nullptr;
  for (const auto& o : r.obstacles) {
    int hits = 0;
    for (auto i : o.point_indices) hits += f.points[i].actor_id == kVan;
    if (hits > 0) van = &o, ++on_van;
  }
  ASSERT_EQ(on_van, 1) << c.name;
  EXPECT_EQ(r.obstacles.size(), 1u) << c.name;
  // The paper's centre of symmetry: of the visible cells, so near the visible points (a grid
  // cell is 0.3 m; two faces seen pull the centroid toward the nearer one).
  EXPECT_LT((van->centre.head<2>() - centroid_of(f, kVan)).norm(), 1.2) << c.name;
}

TEST_P(EmulatedVan, RoadPointsAreRemoved) {
  const Case& c = GetParam();
  const lb::LidarFrame f = scan_van(c.x, c.y, c.yaw_deg);
  const auto r = detect("geometric", f);
  size_t road = 0, kept = 0;
  for (const auto& p : f.points) road += p.actor_id == 0;
  for (const auto& o : r.obstacles)
    for (auto i : o.point_indices) kept += f.points[i].actor_id == 0;
  ASSERT_GT(road, 5000u);
  EXPECT_LT(static_cast<double>(kept) / road, 0.01) << c.name;
}

INSTANTIATE_TEST_SUITE_P(Poses, EmulatedVan,
                         ::testing::Values(Case{"behind_10m", 12.5, 0.0, 0.0},
                                           Case{"behind_30m", 32.5, 0.0, 0.0},
                                           Case{"beside_left", 1.0, 5.0, 0.0},
                                           Case{"diagonal_15m", 12.0, -9.0, 30.0}),
                         [](const auto& info) { return std::string(info.param.name); });

// With two faces in view, the L-shape fit recovers the true box: centre and yaw.
TEST(EmulatedVanLShape, DiagonalViewGivesTheTrueBox) {
  const double x = 12.0, y = -9.0, yaw = 30.0 * M_PI / 180.0;
  const lb::LidarFrame f = scan_van(x, y, 30.0);
  const auto r = detect("geometric_lshape", f);
  ASSERT_EQ(r.obstacles.size(), 1u);
  const lb::Obstacle& o = r.obstacles[0];
  // Box centre in the sensor frame (sensor at 1.8 m over the vehicle origin's ground).
  EXPECT_LT((o.centre.head<2>() - Eigen::Vector2d(x, y)).norm(), 0.5);
  EXPECT_NEAR(o.length_m, 5.0, 0.6);
  EXPECT_NEAR(o.width_m, 2.0, 0.4);
  ASSERT_TRUE(o.yaw_rad.has_value());
  const double dyaw = std::remainder(*o.yaw_rad - yaw, M_PI);  // a box's heading is mod 180
  EXPECT_LT(std::abs(dyaw), 3.0 * M_PI / 180.0);
}

}  // namespace
