// LiDAR sensor faults (sensors/lidar_faults.hpp): dead lasers, a blocked azimuth sector, a dirty
// window and intensity miscalibration, each against the fault-free frame of the same scene.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <lb/scenarios/lidar_yaml.hpp>
#include <map>
#include <utility>

#include <lb/testing/lidar_scenes.hpp>

namespace {

using namespace lb_test;  // NOLINT: test helpers

// Ground and a wall 12 m ahead: returns on every ring and at every azimuth.
lb::TriangleMesh ground_and_wall() {
  lb::TriangleMesh m = ground(200.0f);
  m.append(wall(12.0f, 40.0f, -1.0f, 30.0f));
  return m;
}

lb::LidarFrame scan(const lb::RayScene& scene, const lb::LidarConfig& cfg) {
  const lb::LidarScanner scanner(cfg);
  return scanner.scan(scene, at(0, 0, 1.8), at(0, 0, 1.8), 0.0, 3);
}

bool same_bytes(const lb::LidarPoint& a, const lb::LidarPoint& b) {
  return std::memcmp(&a, &b, sizeof(lb::LidarPoint)) == 0;
}

// Noise and dropout on, so a fault that shifted the random draws would show.
lb::LidarConfig noisy_config() {
  lb::LidarConfig c;
  c.dropout_probability = 0.1;
  c.seed = 11;
  return c;
}

double ccw_azimuth_deg(const lb::LidarPoint& p) {
  const double a = std::atan2(p.y, p.x) / kDeg;
  return a < 0 ? a + 360.0 : a;
}

// A clear frame's points by (ring, firing time): the key of the same beam in a faulted frame.
std::map<std::pair<int, float>, lb::LidarPoint> by_beam(const lb::LidarFrame& f) {
  std::map<std::pair<int, float>, lb::LidarPoint> m;
  for (const auto& p : f.points) m[{p.ring, p.time_s}] = p;
  return m;
}

TEST(LidarFaults, DeadRingHasNoReturnsAndTheOtherRingsAreByteIdentical) {
  lb::RayScene scene(device(), ground_and_wall());
  lb::LidarConfig cfg = noisy_config();
  const lb::LidarFrame clear = scan(scene, cfg);
  cfg.faults.dead_rings = {3};
  const lb::LidarFrame dead = scan(scene, cfg);
  std::vector<lb::LidarPoint> expected;
  for (const auto& p : clear.points)
    if (p.ring != 3) expected.push_back(p);
  ASSERT_GT(clear.points.size() - expected.size(), 1000u) << "ring 3 had returns to lose";
  ASSERT_EQ(dead.points.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i)
    ASSERT_TRUE(same_bytes(dead.points[i], expected[i])) << "point " << i;
}

TEST(LidarFaults, BlockedSectorHasNoReturnsInsideAcrossTheForwardDirection) {
  lb::RayScene scene(device(), ground_and_wall());
  lb::LidarConfig cfg = noisy_config();
  const lb::LidarFrame clear = scan(scene, cfg);
  cfg.faults.blocked_sector = lb::AzimuthSector{-30.0, 45.0};  // 330 -> 45 through 0
  const lb::LidarFrame blocked = scan(scene, cfg);
  std::vector<lb::LidarPoint> outside;
  for (const auto& p : clear.points) {
    const double a = ccw_azimuth_deg(p);
    if (a < 329.99 && a > 45.01) outside.push_back(p);  // float rounding at the edges
  }
  std::size_t inside_clear = 0;
  for (const auto& p : clear.points) inside_clear += ccw_azimuth_deg(p) < 45.0 ? 1 : 0;
  ASSERT_GT(inside_clear, 1000u);
  for (const auto& p : blocked.points) {
    const double a = ccw_azimuth_deg(p);
    EXPECT_FALSE(a > 330.01 || a < 44.99) << "a return at " << a << " deg";
  }
  // Outside the sector every point is the fault-free one (edge points aside).
  std::size_t j = 0;
  for (const auto& p : outside) {
    while (j < blocked.points.size() && !same_bytes(blocked.points[j], p)) ++j;
    ASSERT_LT(j, blocked.points.size()) << "a point outside the sector changed";
  }
}

TEST(LidarFaults, SectorMembershipIsCounterClockwiseFromFrom) {
  const lb::AzimuthSector ahead{350.0, 20.0}, left{80.0, 100.0};
  EXPECT_TRUE(lb::in_sector(ahead, 0.0));
  EXPECT_TRUE(lb::in_sector(ahead, 19.0 * kDeg));
  EXPECT_TRUE(lb::in_sector(ahead, -5.0 * kDeg));
  EXPECT_FALSE(lb::in_sector(ahead, 21.0 * kDeg));
  EXPECT_FALSE(lb::in_sector(ahead, 180.0 * kDeg));
  EXPECT_TRUE(lb::in_sector(left, 90.0 * kDeg));  // +y, the left
  EXPECT_FALSE(lb::in_sector(left, -90.0 * kDeg));
}

TEST(LidarFaults, DirtyWindowScalesPowerAndIntensityByTransmissionSquared) {
  const lb::FaultedReturn r = lb::apply_intensity_faults(0.8, 1.0, 1e-3, 50.0);
  EXPECT_DOUBLE_EQ(r.power, 1e-3 * 0.64);
  EXPECT_EQ(r.intensity, 32.0);                                                  // 50 x 0.64
  EXPECT_EQ(lb::apply_intensity_faults(1.0, 3.0, 1.0, 100.0).intensity, 255.0);  // clipped

  // A wall 20 m ahead, no noise: a return is kept iff rho cos(theta) T^2 / r^2 >= P_min, with
  // cos(theta) = x / r for the wall's normal along x, and reports round(I_clear T^2).
  lb::RayScene scene(device(), wall(20.0f, 60.0f, -20.0f, 20.0f));
  lb::LidarConfig cfg = quiet_config();
  cfg.spec.range_resolution_m = 0.0;  // ranges as cast: the power follows from the point
  const double rho = lb::material_info(lb::Material::kConcrete).reflectivity, t = 0.7;
  cfg.min_return_power = rho / (24.0 * 24.0 * 24.0 / 20.0) * t * t;  // ~24 m away at 0.49
  const auto clear = by_beam(scan(scene, cfg));
  cfg.faults.window_transmission = t;
  const auto dirty = by_beam(scan(scene, cfg));
  int kept = 0, lost = 0;
  const std::vector<int> laser = lb::lasers_of_rings(cfg.spec);
  for (const auto& [key, p] : clear) {
    const double z = p.z - cfg.spec.lasers[std::size_t(laser[p.ring])].vertical_offset_m;
    const double r = std::sqrt(p.x * p.x + p.y * p.y + z * z);  // from the laser's origin
    const double power = rho * (p.x / r) / (r * r) * t * t;
    if (std::abs(power / cfg.min_return_power - 1.0) < 1e-5) continue;  // float rounding
    const auto it = dirty.find(key);
    ASSERT_EQ(it != dirty.end(), power >= cfg.min_return_power) << "at " << r << " m";
    if (it == dirty.end()) {
      ++lost;
      continue;
    }
    ++kept;
    EXPECT_EQ(it->second.intensity, std::round(p.intensity * t * t));
    EXPECT_TRUE(it->second.x == p.x && it->second.y == p.y && it->second.z == p.z);
  }
  EXPECT_GT(kept, 100);
  EXPECT_GT(lost, 100);  // the range-dependent loss
}

TEST(LidarFaults, RingGainsAreAppliedPerRing) {
  lb::RayScene scene(device(), ground_and_wall());
  lb::LidarConfig cfg = quiet_config();
  const auto clear = by_beam(scan(scene, cfg));
  for (int r = 0; r < 16; ++r) cfg.faults.ring_gain.push_back(0.5 + 0.1 * r);
  const auto gained = by_beam(scan(scene, cfg));
  ASSERT_EQ(gained.size(), clear.size());  // intensity only: min_intensity is 0
  std::map<int, int> rings;
  for (const auto& [key, p] : clear) {
    const lb::LidarPoint& q = gained.at(key);
    EXPECT_EQ(q.intensity, std::min(255.0, std::round(p.intensity * (0.5 + 0.1 * p.ring))))
        << "ring " << p.ring;
    ++rings[p.ring];
  }
  EXPECT_EQ(rings.size(), 16u);
}

TEST(LidarFaults, RandomGainsAreSeededPerUnitAndHaveTheirSigma) {
  lb::LidarFaults f;
  f.gain_sigma = 0.1;
  const auto a = lb::ring_intensity_gains(f, 20000, 5);
  EXPECT_EQ(a, lb::ring_intensity_gains(f, 20000, 5));
  EXPECT_NE(a, lb::ring_intensity_gains(f, 20000, 6));
  double sum = 0.0, sq = 0.0;
  for (double g : a) sum += g, sq += g * g;
  const double mean = sum / a.size(), sd = std::sqrt(sq / a.size() - mean * mean);
  EXPECT_NEAR(mean, 1.0, 0.003);  // 5 standard errors (0.1 / sqrt(20000) = 0.0007)
  EXPECT_NEAR(sd, 0.1, 0.003);
  // The scanner's gains are the unit's: the same in every frame.
  lb::RayScene scene(device(), ground_and_wall());
  lb::LidarConfig cfg = quiet_config();
  cfg.faults.gain_sigma = 0.2;
  const lb::LidarScanner scanner(cfg);
  const auto g = lb::ring_intensity_gains(cfg.faults, 16, cfg.seed);
  const auto clear = by_beam(scan(scene, quiet_config()));
  for (std::uint64_t frame : {0u, 9u}) {
    const lb::LidarFrame f2 = scanner.scan(scene, at(0, 0, 1.8), at(0, 0, 1.8), 0.0, frame);
    for (const auto& p : f2.points) {
      const lb::LidarPoint& c = clear.at({p.ring, p.time_s});
      ASSERT_EQ(p.intensity, std::min(255.0, std::round(c.intensity * g[p.ring])));
    }
  }
}

TEST(LidarFaults, ScenarioBlockReadsEveryKeyAndADeadRingAsOneNumber) {
  const lb::YamlNode n = lb::load_yaml_text(
      "faults: {dead_rings: 4, blocked_sector: {from_deg: 170, to_deg: 190}, "
      "window_transmission: 0.9, gain_sigma: 0.05}",
      "l.yaml");
  lb::LidarConfig cfg;
  lb::read_lidar_config(lb::Fields(n, "l.yaml", "sensors.lidar"), cfg);
  EXPECT_EQ(cfg.faults.dead_rings, std::vector<int>{4});
  ASSERT_TRUE(cfg.faults.blocked_sector);
  EXPECT_EQ(cfg.faults.blocked_sector->from_deg, 170.0);
  EXPECT_EQ(cfg.faults.blocked_sector->to_deg, 190.0);
  EXPECT_EQ(cfg.faults.window_transmission, 0.9);
  EXPECT_EQ(cfg.faults.gain_sigma, 0.05);
  EXPECT_FALSE(lb::LidarConfig{}.faults.any());  // off by default
}

}  // namespace
