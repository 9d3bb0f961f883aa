// The ray-casting LiDAR: geometry, timing, motion and labels on hand-made scenes (a ground quad,
// a wall quad, a box "van"); the model files and the scenario's lidar block.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <lb/core/error.hpp>
#include <lb/scenarios/lidar_yaml.hpp>
#include <map>

#include <lb/testing/lidar_scenes.hpp>

namespace {

using namespace lb_test;  // NOLINT: test helpers

double clockwise_azimuth(const lb::LidarPoint& p) {
  const double a = std::atan2(-p.y, p.x);
  return a < 0 ? a + 2 * M_PI : a;
}

TEST(LidarScanner, FlatGroundRingsHitAtExactRanges) {
  lb::RayScene scene(device(), ground());
  const lb::LidarConfig cfg = quiet_config();
  const lb::LidarScanner scanner(cfg);
  const double h = 1.8;
  const lb::LidarFrame f = scanner.scan(scene, at(0, 0, h), at(0, 0, h), 0.0, 0);
  std::map<int, int> per_ring;
  const std::vector<int> laser = lb::lasers_of_rings(cfg.spec);
  for (const auto& p : f.points) {
    const lb::LidarLaser& L = cfg.spec.lasers[std::size_t(laser[p.ring])];
    ASSERT_LT(L.elevation_deg, 0.0) << "ring " << p.ring << " points up and cannot hit";
    const double s = std::sin(-L.elevation_deg * kDeg), hz = h + L.vertical_offset_m;
    const double range = std::sqrt(p.x * p.x + p.y * p.y +
                                   (p.z - L.vertical_offset_m) * (p.z - L.vertical_offset_m));
    EXPECT_NEAR(range, hz / s, 0.0011);  // half the 2 mm quantum, plus float rounding
    EXPECT_NEAR(std::hypot(p.x, p.y), hz / std::tan(-L.elevation_deg * kDeg), 0.0011);
    EXPECT_NEAR(p.z, -h, 0.0011);
    const double el = std::atan2(p.z - L.vertical_offset_m, std::hypot(p.x, p.y)) / kDeg;
    EXPECT_NEAR(el, L.elevation_deg, 0.01);
    EXPECT_EQ(p.actor_id, 0u);
    EXPECT_EQ(p.material, static_cast<int>(lb::Material::kAsphalt));
    ++per_ring[p.ring];
  }
  // Rings -15..-3 reach the ground inside 100 m, -1 deg at 103 m does not: rings 0-6 by
  // elevation, the lowest seven.
  const int sequences = static_cast<int>(std::ceil(0.1 / 55.296e-6));
  EXPECT_EQ(per_ring.size(), 7u);
  EXPECT_EQ(per_ring.begin()->first, 0);
  EXPECT_EQ(per_ring.rbegin()->first, 6);
  for (const auto& [ring, n] : per_ring) EXPECT_EQ(n, sequences) << "ring " << ring;
}

TEST(LidarScanner, EmptySceneGivesAnEmptyFrameWithItsPoses) {
  lb::RayScene scene(device(), lb::TriangleMesh{});
  const lb::LidarScanner scanner(quiet_config());
  const lb::LidarFrame f = scanner.scan(scene, at(1, 2, 3), at(2, 2, 3), 5.0, 50);
  EXPECT_TRUE(f.points.empty());
  EXPECT_EQ(f.index, 50u);
  EXPECT_DOUBLE_EQ(f.t_start_s, 5.0);
  EXPECT_DOUBLE_EQ(f.t_end_s, 5.1);
  EXPECT_DOUBLE_EQ(f.T_world_sensor_end.translation().x(), 2.0);
}

TEST(LidarScanner, OneRevolutionSpansTheSweepAndTurnsClockwise) {
  lb::RayScene scene(device(), ground());
  lb::LidarConfig cfg = quiet_config();
  for (double hz : {5.0, 10.0, 20.0}) {
    cfg.rotation_hz = hz;
    const lb::LidarScanner scanner(cfg);
    const lb::LidarFrame f = scanner.scan(scene, at(0, 0, 1.8), at(0, 0, 1.8), 0.0, 0);
    ASSERT_FALSE(f.points.empty());
    float t_min = 1e9f, t_max = -1e9f;
    double prev_az = -1.0, prev_t = -1.0;
    for (const auto& p : f.points) {
      t_min = std::min(t_min, p.time_s);
      t_max = std::max(t_max, p.time_s);
      const double az = clockwise_azimuth(p);
      // The azimuth is the spin angle at the firing time: 2 pi f t, clockwise from +x.
      const double expected = std::fmod(2 * M_PI * hz * p.time_s, 2 * M_PI);
      EXPECT_NEAR(std::remainder(az - expected, 2 * M_PI), 0.0, 1e-4);
      if (p.ring == 0) {
        if (prev_t >= 0) {
          EXPECT_GT(p.time_s, prev_t);
          EXPECT_GT(az, prev_az);  // no wrap inside one revolution starting at 0
        }
        prev_az = az;
        prev_t = p.time_s;
      }
    }
    EXPECT_NEAR(t_min, 0.0, 1e-9);
    EXPECT_NEAR(t_max - t_min, 1.0 / hz, 55.296e-6);
    // Azimuth step between sequences (VLP-16 manual: 0.1 deg at 5 Hz ... 0.4 deg at 20 Hz).
    EXPECT_NEAR(360.0 * hz * 55.296e-6, 0.0995 * hz / 5.0, 0.0005);
  }
}

TEST(LidarScanner, BackToBackSweepsTileTheFiringGrid) {
  lb::RayScene scene(device(), ground());
  const lb::LidarScanner scanner(quiet_config());
  const lb::LidarFrame a = scanner.scan(scene, at(0, 0, 1.8), at(0, 0, 1.8), 0.0, 0);
  const lb::LidarFrame b = scanner.scan(scene, at(0, 0, 1.8), at(0, 0, 1.8), 0.1, 1);
  double a_last = 0, b_first = 1;
  for (const auto& p : a.points) a_last = std::max(a_last, double(p.time_s));
  for (const auto& p : b.points) b_first = std::min(b_first, double(p.time_s));
  const double gap = (0.1 + b_first) - a_last;  // between the two frames' ring-0 firings
  EXPECT_GT(gap, 0.0);
  EXPECT_LE(gap, 55.296e-6 + 1e-9);
}

TEST(LidarScanner, DrivingTowardAWallSkewsItAndDeskewRemovesIt) {
  lb::RayScene scene(device(), wall(30.0f, 200.0f, -10.0f, 10.0f));
  lb::LidarConfig cfg = quiet_config();
  const double v = 20.0;  // m/s along +x for the 0.1 s sweep
  const lb::Pose start = at(0, 0, 1.8), end = at(v * 0.1, 0, 1.8);
  const lb::LidarFrame raw = lb::LidarScanner(cfg).scan(scene, start, end, 0.0, 0);
  cfg.deskew = true;
  const lb::LidarFrame fixed = lb::LidarScanner(cfg).scan(scene, start, end, 0.0, 0);
  ASSERT_EQ(raw.points.size(), fixed.points.size());
  ASSERT_GT(raw.points.size(), 1000u);
  float x_min = 1e9f, x_max = -1e9f;
  for (size_t i = 0; i < raw.points.size(); ++i) {
    const auto& p = raw.points[i];
    EXPECT_NEAR(p.x, 30.0 - v * p.time_s, 0.003);  // the wall as seen from the firing pose
    EXPECT_NEAR(fixed.points[i].x, 30.0 - v * 0.1, 0.003);
    x_min = std::min(x_min, p.x);
    x_max = std::max(x_max, p.x);
  }
  EXPECT_GT(x_max - x_min, 1.5);  // the seam ahead: start and end of the sweep 2 m apart
}

TEST(LidarScanner, VanIsHitOnlyOnItsVisibleFaceWithItsActorId) {
  lb::RayScene scene(device(), ground());
  scene.add_actor(7, van_mesh());
  scene.set_actor_pose(7, lb::planar_pose(15.0, 0.0, 0.0, 0.0));
  scene.commit();
  const lb::LidarFrame f =
      lb::LidarScanner(quiet_config()).scan(scene, at(0, 0, 1.8), at(0, 0, 1.8), 0.0, 0);
  int van = 0;
  for (const auto& p : f.points) {
    if (p.actor_id != 7) {
      EXPECT_EQ(p.actor_id, 0u);
      continue;
    }
    ++van;
    // Only the rear face (x = 12.5) faces the sensor: it sits lower than the roof, inside the
    // van's width.
    EXPECT_NEAR(p.x, 12.5, 0.002);
    EXPECT_LE(std::abs(p.y), 1.0 + 1e-3);
    EXPECT_GE(p.z + 1.8, -1e-3);
    EXPECT_LE(p.z + 1.8, 2.5 + 1e-3);
    EXPECT_EQ(p.material, static_cast<int>(lb::Material::kVehicleBody));
    EXPECT_GT(p.intensity, 0.8 * 60 - 1);  // rho 0.6 at near-normal incidence
    EXPECT_LE(p.intensity, 60.0f);
  }
  EXPECT_GT(van, 100);
}

TEST(LidarScanner, MovingVanIsSeenWhereItIsAtEachFiring) {
  lb::RayScene scene(device(), lb::TriangleMesh{});
  scene.add_actor(3, van_mesh());
  scene.set_actor_motion(3, lb::planar_pose(15, 0, 0, 0), lb::planar_pose(16, 0, 0, 0));
  scene.commit();
  const lb::LidarFrame f =
      lb::LidarScanner(quiet_config()).scan(scene, at(0, 0, 1.8), at(0, 0, 1.8), 0.0, 0);
  int n = 0;
  for (const auto& p : f.points) {
    EXPECT_EQ(p.actor_id, 3u);
    EXPECT_NEAR(p.x, 12.5 + 10.0 * p.time_s, 0.003);  // 10 m/s over the 0.1 s sweep
    ++n;
  }
  EXPECT_GT(n, 100);
}

TEST(LidarModels, EveryModelLoadsAndScans) {
  lb::RayScene scene(device(), ground());
  for (const char* name : {"vlp16", "hdl32e", "hdl64e", "os1_64"}) {
    lb::LidarConfig cfg = quiet_config();
    cfg.spec = lb::load_lidar_spec(name);
    cfg.rotation_hz = cfg.spec.rotation_hz_default;
    EXPECT_EQ(cfg.spec.name, name);
    const auto f = lb::LidarScanner(cfg).scan(scene, at(0, 0, 1.8), at(0, 0, 1.8), 0.0, 0);
    ASSERT_FALSE(f.points.empty()) << name;
    float t_max = 0;
    const std::vector<int> laser = lb::lasers_of_rings(cfg.spec);
    for (const auto& p : f.points) {
      const lb::LidarLaser& L = cfg.spec.lasers[std::size_t(laser[p.ring])];
      const double el = std::atan2(p.z - L.vertical_offset_m, std::hypot(p.x, p.y)) / kDeg;
      EXPECT_NEAR(el, L.elevation_deg, 0.01) << name << " ring " << p.ring;
      t_max = std::max(t_max, p.time_s);
    }
    EXPECT_NEAR(t_max, 0.1, 2e-4) << name;
  }
}

// Rings by elevation, 0 = the lowest beam, as ROS velodyne_pointcloud, Nebula and Autoware
// number them; the laser ids keep the sensor's own order (the VLP-16's interleave).
TEST(LidarModels, RingsAreNumberedByElevationFromTheLowestBeam) {
  const std::vector<std::uint16_t> vlp16 = lb::rings_of_lasers(lb::vlp16_spec());
  EXPECT_EQ(vlp16,
            (std::vector<std::uint16_t>{0, 8, 1, 9, 2, 10, 3, 11, 4, 12, 5, 13, 6, 14, 7, 15}));
  EXPECT_EQ(lb::lasers_of_rings(lb::vlp16_spec()),
            (std::vector<int>{0, 2, 4, 6, 8, 10, 12, 14, 1, 3, 5, 7, 9, 11, 13, 15}));
  for (const char* name : {"vlp16", "hdl32e", "hdl64e", "os1_64"}) {
    const lb::LidarSpec spec = lb::load_lidar_spec(name);
    const std::vector<int> laser = lb::lasers_of_rings(spec);
    const std::vector<std::uint16_t> ring = lb::rings_of_lasers(spec);
    ASSERT_EQ(laser.size(), spec.lasers.size()) << name;
    for (std::size_t r = 0; r < laser.size(); ++r) {
      EXPECT_EQ(ring[std::size_t(laser[r])], r) << name;
      if (r > 0) {
        EXPECT_LE(spec.lasers[std::size_t(laser[r - 1])].elevation_deg,
                  spec.lasers[std::size_t(laser[r])].elevation_deg)
            << name << " ring " << r;
      }
    }
  }
  lb::LidarSpec empty;
  EXPECT_TRUE(lb::rings_of_lasers(empty).empty());
}

TEST(LidarModels, Vlp16FileMatchesTheBuiltInTable) {
  const lb::LidarSpec a = lb::load_lidar_spec("vlp16"), b = lb::vlp16_spec();
  ASSERT_EQ(a.lasers.size(), 16u);
  for (int i = 0; i < 16; ++i) {
    EXPECT_DOUBLE_EQ(a.lasers[i].elevation_deg, b.lasers[i].elevation_deg);
    EXPECT_NEAR(a.lasers[i].vertical_offset_m, b.lasers[i].vertical_offset_m, 1e-12);
  }
  EXPECT_DOUBLE_EQ(a.sequence_period_s, 55.296e-6);
  EXPECT_DOUBLE_EQ(a.firing_period_s, 2.304e-6);
  EXPECT_EQ(a.packet_product_id, 0x22);
  EXPECT_EQ(a.return_modes.size(), 3u);
  EXPECT_DOUBLE_EQ(a.max_range_m, b.max_range_m);
  EXPECT_DOUBLE_EQ(a.range_noise_sigma_m, b.range_noise_sigma_m);
}

lb::LidarConfig config_from(const std::string& yaml) {
  lb::LidarConfig c;
  lb::read_lidar_config(
      lb::Fields(lb::load_yaml_text(yaml, "s.yaml").get("lidar"), "s.yaml", "lidar"), c);
  return c;
}

std::string config_error(const std::string& yaml) {
  try {
    config_from(yaml);
  } catch (const lb::ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(LidarYaml, ScenarioBlockIsRead) {
  const lb::LidarConfig c = config_from(
      "lidar:\n  model: hdl32e\n  rotation_hz: 20\n  return_mode: dual\n"
      "  range_noise_sigma_m: 0.01\n  dropout_probability: 0.05\n  deskew: true\n"
      "  seed: 77\n  divergence_rays: 5\n"
      "  mount: {x_m: 1.0, y_m: 0.0, z_m: 2.0, yaw_deg: 90}\n");
  EXPECT_EQ(c.spec.name, "hdl32e");
  EXPECT_EQ(c.spec.lasers.size(), 32u);
  EXPECT_DOUBLE_EQ(c.rotation_hz, 20.0);
  EXPECT_EQ(c.return_mode, lb::ReturnMode::kDual);
  EXPECT_DOUBLE_EQ(c.noise_sigma_m(), 0.01);
  EXPECT_TRUE(c.deskew);
  EXPECT_EQ(c.seed, 77u);
  EXPECT_EQ(c.divergence_rays, 5);
  EXPECT_DOUBLE_EQ(c.mount.height_above_ground_m, 2.0);
  EXPECT_NEAR(lb::yaw_of(c.mount.T_vehicle_sensor), M_PI / 2, 1e-12);
  const lb::LidarConfig d = config_from("lidar: {}\n");
  EXPECT_EQ(d.spec.name, "vlp16");
  EXPECT_DOUBLE_EQ(d.mount.height_above_ground_m, 1.8);
  EXPECT_DOUBLE_EQ(d.mount.T_vehicle_sensor.translation().z(), 1.8);
}

TEST(LidarYaml, BadValuesNameFileLineAndField) {
  EXPECT_EQ(config_error("lidar:\n  model: vlp16\n  rotation_hz: 25\n"),
            "s.yaml:3: field 'lidar.rotation_hz': must be in [5.000000, 20.000000]");
  // One rule: a config built in code gets the loader's message from validate().
  lb::LidarConfig built = config_from("lidar:\n  model: vlp16\n");
  built.rotation_hz = 25.0;
  try {
    lb::validate(built);
    ADD_FAILURE() << "no error";
  } catch (const lb::ConfigError& e) {
    EXPECT_STREQ(e.what(), "lidar config: field 'rotation_hz': must be in [5.000000, 20.000000]");
  }
  EXPECT_NE(
      config_error("lidar:\n  return_mode: both\n").find("s.yaml:2: field 'lidar.return_mode'"),
      std::string::npos);
  EXPECT_NE(config_error("lidar:\n  model: os1_64\n  return_mode: dual\n").find("no dual"),
            std::string::npos);
  EXPECT_NE(config_error("lidar:\n  spin: 3\n").find("unknown key"), std::string::npos);
  EXPECT_NE(config_error("lidar:\n  model: nosuch\n").find("field 'lidar.model'"),
            std::string::npos);
  EXPECT_NE(config_error("lidar:\n  mount: {z_m: 1.5, roll: 3}\n").find("lidar.mount.roll"),
            std::string::npos);
  EXPECT_NE(config_error("lidar:\n  dropout_probability: 1.5\n").find("dropout_probability"),
            std::string::npos);
}

TEST(LidarYaml, BadModelFileIsRejected) {
  const std::string dir = testing::TempDir();
  const std::string p = dir + "/bad_model.yaml";
  std::ofstream(p) << "name: x\nelevation_deg: [1, 2]\nvertical_offset_m: [0]\n"
                      "rotation_hz: {default: 10, min: 5, max: 20}\nreturn_modes: [strongest]\n";
  try {
    lb::load_lidar_spec(p);
    FAIL() << "no error";
  } catch (const lb::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(":3: field 'vertical_offset_m'"), std::string::npos)
        << e.what();
  }
}

TEST(LidarConfig, ValidationRejectsWhatTheSpecCannotDo) {
  lb::LidarConfig c;
  c.rotation_hz = 30;
  EXPECT_THROW(lb::LidarScanner{c}, lb::ConfigError);
  c = lb::LidarConfig{};
  c.dropout_probability = -0.1;
  EXPECT_THROW(lb::LidarScanner{c}, lb::ConfigError);
  c = lb::LidarConfig{};
  c.spec.return_modes = {lb::ReturnMode::kStrongest};
  c.return_mode = lb::ReturnMode::kLast;
  EXPECT_THROW(lb::LidarScanner{c}, lb::ConfigError);
}

}  // namespace
