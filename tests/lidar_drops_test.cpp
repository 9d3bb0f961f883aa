// Drop returns in rain and the spray behind vehicles (sensors/lidar_drops.hpp, after Kilic et al.
// 2021): the drop populations, the visible-drop density, the Poisson draw, a rain frame's
// return rate against the model's expected drop count, spray returns inside the moving volume
// only, the spray's attenuation, determinism, and rain 0 = the clear frame.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <lb/scenarios/scenario_yaml.hpp>
#include <lb/sweeps/study.hpp>
#include <map>
#include <utility>

#include <lb/testing/lidar_scenes.hpp>
#include "study_point.hpp"

namespace {

using namespace lb_test;  // NOLINT: test helpers

constexpr std::uint8_t kUnlabelled = 0;  // drop and fog returns carry no material

lb::DropOptics vlp16_optics(const lb::LidarConfig& c) {
  return {c.spec.beam_divergence_rad, c.min_return_power, c.spec.min_range_m, c.spec.max_range_m};
}

bool same_points(const lb::LidarFrame& a, const lb::LidarFrame& b) {
  return a.points.size() == b.points.size() &&
         std::memcmp(a.points.data(), b.points.data(), a.points.size() * sizeof(lb::LidarPoint)) ==
             0;
}

std::map<std::pair<int, float>, lb::LidarPoint> by_beam(const lb::LidarFrame& f) {
  std::map<std::pair<int, float>, lb::LidarPoint> m;
  for (const auto& p : f.points) m[{p.ring, p.time_s}] = p;
  return m;
}

// A scene every beam misses: one small quad far below.
lb::TriangleMesh sky() { return wall(-900.0f, 0.5f, -1000.0f, -999.0f); }

// A vehicle 5 x 2 x 2.5 m at x (facing +x), moving `dx_m` during the sweep at `speed_mps`.
lb::SprayEmitter vehicle_at(double x_m, double dx_m, double speed_mps) {
  return {at(x_m, 0, 0), at(x_m + dx_m, 0, 0), 5.0, 2.0, 2.5, speed_mps};
}

TEST(LidarDrops, MarshallPalmerAndSprayPopulations) {
  const lb::DropPopulation rain = lb::rain_drops(10.0);
  EXPECT_DOUBLE_EQ(rain.n0_per_m3_mm, 8000.0);
  EXPECT_NEAR(rain.lambda_per_mm, 2.5280395076, 1e-9);  // 4.1 x 10^-0.21 /mm
  // 8000 / lambda exp(-0.05 lambda): 2,788.76 drops of 0.05 mm and more per m^3.
  EXPECT_NEAR(lb::drops_per_m3(rain), 2788.7555645, 1e-6);
  EXPECT_EQ(lb::rain_drops(0.0).n0_per_m3_mm, 0.0);
  // Spray of alpha 0.1 /m, mean 0.3 mm: n = alpha / (pi mean^2) = 353,678 drops per m^3, whose
  // extinction n Q_ext pi <D^2> / 4 with <D^2> = 2 mean^2 gives alpha back.
  const lb::DropPopulation spray = lb::spray_drops(0.1, 0.3);
  EXPECT_NEAR(lb::drops_per_m3(spray), 353677.65, 0.01);
  EXPECT_NEAR(lb::drops_per_m3(spray) * 2.0 * M_PI * 2.0 * 0.3e-3 * 0.3e-3 / 4.0, 0.1, 1e-12);
  EXPECT_NEAR(lb::water_drop_reflectance(), std::pow(0.328 / 2.328, 2), 1e-15);
}

TEST(LidarDrops, SmallestVisibleDropReachesTheThresholdExactly) {
  const lb::DropOptics o;  // 3 mrad, 1e-6
  for (double r : {1.0, 3.0, 7.0}) {
    const double d = lb::min_visible_diameter_mm(o, r, 0.02 * r);
    // D = theta r^2 sqrt(P_min e^{2 tau} / rho_w): 3 m, tau 0.06 -> 0.2024 mm.
    EXPECT_NEAR(lb::drop_power(o, d, r, 0.02 * r) / o.min_power, 1.0, 1e-12) << r;
    EXPECT_LT(lb::drop_power(o, 0.99 * d, r, 0.02 * r), o.min_power);
  }
  EXPECT_NEAR(lb::min_visible_diameter_mm(o, 3.0, 0.06),
              3e-3 * 9.0 * std::sqrt(1e-6 * std::exp(0.12) / lb::water_drop_reflectance()) * 1e3,
              1e-12);
  // Where even a drop filling the beam stays below the threshold: none is visible.
  lb::DropOptics weak = o;
  weak.min_power = 1e-3;  // rho_w / r^2 < 1e-3 beyond 4.46 m
  EXPECT_TRUE(std::isinf(lb::min_visible_diameter_mm(weak, 5.0, 0.0)));
  EXPECT_EQ(lb::visible_drops_per_m(lb::rain_drops(10.0), weak, 5.0, 0.0), 0.0);
  // Visible drops per metre at 3 m in 10 mm/h: n0 / lambda exp(-lambda D_vis) pi (theta r / 2)^2.
  const lb::DropPopulation rain = lb::rain_drops(10.0);
  const double dv = lb::min_visible_diameter_mm(o, 3.0, 0.0);
  EXPECT_NEAR(lb::visible_drops_per_m(rain, o, 3.0, 0.0),
              8000.0 / rain.lambda_per_mm * std::exp(-rain.lambda_per_mm * dv) * M_PI *
                  std::pow(0.5 * 3e-3 * 3.0, 2),
              1e-12);
  EXPECT_EQ(lb::visible_drops_per_m(rain, o, 0.4, 0.0), 0.0);  // inside the minimum range
}

// The share of paths on which at least one drop is drawn is 1 - exp(-m), m the path's expected
// count (Poisson), within 4 standard errors; every drawn drop reaches the threshold.
TEST(LidarDrops, DrawnDropsFollowThePoissonCount) {
  const lb::DropOptics o;
  for (double rate : {2.0, 10.0, 50.0}) {
    const lb::DropPath path = lb::drop_path(lb::rain_drops(rate), o, 0.5, 100.0, 9950, 0.0, 0.0);
    const double m = path.expected_to(100.0);
    ASSERT_GT(m, 0.0);
    std::mt19937_64 rng(7);
    const int n = 20000;
    int any = 0;
    for (int i = 0; i < n; ++i) {
      const lb::DropDraw d = lb::draw_drops(path, o, 100.0, rng);
      if (d.strongest.power <= 0.0) continue;
      ++any;
      EXPECT_GE(d.strongest.power, o.min_power * (1.0 - 1e-9));
      EXPECT_GE(d.furthest.range_m, d.strongest.range_m);
      EXPECT_LE(d.strongest.range_m, 100.0);
      EXPECT_GE(d.strongest.range_m, 0.5);
    }
    const double p = 1.0 - std::exp(-m), se = std::sqrt(p * (1.0 - p) / n);
    EXPECT_NEAR(double(any) / n, p, 4.0 * se) << rate << " mm/h, m = " << m;
  }
  // No drops expected: nothing drawn, nothing taken from the generator.
  const lb::DropPath dry = lb::drop_path(lb::rain_drops(0.0), o, 0.5, 100.0, 100, 0.0, 0.0);
  std::mt19937_64 a(3), b(3);
  EXPECT_EQ(lb::draw_drops(dry, o, 100.0, a).strongest.power, 0.0);
  EXPECT_EQ(a(), b());
}

// Under an empty sky every beam that returns does so from a drop: the frame's return rate is the
// model's 1 - exp(-m), m the scanner's expected count of visible drops to the maximum range.
TEST(LidarDrops, RainFrameReturnRateUnderAnEmptySkyIsTheModels) {
  lb::RayScene scene(device(), sky());
  lb::LidarConfig cfg = quiet_config();
  const lb::LidarScanner clear(cfg);
  ASSERT_TRUE(clear.scan(scene, at(0, 0, 1.8), at(0, 0, 1.8), 0.0, 0).points.empty());
  for (double rate : {5.0, 20.0}) {
    cfg.weather.rain_rate_mmph = rate;
    const lb::Atmosphere a = lb::make_atmosphere(cfg.weather, vlp16_optics(cfg));
    const double m = a.rain.expected_to(cfg.spec.max_range_m);
    const lb::FiringGrid g = lb::firing_grid(cfg, 0.0);
    const double beams = double(g.end - g.first) * cfg.spec.laser_count();
    const lb::LidarFrame f =
        lb::LidarScanner(cfg).scan(scene, at(0, 0, 1.8), at(0, 0, 1.8), 0.0, 0);
    const double p = 1.0 - std::exp(-m), sd = std::sqrt(beams * p * (1.0 - p));
    EXPECT_NEAR(double(f.points.size()), beams * p, 4.0 * sd) << rate << " mm/h, m = " << m;
    for (const auto& pt : f.points) {
      EXPECT_EQ(pt.material, kUnlabelled);
      EXPECT_EQ(pt.actor_id, 0u);
      EXPECT_LE(pt.intensity, 2.0f);  // 100 rho_w (0.02) x the beam's share at most
    }
  }
}

TEST(LidarDrops, RainZeroIsTheClearFrameAndTheSameSeedTheSameFrame) {
  lb::RayScene scene(device(), ground());
  lb::LidarConfig cfg;  // with range noise: every draw counts
  const lb::LidarFrame clear =
      lb::LidarScanner(cfg).scan(scene, at(0, 0, 1.8), at(0, 0, 1.8), 0.0, 4);
  cfg.weather.rain_rate_mmph = 0.0;
  EXPECT_TRUE(cfg.weather.clear());
  EXPECT_TRUE(
      same_points(clear, lb::LidarScanner(cfg).scan(scene, at(0, 0, 1.8), at(0, 0, 1.8), 0.0, 4)));
  cfg.weather.rain_rate_mmph = 10.0;
  cfg.weather.wet_road = true;
  cfg.weather.spray.enabled = true;
  const std::vector<lb::SprayEmitter> spray = {vehicle_at(16.0, 2.5, 25.0)};
  const lb::LidarScanner wet(cfg);
  const lb::LidarFrame a = wet.scan(scene, at(0, 0, 1.8), at(0, 0, 1.8), 0.0, 4, spray);
  EXPECT_TRUE(same_points(a, wet.scan(scene, at(0, 0, 1.8), at(0, 0, 1.8), 0.0, 4, spray)));
  EXPECT_FALSE(same_points(a, clear));
  cfg.seed = 2;
  EXPECT_FALSE(same_points(
      a, lb::LidarScanner(cfg).scan(scene, at(0, 0, 1.8), at(0, 0, 1.8), 0.0, 4, spray)));
}

// A scenario's `weather: {rain_rate_mmph: 0}` is no weather at all (the scanner then runs the
// clear code: the frame above).
TEST(LidarDrops, ScenarioRainZeroIsClearWeather) {
  const lb::ScenarioConfig cfg = lb_test::study_point_config(
      "base: ../scenarios/following.yaml\naxes:\n  weather.rain_rate_mmph: [0, 10]\n", 0);
  EXPECT_TRUE(cfg.lidar.weather.clear());
}

TEST(LidarDrops, RayThroughABox) {
  lb::SprayConfig c;
  c.enabled = true;
  const lb::SprayBox box =
      lb::spray_box(c, vehicle_at(20.0, 0.0, 25.0), at(20, 0, 0), at(0, 0, 1.8));
  EXPECT_NEAR(box.alpha_per_m, 0.1, 1e-15);  // at the reference speed
  // Behind the rear (x = 17.5) for 10 m, |y| <= 1, z from the ground (-1.8) to 2.5 m (0.7).
  const lb::SpraySpan s = lb::ray_through(box, {0, 0, 0}, {1, 0, 0});
  EXPECT_NEAR(s.enter_m, 7.5, 1e-12);
  EXPECT_NEAR(s.leave_m, 17.5, 1e-12);
  EXPECT_GT(lb::ray_through(box, {0, 0, 0}, {0, 1, 0}).enter_m,
            lb::ray_through(box, {0, 0, 0}, {0, 1, 0}).leave_m);
  EXPECT_NEAR(lb::spray_transmission({s}, 12.5), std::exp(-2.0 * 0.1 * 5.0), 1e-15);
  EXPECT_NEAR(lb::spray_transmission({s}, 30.0), std::exp(-2.0 * 0.1 * 10.0), 1e-15);
  EXPECT_EQ(lb::spray_transmission({s}, 5.0), 1.0);
  // alpha (v / 25)^2: half the speed, a quarter of the extinction; standing: no spray.
  EXPECT_NEAR(lb::spray_extinction_per_m(c, 12.5), 0.025, 1e-15);
  EXPECT_EQ(lb::spray_box(c, vehicle_at(20.0, 0.0, 0.0), at(20, 0, 0), at(0, 0, 1.8)).alpha_per_m,
            0.0);
}

// Spray returns of a vehicle driving away at 25 m/s on a wet road (2.5 m in the sweep) lie only
// inside its spray volume at their firing time; a standing vehicle throws up none.
TEST(LidarDrops, SprayReturnsLieInsideTheVolumeBehindAMovingVehicle) {
  lb::RayScene scene(device(), ground());
  lb::LidarConfig cfg = quiet_config();
  cfg.spec.range_resolution_m = 0.0;
  cfg.weather.wet_road = true;
  cfg.weather.spray.enabled = true;
  const lb::LidarScanner scanner(cfg);
  const lb::LidarFrame f =
      scanner.scan(scene, at(0, 0, 1.8), at(0, 0, 1.8), 0.0, 0, {vehicle_at(16.0, 2.5, 25.0)});
  int spray = 0;
  const double tol = 0.02;  // the volume is placed once per block of 16 sequences (1.1 cm)
  for (const auto& p : f.points) {
    if (p.material != kUnlabelled) continue;
    ++spray;
    const double rear = 16.0 - 2.5 + 2.5 * (p.time_s * cfg.rotation_hz);
    EXPECT_LE(p.x, rear + tol);
    EXPECT_GE(p.x, rear - 10.0 - tol);
    EXPECT_LE(std::abs(p.y), 1.0 + tol);
    EXPECT_GE(p.z + 1.8, -tol);
    EXPECT_LE(p.z + 1.8, 2.5 + tol);
  }
  EXPECT_GT(spray, 20);
  const lb::LidarFrame standing =
      scanner.scan(scene, at(0, 0, 1.8), at(0, 0, 1.8), 0.0, 0, {vehicle_at(16.0, 0.0, 0.0)});
  EXPECT_TRUE(same_points(standing, scanner.scan(scene, at(0, 0, 1.8), at(0, 0, 1.8), 0.0, 0)));
  for (const auto& p : standing.points) EXPECT_NE(p.material, kUnlabelled);
}

// A wall behind the spray: each return through it x exp(-2 alpha L), L its path inside the
// volume (drops too small to be seen: 0.05 mm); returns beside it unchanged.
TEST(LidarDrops, SprayAttenuatesWhatLiesBehindItByExpMinusTwoAlphaL) {
  lb::RayScene scene(device(), wall(25.0f, 10.0f, -2.0f, 6.0f));
  lb::LidarConfig cfg = quiet_config();
  cfg.spec.range_resolution_m = 0.0;
  cfg.min_return_power = 1e-7;
  const auto clear =
      by_beam(lb::LidarScanner(cfg).scan(scene, at(0, 0, 1.8), at(0, 0, 1.8), 0.0, 0));
  cfg.weather.wet_road = true;
  cfg.weather.spray.enabled = true;
  cfg.weather.spray.mean_drop_mm = 0.05;
  const lb::SprayEmitter v = vehicle_at(20.0, 0.0, 25.0);
  const auto wet =
      by_beam(lb::LidarScanner(cfg).scan(scene, at(0, 0, 1.8), at(0, 0, 1.8), 0.0, 0, {v}));
  const lb::SprayBox box = lb::spray_box(cfg.weather.spray, v, at(20, 0, 0), at(0, 0, 1.8));
  const std::vector<int> laser = lb::lasers_of_rings(cfg.spec);
  int through = 0, beside = 0;
  for (const auto& [key, p] : clear) {
    const Eigen::Vector3d o(0, 0, cfg.spec.lasers[std::size_t(laser[p.ring])].vertical_offset_m);
    const Eigen::Vector3d d = (Eigen::Vector3d(p.x, p.y, p.z) - o).normalized();
    const lb::SpraySpan s = lb::ray_through(box, o, d);
    const double t = s.enter_m <= s.leave_m ? std::exp(-2.0 * 0.1 * (s.leave_m - s.enter_m)) : 1.0;
    const auto it = wet.find(key);
    ASSERT_NE(it, wet.end());
    EXPECT_EQ(it->second.intensity, std::floor(p.intensity * t + 0.5));
    (t < 1.0 ? through : beside) += 1;
  }
  EXPECT_GT(through, 200);
  EXPECT_GT(beside, 200);
}

TEST(LidarDrops, SprayIsASweepAxis) {
  const lb::ScenarioConfig cfg = lb_test::study_point_config(
      "base: ../scenarios/following.yaml\noverrides:\n  weather.wet_road: true\naxes:\n"
      "  weather.spray.enabled: [false, true]\n  weather.spray.extinction_per_m: [0.05]\n",
      1);
  EXPECT_TRUE(cfg.lidar.weather.spray.enabled);
  EXPECT_EQ(cfg.lidar.weather.spray.extinction_per_m, 0.05);
  EXPECT_TRUE(cfg.lidar.weather.wet_road);
}

}  // namespace
