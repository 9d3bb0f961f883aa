// L-shape rectangle fitting (Zhang et al. 2017) and geometric_lshape: oriented boxes and the
// box size carried by the track.
#include <gtest/gtest.h>

#include <cmath>
#include <lb/core/pose.hpp>
#include <lb/detectors/geometric.hpp>
#include <lb/detectors/lshape.hpp>
#include <random>

#include <lb/testing/synthetic_scene.hpp>

namespace lb {
namespace {

double deg(double rad) { return rad * 180.0 / M_PI; }

// Angle between two box axes, modulo a half turn [deg].
double axis_error_deg(double a_rad, double b_rad) {
  return std::abs(deg(wrap_angle(2.0 * (a_rad - b_rad)) / 2.0));
}

// Points on the two faces of a 5 x 2 m rectangle that a sensor at the origin sees (the
// corner nearest to it and its two edges), with seeded 2 cm noise.
std::vector<Eigen::Vector2f> visible_edges(const Eigen::Vector2d& c, double yaw, double step_m,
                                           std::mt19937_64& rng) {
  std::normal_distribution<double> noise(0.0, 0.02);
  const Eigen::Vector2d u(std::cos(yaw), std::sin(yaw)), v(-u.y(), u.x());
  const double su = (c.dot(u) > 0) ? -1.0 : 1.0, sv = (c.dot(v) > 0) ? -1.0 : 1.0;
  const Eigen::Vector2d corner = c + su * 2.5 * u + sv * 1.0 * v;
  std::vector<Eigen::Vector2f> pts;
  for (double s = 0; s <= 5.0; s += step_m) {
    const Eigen::Vector2d p = corner - su * s * u;
    pts.emplace_back(p.x() + noise(rng), p.y() + noise(rng));
  }
  for (double s = step_m; s <= 2.0; s += step_m) {
    const Eigen::Vector2d p = corner - sv * s * v;
    pts.emplace_back(p.x() + noise(rng), p.y() + noise(rng));
  }
  return pts;
}

class LShapeKnown : public ::testing::TestWithParam<LShapeCriterion> {};

TEST_P(LShapeKnown, YawWithinTwoDegrees) {
  LShapeConfig cfg;
  cfg.criterion = GetParam();
  std::mt19937_64 rng(11);
  for (double yaw_deg : {0.0, 7.0, 30.0, 45.0, 62.0, 89.0, -20.0, 135.0}) {
    const double yaw = yaw_deg * M_PI / 180.0;
    const Eigen::Vector2d c(15.0, -6.0);
    const auto r = fit_lshape(visible_edges(c, yaw, 0.05, rng), cfg);
    ASSERT_TRUE(r.ok);
    EXPECT_LT(axis_error_deg(r.yaw_rad, yaw), 2.0) << yaw_deg;
    EXPECT_NEAR(r.length_m, 5.0, 0.15) << yaw_deg;
    EXPECT_NEAR(r.width_m, 2.0, 0.15) << yaw_deg;
    EXPECT_LT((r.centre - c).norm(), 0.15) << yaw_deg;
    EXPECT_GT(r.yaw_rad, -M_PI / 2);
    EXPECT_LE(r.yaw_rad, M_PI / 2);
  }
}

INSTANTIATE_TEST_SUITE_P(Criteria, LShapeKnown,
                         ::testing::Values(LShapeCriterion::kVariance,
                                           LShapeCriterion::kCloseness));

TEST(LShape, ExactLineAndDegenerateInput) {
  LShapeConfig cfg;
  EXPECT_FALSE(fit_lshape({}, cfg).ok);
  EXPECT_FALSE(fit_lshape({Eigen::Vector2f(1, 2)}, cfg).ok);
  // A rear face only: a 2 m segment across y at x = 10.
  std::vector<Eigen::Vector2f> line;
  for (int i = 0; i <= 20; ++i) line.emplace_back(10.0f, -1.0f + 0.1f * i);
  const auto r = fit_lshape(line, cfg);
  ASSERT_TRUE(r.ok);
  EXPECT_NEAR(r.length_m, 2.0, 1e-5);
  EXPECT_NEAR(r.width_m, 0.0, 1e-5);
  EXPECT_LT(axis_error_deg(r.yaw_rad, M_PI / 2), 0.2);
  EXPECT_NEAR(r.centre.x(), 10.0, 1e-5);
  EXPECT_NEAR(r.centre.y(), 0.0, 1e-5);
}

// geometric_lshape on analytic frames: the oriented box of a van seen on two faces sits on
// the true box centre (not the visible points') with the true yaw. (A face seen within ~15 deg
// of grazing returns too sparsely to stay one component: docs/detectors.md, limitations.)
TEST(GeometricLShape, OrientedBoxOnTrueCentre) {
  auto cfg = parse_geometric_params({{"tracking", "false"}}, true);
  struct Case {
    double x, y, yaw_deg;
  };
  for (const Case& c : {Case{15.0, 5.0, -30.0}, Case{12.0, -6.0, 0.0}, Case{-20.0, 10.0, 40.0},
                        Case{-20.0, 10.0, -50.0}, Case{30.0, 12.0, 75.0}}) {
    test::SyntheticScene scene;
    scene.boxes.push_back(test::van(c.x, c.y, c.yaw_deg * M_PI / 180.0));
    GeometricDetector det(cfg);
    const auto r = det.detect(test::cast_vlp16(scene));
    ASSERT_EQ(r.obstacles.size(), 1u) << c.x;
    const Obstacle& o = r.obstacles[0];
    ASSERT_TRUE(o.yaw_rad.has_value());
    EXPECT_LT(axis_error_deg(*o.yaw_rad, c.yaw_deg * M_PI / 180.0), 2.0) << c.x;
    EXPECT_LT((o.centre.head<2>() - Eigen::Vector2d(c.x, c.y)).norm(), 0.3) << c.x;
    EXPECT_NEAR(o.length_m, 5.0, 0.3) << c.x;
    EXPECT_NEAR(o.width_m, 2.0, 0.3) << c.x;
  }
  const auto timings = GeometricDetector(cfg).detect(LidarFrame{}).timings;
  ASSERT_EQ(timings.size(), 6u);
  EXPECT_EQ(timings[4].stage, "lshape");
}

// Ego and van both at 20 m/s; the van ahead-left at 12 m (side and rear seen) changes into
// the ego's lane, where only its rear is seen. The track keeps the 5 m length and puts the
// centre 2.5 m beyond the rear face; plain geometric reports the rear face only.
TEST(GeometricLShape, LengthKeptWhenSeenFromBehind) {
  GeometricDetector lshape(parse_geometric_params({}, true));
  GeometricDetector plain(parse_geometric_params({}, false));
  Obstacle last, last_plain;
  int reported = 0;
  for (int k = 0; k < 40; ++k) {
    const double t = 0.1 * (k + 1);
    const double lane_y = k < 10 ? 4.0 : std::max(0.0, 4.0 - 0.2 * (k - 10));
    test::SyntheticScene scene;
    scene.boxes.push_back(test::van(12.0, lane_y, 0.0));
    const Pose T_world_sensor = planar_pose(20.0 * t, -50.0, 1.8, 0.3);
    const LidarFrame f = test::cast_vlp16(scene, k, t, T_world_sensor);
    const auto r = lshape.detect(f);
    const auto rp = plain.detect(f);
    if (k >= 2) {
      ASSERT_EQ(r.obstacles.size(), 1u) << k;
      ASSERT_EQ(rp.obstacles.size(), 1u) << k;
      last = r.obstacles[0];
      last_plain = rp.obstacles[0];
      ++reported;
    }
  }
  EXPECT_EQ(reported, 38);
  EXPECT_NEAR(last.length_m, 5.0, 0.3);
  EXPECT_LT((last.centre.head<2>() - Eigen::Vector2d(12.0, 0.0)).norm(), 0.3);
  ASSERT_TRUE(last.yaw_rad.has_value());
  EXPECT_LT(axis_error_deg(*last.yaw_rad, 0.0), 2.0);
  EXPECT_LT(last_plain.length_m, 0.7);                  // the rear face's cells only
  EXPECT_NEAR(last_plain.centre.x(), 12.0 - 2.5, 0.3);  // at the rear face
}

}  // namespace
}  // namespace lb
