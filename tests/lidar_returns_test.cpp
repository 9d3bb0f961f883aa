// The LiDAR return model: noise, dropout, thresholds, intensity, echoes and dual returns,
// determinism and the two ray paths.
#include <gtest/gtest.h>

#include <cmath>
#include <lb/sensors/lidar_returns.hpp>
#include <map>

#include <lb/testing/lidar_scenes.hpp>

namespace {

using namespace lb_test;  // NOLINT: test helpers

// Range residuals of a flat-ground scan against the exact ranges.
std::vector<double> ground_residuals(const lb::LidarConfig& cfg, const lb::LidarFrame& f) {
  std::vector<double> r;
  const std::vector<int> laser = lb::lasers_of_rings(cfg.spec);
  for (const auto& p : f.points) {
    const lb::LidarLaser& L = cfg.spec.lasers[std::size_t(laser[p.ring])];
    const double dz = p.z - L.vertical_offset_m;
    const double range = std::sqrt(p.x * p.x + p.y * p.y + dz * dz);
    r.push_back(range - (1.8 + L.vertical_offset_m) / std::sin(-L.elevation_deg * kDeg));
  }
  return r;
}

TEST(LidarReturns, NoiseMatchesItsSigma) {
  lb::RayScene scene(device(), ground());
  lb::LidarConfig cfg;
  cfg.range_noise_sigma_m = 0.03;
  cfg.seed = 42;
  const auto f = lb::LidarScanner(cfg).scan(scene, at(0, 0, 1.8), at(0, 0, 1.8), 0.0, 0);
  const auto r = ground_residuals(cfg, f);
  double mean = 0, var = 0;
  for (double v : r) mean += v;
  mean /= r.size();
  for (double v : r) var += (v - mean) * (v - mean);
  const double sd = std::sqrt(var / (r.size() - 1));
  EXPECT_NEAR(mean, 0.0, 3 * 0.03 / std::sqrt(double(r.size())));
  EXPECT_NEAR(sd, 0.03, 0.03 * 0.03);  // n ~ 12,600: the sd's own sd is ~0.6 %
}

TEST(LidarReturns, DropoutRemovesItsShare) {
  lb::RayScene scene(device(), ground());
  lb::LidarConfig cfg = quiet_config();
  const auto all = lb::LidarScanner(cfg).scan(scene, at(0, 0, 1.8), at(0, 0, 1.8), 0.0, 3);
  cfg.dropout_probability = 0.3;
  const auto kept = lb::LidarScanner(cfg).scan(scene, at(0, 0, 1.8), at(0, 0, 1.8), 0.0, 3);
  const double n = double(all.points.size()), expected = 0.7 * n;
  EXPECT_NEAR(double(kept.points.size()), expected, 4 * std::sqrt(n * 0.3 * 0.7));
}

TEST(LidarReturns, SameSeedSamePointsAndFramesStandAlone) {
  lb::RayScene scene(device(), ground());
  lb::LidarConfig cfg;
  cfg.dropout_probability = 0.1;
  cfg.seed = 9;
  const lb::LidarScanner s(cfg);
  const auto a = s.scan(scene, at(0, 0, 1.8), at(0, 0, 1.8), 0.5, 5);
  const auto b = s.scan(scene, at(0, 0, 1.8), at(0, 0, 1.8), 0.5, 5);
  const auto c = s.scan(scene, at(0, 0, 1.8), at(0, 0, 1.8), 0.5, 6);
  ASSERT_EQ(a.points.size(), b.points.size());
  for (size_t i = 0; i < a.points.size(); ++i) {
    EXPECT_EQ(a.points[i].x, b.points[i].x);
    EXPECT_EQ(a.points[i].y, b.points[i].y);
    EXPECT_EQ(a.points[i].z, b.points[i].z);
  }
  bool differs = a.points.size() != c.points.size();
  for (size_t i = 0; !differs && i < a.points.size(); ++i) differs = a.points[i].x != c.points[i].x;
  EXPECT_TRUE(differs) << "another frame index must draw other noise";
}

TEST(LidarReturns, PacketsAndSingleRaysAgree) {
  lb::RayScene scene(device(), ground());
  scene.add_actor(2, van_mesh());
  scene.set_actor_motion(2, lb::planar_pose(10, 3, 0, 0.2), lb::planar_pose(11, 3, 0, 0.25));
  scene.commit();
  lb::LidarConfig cfg = quiet_config();
  const auto a = lb::LidarScanner(cfg).scan(scene, at(0, 0, 1.8), at(1, 0, 1.8), 0.0, 0);
  cfg.ray_path = lb::RayPath::kSingle;
  const auto b = lb::LidarScanner(cfg).scan(scene, at(0, 0, 1.8), at(1, 0, 1.8), 0.0, 0);
  ASSERT_EQ(a.points.size(), b.points.size());
  for (size_t i = 0; i < a.points.size(); ++i) {
    EXPECT_NEAR(a.points[i].x, b.points[i].x, 0.0021);  // at most one 2 mm quantum apart
    EXPECT_EQ(a.points[i].actor_id, b.points[i].actor_id);
  }
}

TEST(LidarReturns, IntensityFromReflectivityIncidenceAndRetroreflection) {
  lb::TriangleMesh world = ground(500.0f, lb::Material::kPaint);
  world.append(wall(10.0f, 2.0f, -1.0f, 5.0f, lb::Material::kSign));
  lb::RayScene scene(device(), world);
  const auto f = lb::LidarScanner(quiet_config()).scan(scene, at(0, 0, 1.8), at(0, 0, 1.8), 0, 0);
  int signs = 0;
  for (const auto& p : f.points) {
    if (p.material == static_cast<int>(lb::Material::kSign)) {
      ++signs;
      EXPECT_GE(p.intensity, 101.0f);  // retroreflective: 101..255
      EXPECT_LE(p.intensity, 255.0f);
    } else {
      // Diffuse paint, rho 0.7, grazing incidence: 0.8 * 70 .. 70.
      EXPECT_GE(p.intensity, 56.0f);
      EXPECT_LE(p.intensity, 70.0f);
    }
  }
  EXPECT_GT(signs, 50);
}

TEST(LidarReturns, TooWeakReturnsAreLost) {
  lb::RayScene scene(device(), ground());
  lb::LidarConfig cfg = quiet_config();
  // Asphalt (0.1) at the -15 deg ring: 0.1 * sin(15) / 7^2 = 5.3e-4; the -13 deg ring is weaker.
  cfg.min_return_power = 4.5e-4;
  const auto f = lb::LidarScanner(cfg).scan(scene, at(0, 0, 1.8), at(0, 0, 1.8), 0.0, 0);
  ASSERT_FALSE(f.points.empty());
  for (const auto& p : f.points) EXPECT_EQ(p.ring, 0);
  cfg.min_intensity = 20;  // asphalt reports ~8
  EXPECT_TRUE(lb::LidarScanner(cfg).scan(scene, at(0, 0, 1.8), at(0, 0, 1.8), 0, 0).points.empty());
}

TEST(LidarReturns, DualReturnsSeeThePanelAndTheWallBehind) {
  lb::TriangleMesh world = wall(30.0f, 50.0f, -10.0f, 10.0f);
  world.append(wall(10.0f, 0.3f, -10.0f, 10.0f, lb::Material::kMetal));  // a post ahead
  lb::RayScene scene(device(), world);
  lb::LidarConfig cfg = quiet_config();
  cfg.divergence_rays = 9;
  cfg.spec.beam_divergence_rad = 0.01;
  cfg.return_mode = lb::ReturnMode::kDual;
  const auto f = lb::LidarScanner(cfg).scan(scene, at(0, 0, 1.8), at(0, 0, 1.8), 0.0, 0);
  int both = 0;
  std::map<std::pair<float, int>, int> per_beam;
  for (const auto& p : f.points) {
    if (p.return_index == 1) {
      ++both;
      EXPECT_NEAR(p.x, 30.0, 0.05);  // the last echo is the wall behind the post's edge
    }
    ++per_beam[std::make_pair(p.time_s, int(p.ring))];
  }
  EXPECT_GT(both, 10);
  for (const auto& [beam, n] : per_beam) EXPECT_LE(n, 2);
  cfg.return_mode = lb::ReturnMode::kStrongest;
  per_beam.clear();
  for (const auto& p : lb::LidarScanner(cfg).scan(scene, at(0, 0, 1.8), at(0, 0, 1.8), 0, 0).points)
    EXPECT_EQ(++per_beam[std::make_pair(p.time_s, int(p.ring))], 1);
}

TEST(LidarReturns, EchoSelection) {
  std::vector<lb::detail::SubHit> hits = {{20.0f, 1.0f, {0, lb::Material::kConcrete}},
                                          {10.0f, 1.0f, {0, lb::Material::kConcrete}},
                                          {10.1f, 1.0f, {0, lb::Material::kConcrete}}};
  std::vector<lb::detail::SelectedEcho> out;
  lb::detail::select_echoes(hits, 4, lb::ReturnMode::kDual, out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_NEAR(out[0].echo.range_m, 10.05, 0.01);  // strongest: two sub-rays at ~10 m
  EXPECT_EQ(out[1].return_index, 1);
  EXPECT_NEAR(out[1].echo.range_m, 20.0, 1e-6);
  lb::detail::select_echoes(hits, 4, lb::ReturnMode::kLast, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(out[0].echo.range_m, 20.0, 1e-6);
  hits.clear();
  lb::detail::select_echoes(hits, 4, lb::ReturnMode::kDual, out);
  EXPECT_TRUE(out.empty());
}

}  // namespace
