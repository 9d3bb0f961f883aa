// Weather in the LiDAR model (sensors/lidar_weather.hpp): fog and rain extinction on a wall at
// known range, the fog's backscatter returns (Hahner et al. 2021), and the scenario's weather
// block as a sweep axis.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <lb/scenarios/lidar_yaml.hpp>
#include <lb/scenarios/scenario_yaml.hpp>
#include <lb/sweeps/study.hpp>
#include <map>
#include <utility>

#include <lb/testing/lidar_scenes.hpp>
#include "study_point.hpp"

namespace {

using namespace lb_test;  // NOLINT: test helpers

lb::LidarFrame scan(const lb::RayScene& scene, const lb::LidarConfig& cfg) {
  const lb::LidarScanner scanner(cfg);
  return scanner.scan(scene, at(0, 0, 1.8), at(0, 0, 1.8), 0.0, 0);
}

std::map<std::pair<int, float>, lb::LidarPoint> by_beam(const lb::LidarFrame& f) {
  std::map<std::pair<int, float>, lb::LidarPoint> m;
  for (const auto& p : f.points) m[{p.ring, p.time_s}] = p;
  return m;
}

TEST(LidarWeather, ExtinctionCoefficients) {
  // Koschmieder: 5 % contrast at the visibility, alpha V = ln 20 = 2.996 (about 3).
  EXPECT_NEAR(lb::fog_extinction_per_m(100.0) * 100.0, 2.9957, 1e-4);
  EXPECT_DOUBLE_EQ(lb::fog_backscatter_per_m_sr(200.0), 0.046 / 200.0);
  EXPECT_NEAR(lb::rain_extinction_per_m(10.0), 0.0398107, 1e-7);  // 0.01 x 10^0.6
  EXPECT_EQ(lb::rain_extinction_per_m(0.0), 0.0);
  EXPECT_DOUBLE_EQ(lb::two_way_transmission(0.01, 25.0), std::exp(-0.5));
}

// The hard-target curve of Hahner et al. 2021 at the fog densities their code tabulates
// (github.com/MartinHahner/LiDAR_fog_sim: alpha = 0.005 ... 0.2 1/m, MOR = ln(20) / alpha =
// 599 ... 15 m): every echo's power and intensity x exp(-2 alpha R0) (their P_R,fog^hard), the
// expected values from the formula here; last-return mode keeps the hard target.
TEST(LidarWeather, FogAttenuationFollowsHahnerAtTheirTabulatedDensities) {
  const auto t_at = [](double mor, double r) {
    return lb::two_way_transmission(lb::fog_extinction_per_m(mor), r);
  };
  EXPECT_NEAR(t_at(599.1464547, 100.0), 0.3678794, 1e-7);  // alpha 0.005: exp(-1)
  EXPECT_NEAR(t_at(49.9288712, 30.0), 0.0273237, 1e-7);    // 0.06, their default R0: exp(-3.6)
  EXPECT_NEAR(t_at(14.9786614, 10.0), 0.0183156, 1e-7);    // 0.2: exp(-4)
  for (double alpha : {0.005, 0.01, 0.02, 0.03, 0.06, 0.1, 0.12, 0.15, 0.2}) {
    lb::Weather w;
    w.visibility_m = std::log(20.0) / alpha;
    const lb::Atmosphere a = lb::make_atmosphere(w);
    EXPECT_NEAR(a.alpha_per_m / alpha, 1.0, 1e-12);
    EXPECT_NEAR(a.beta_per_m_sr * *w.visibility_m, 0.046, 1e-12);
    for (double r : {5.0, 10.0, 30.0, 100.0}) {
      std::vector<lb::detail::SelectedEcho> echoes(1);
      echoes[0].echo.range_m = r;
      echoes[0].echo.power = 1e-3;
      echoes[0].echo.intensity = 200.0;
      lb::detail::apply_atmosphere(a, lb::ReturnMode::kLast, echoes);
      ASSERT_EQ(echoes.size(), 1u);
      const double t = std::exp(-2.0 * alpha * r);
      EXPECT_NEAR(echoes[0].echo.power / (1e-3 * t), 1.0, 1e-12) << alpha << " at " << r;
      EXPECT_EQ(echoes[0].echo.intensity, std::floor(200.0 * t + 0.5)) << alpha << " at " << r;
    }
  }
}

// A wall 20 m ahead, no noise, ranges as cast: every wall return's intensity is
// round(I_clear exp(-2 alpha r)), and it is kept iff rho cos(theta) exp(-2 alpha r) / r^2 >=
// P_min (cos(theta) = x / r for the wall's normal along x): the power is attenuated exactly.
void expect_wall_attenuated(const lb::Weather& w, double alpha) {
  lb::RayScene scene(device(), wall(20.0f, 60.0f, -20.0f, 20.0f));
  lb::LidarConfig cfg = quiet_config();
  cfg.spec.range_resolution_m = 0.0;
  const double rho = lb::material_info(lb::Material::kConcrete).reflectivity;
  cfg.min_return_power = rho * 20.0 / (24.0 * 24.0 * 24.0) * lb::two_way_transmission(alpha, 24.0);
  const auto clear = by_beam(scan(scene, cfg));
  cfg.weather = w;
  const auto foggy = by_beam(scan(scene, cfg));
  const std::vector<int> laser = lb::lasers_of_rings(cfg.spec);
  int kept = 0, lost = 0, lost_to_drop = 0;
  for (const auto& [key, p] : clear) {
    const double z = p.z - cfg.spec.lasers[std::size_t(laser[p.ring])].vertical_offset_m;
    const double r = std::sqrt(p.x * p.x + p.y * p.y + z * z);
    const double t = std::exp(-2.0 * alpha * r);
    const double power = rho * (p.x / r) / (r * r) * t;
    if (std::abs(power / cfg.min_return_power - 1.0) < 1e-5) continue;  // float rounding
    const auto it = foggy.find(key);
    // A rain drop's return (Kilic et al.: unlabelled, near the sensor) stands in for the wall's.
    if (it != foggy.end() && it->second.material == 0) {
      EXPECT_LT(std::hypot(it->second.x, it->second.y, it->second.z), 10.0);
      continue;
    }
    if (it == foggy.end() && power >= cfg.min_return_power) {
      // A drop won the beam and was itself lost: one just beyond the minimum range that the
      // rain's range error moved inside it. Rare (bounded below).
      ++lost_to_drop;
      continue;
    }
    ASSERT_EQ(it != foggy.end(), power >= cfg.min_return_power) << "at " << r << " m";
    if (it == foggy.end()) {
      ++lost;
      continue;
    }
    ++kept;
    EXPECT_EQ(it->second.intensity, std::floor(p.intensity * t + 0.5)) << "at " << r << " m";
    EXPECT_EQ(it->second.material, p.material);  // a wall return, not a fog return
  }
  EXPECT_GT(kept, 100);
  EXPECT_GT(lost, 100);
  EXPECT_LE(lost_to_drop, kept / 500);
  if (w.rain_rate_mmph == 0.0) {
    EXPECT_EQ(lost_to_drop, 0);
  }
}

TEST(LidarWeather, FogAttenuatesWallReturnsByExpMinusTwoAlphaR) {
  lb::Weather w;
  w.visibility_m = 800.0;  // thin fog: the wall stays stronger than the fog's backscatter
  expect_wall_attenuated(w, std::log(20.0) / 800.0);
}

TEST(LidarWeather, RainAttenuatesWallReturnsByExpMinusTwoAlphaR) {
  lb::Weather w;
  w.rain_rate_mmph = 4.0;
  expect_wall_attenuated(w, 0.01 * std::pow(4.0, 0.6));
}

// MAVS's rain range error: uniform in +-1.5 cm (sd 1.5 / sqrt(3) cm), on top of the sensor's.
TEST(LidarWeather, RainMovesReturnsByAUniformRangeError) {
  lb::RayScene scene(device(), wall(20.0f, 20.0f, -5.0f, 10.0f));
  lb::LidarConfig cfg = quiet_config();
  cfg.spec.range_resolution_m = 0.0;
  const auto clear = by_beam(scan(scene, cfg));
  cfg.weather.rain_rate_mmph = 2.0;
  const auto rainy = by_beam(scan(scene, cfg));
  const std::vector<int> laser = lb::lasers_of_rings(cfg.spec);
  const auto range = [&](const lb::LidarPoint& p) {
    const double z = p.z - cfg.spec.lasers[std::size_t(laser[p.ring])].vertical_offset_m;
    return std::sqrt(p.x * p.x + p.y * p.y + z * z);
  };
  double sum = 0.0, sq = 0.0, worst = 0.0;
  int n = 0;
  for (const auto& [key, p] : rainy) {
    if (p.material == 0) continue;  // a rain drop's return (tests/lidar_drops_test.cpp)
    const double d = range(p) - range(clear.at(key));
    sum += d, sq += d * d, ++n;
    worst = std::max(worst, std::abs(d));
  }
  ASSERT_GT(n, 2000);
  const double mean = sum / n, sd = std::sqrt(sq / n - mean * mean);
  EXPECT_LE(worst, 0.015 + 1e-5);
  EXPECT_GT(worst, 0.0145);
  EXPECT_NEAR(mean, 0.0, 0.0005);  // 3 standard errors (0.0087 / sqrt(2000) = 0.0002)
  EXPECT_NEAR(sd, 0.015 / std::sqrt(3.0), 0.0005);
}

TEST(LidarWeather, WaterFilmFresnelTerms) {
  const double n = 1.33, r0 = (n - 1) * (n - 1) / ((n + 1) * (n + 1));
  EXPECT_NEAR(lb::water_fresnel_reflectance(1.0), r0, 1e-12);   // normal incidence
  EXPECT_NEAR(lb::water_fresnel_reflectance(0.0), 1.0, 1e-12);  // grazing
  // r_int = 1 - (1 - r_e) / n^2 with r_e = 0.066 for water (Lekner and Dorf 1988).
  EXPECT_NEAR(lb::water_internal_reflectance(), 1.0 - (1.0 - 0.066) / (n * n), 0.002);
  const double r_int = lb::water_internal_reflectance();
  EXPECT_NEAR(lb::wet_surface_return_ratio(1.0, 0.1, r_int),
              (1 - r0) * (1 - r0) / (n * n * (1 - 0.1 * r_int)), 1e-12);
}

// A wet asphalt plane: every ground return's intensity is round(I_dry k(theta)), kept iff
// rho cos(theta) k(theta) / r^2 >= P_min, cos(theta) = height / range; fewer returns than dry.
TEST(LidarWeather, WetRoadLowersTheGroundReturnRate) {
  lb::RayScene scene(device(), ground());
  lb::LidarConfig cfg = quiet_config();
  cfg.spec.range_resolution_m = 0.0;
  cfg.min_return_power = 2e-5;
  const auto dry = by_beam(scan(scene, cfg));
  cfg.weather.wet_road = true;
  const auto wet = by_beam(scan(scene, cfg));
  const double rho = lb::material_info(lb::Material::kAsphalt).reflectivity;
  const double r_int = lb::water_internal_reflectance();
  const std::vector<int> laser = lb::lasers_of_rings(cfg.spec);
  int lost = 0;
  for (const auto& [key, p] : dry) {
    const double dz = cfg.spec.lasers[std::size_t(laser[p.ring])].vertical_offset_m;
    const double z = p.z - dz, r = std::sqrt(p.x * p.x + p.y * p.y + z * z);
    const double cos_i = (1.8 + dz) / r, k = lb::wet_surface_return_ratio(cos_i, rho, r_int);
    const double power = rho * cos_i / (r * r) * k;
    if (std::abs(power / cfg.min_return_power - 1.0) < 1e-4) continue;  // float rounding
    const auto it = wet.find(key);
    ASSERT_EQ(it != wet.end(), power >= cfg.min_return_power) << "at " << r << " m";
    if (it == wet.end()) {
      ++lost;
      continue;
    }
    EXPECT_EQ(it->second.intensity, std::floor(p.intensity * k + 0.5)) << "at " << r << " m";
  }
  EXPECT_GT(lost, 1000);
  EXPECT_LT(wet.size(), dry.size());
}

// Wall returns lost (attenuated below the threshold or replaced by the fog's backscatter) as
// the visibility falls; the fog returns lie near the sensor (Hahner et al. 2021, figure 3).
TEST(LidarWeather, LostWallReturnsRiseWithFallingVisibility) {
  lb::RayScene scene(device(), wall(30.0f, 30.0f, -5.0f, 15.0f));
  lb::LidarConfig cfg = quiet_config();
  const auto count_wall = [](const lb::LidarFrame& f, int* fog) {
    int n = 0;
    for (const auto& p : f.points) {
      const bool wall_hit = p.material == static_cast<int>(lb::Material::kConcrete);
      n += wall_hit ? 1 : 0;
      if (!wall_hit && fog) {
        ++*fog;
        EXPECT_LT(std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z), 5.0);
      }
    }
    return n;
  };
  const int clear = count_wall(scan(scene, cfg), nullptr);
  ASSERT_GT(clear, 1000);
  double previous = -1.0;
  int fog_points = 0;
  std::vector<double> lost;
  for (double v : {10000.0, 1000.0, 200.0, 100.0, 50.0, 30.0, 20.0, 10.0}) {
    cfg.weather.visibility_m = v;
    const double l = 1.0 - double(count_wall(scan(scene, cfg), &fog_points)) / clear;
    EXPECT_GE(l, previous) << "visibility " << v << " m";
    previous = l;
    lost.push_back(l);
  }
  EXPECT_LT(lost.front(), 0.01);
  EXPECT_GT(lost.back(), 0.99);
  EXPECT_GT(fog_points, 1000);
}

TEST(LidarWeather, FogReturnIsStrongestAndTheWallStaysTheLastInDualMode) {
  lb::RayScene scene(device(), wall(30.0f, 30.0f, -5.0f, 15.0f));
  lb::LidarConfig cfg = quiet_config();
  cfg.return_mode = lb::ReturnMode::kDual;
  cfg.min_return_power = 1e-9;  // a receiver sensitive enough to see the wall through the fog
  cfg.weather.visibility_m = 20.0;
  int fog_first = 0, wall_last = 0;
  for (const auto& p : scan(scene, cfg).points) {
    const bool wall_hit = p.material == static_cast<int>(lb::Material::kConcrete);
    fog_first += (!wall_hit && p.return_index == 0) ? 1 : 0;
    wall_last += (wall_hit && p.return_index == 1) ? 1 : 0;
  }
  EXPECT_GT(fog_first, 1000);
  EXPECT_GT(wall_last, 1000);
}

TEST(LidarWeather, FogPeakTableIsARunningMaximumNearTheSensor) {
  lb::Weather w;
  w.visibility_m = 50.0;
  const lb::Atmosphere a = lb::make_atmosphere(w);
  EXPECT_EQ(a.fog_peak(0.5).integral_s_per_m2, 0.0);  // inside R1: no overlap, no fog return
  double last = 0.0;
  for (double r0 = 1.0; r0 < 12.0; r0 += 0.37) {
    EXPECT_GE(a.fog_peak(r0).integral_s_per_m2, last);
    last = a.fog_peak(r0).integral_s_per_m2;
  }
  EXPECT_EQ(a.fog_peak(50.0).range_m, a.fog_peak(200.0).range_m);  // past the table: its peak
  EXPECT_GT(a.fog_peak(50.0).range_m, 0.0);
  EXPECT_LT(a.fog_peak(50.0).range_m, 5.0);
}

TEST(LidarWeather, WeatherAndFaultsAreSweepAxes) {
  const lb::ScenarioConfig cfg = lb_test::study_point_config(
      "base: ../scenarios/following.yaml\naxes:\n  weather.visibility_m: [50, 200]\n"
      "  weather.rain_rate_mmph: [5]\n  sensors.lidar.faults.dead_rings: [3]\n"
      "  sensors.lidar.faults.window_transmission: [0.8]\n",
      1);
  EXPECT_EQ(cfg.lidar.weather.visibility_m, 200.0);
  EXPECT_EQ(cfg.lidar.weather.rain_rate_mmph, 5.0);
  EXPECT_EQ(cfg.lidar.faults.dead_rings, std::vector<int>{3});
  EXPECT_EQ(cfg.lidar.faults.window_transmission, 0.8);
}

}  // namespace
