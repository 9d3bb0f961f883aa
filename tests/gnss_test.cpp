// RTK-GNSS receiver model, its GGA sentences and the gnss YAML block (docs/gnss.md); the NMEA
// format itself is nmea_test.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <lb/core/pose.hpp>
#include <lb/formats/nmea.hpp>
#include <lb/scenarios/gnss_yaml.hpp>
#include <lb/sensors/gnss.hpp>
#include <lb/sensors/gnss_io.hpp>
#include <string>
#include <vector>

namespace {

constexpr double kPi = 3.14159265358979323846;

lb::GeoOrigin monza_origin() {
  lb::GeoOrigin o;  // near the Monza circuit, UTM 32N
  o.easting_m = 519000.0;
  o.northing_m = 5051000.0;
  o.height_m = 210.0;
  return o;
}

lb::GnssConfig no_transitions(lb::GnssConfig c) {
  c.fixed_to_float_per_s = c.fixed_to_single_per_s = 0.0;
  return c;
}

// Runs a receiver on a constant pose for duration_s, ticking at 100 Hz.
std::vector<lb::GnssFix> run_static(const lb::GnssConfig& cfg, const lb::Pose& T, double duration_s,
                                    std::uint64_t seed = 7) {
  lb::GnssReceiver rx(cfg, monza_origin(), seed);
  std::vector<lb::GnssFix> all;
  const int ticks = static_cast<int>(std::lround(duration_s * 100.0));
  for (int i = 0; i <= ticks; ++i) {
    auto fixes = rx.update(i * 0.01, T);
    all.insert(all.end(), fixes.begin(), fixes.end());
  }
  return all;
}

TEST(GnssReceiver, VanLeverArmIsBehindTheCentre) {
  const lb::Pose T = lb::planar_pose(120.0, -40.0, 0.0, 30.0 * kPi / 180.0);
  const auto fixes = run_static(no_transitions(lb::van_gnss_config()), T, 2000.0);
  ASSERT_GT(fixes.size(), 19000u);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& f : fixes) mean += T.inverse() * f.antenna_local_m;
  mean /= static_cast<double>(fixes.size());
  EXPECT_NEAR(mean.x(), -1.3, 0.005);  // 1.2 m ahead of the back of a 5 m van
  EXPECT_NEAR(mean.y(), 0.0, 0.005);   // 1 m in from either lateral edge of the 2 m van
  EXPECT_NEAR(mean.z(), 2.6, 0.008);
  EXPECT_NEAR(
      (T.inverse() * fixes.front().true_antenna_local_m - Eigen::Vector3d(-1.3, 0.0, 2.6)).norm(),
      0.0, 1e-12);
}

TEST(GnssReceiver, FixedErrorsMatchTheConfiguredSigma) {
  lb::GnssConfig cfg = no_transitions(lb::van_gnss_config());
  const double sigma_h = cfg.fixed_sigma_h_m + 1e-6 * cfg.fixed_ppm * cfg.baseline_m;  // 10 mm
  const auto fixes = run_static(cfg, lb::Pose::Identity(), 20000.0);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), sq = Eigen::Vector3d::Zero();
  for (const auto& f : fixes) {
    ASSERT_EQ(f.state, lb::GnssFixState::kRtkFixed);
    const Eigen::Vector3d e = f.antenna_local_m - f.true_antenna_local_m;
    sum += e;
    sq += e.cwiseProduct(e);
  }
  const double n = static_cast<double>(fixes.size());
  const Eigen::Vector3d sd = (sq / n - (sum / n).cwiseProduct(sum / n)).cwiseSqrt();
  EXPECT_NEAR(sd.x(), sigma_h, 0.1 * sigma_h);
  EXPECT_NEAR(sd.y(), sigma_h, 0.1 * sigma_h);
  EXPECT_NEAR(sd.z(), cfg.fixed_sigma_v_m, 0.1 * cfg.fixed_sigma_v_m);
  EXPECT_DOUBLE_EQ(fixes.front().sigma_h_m, sigma_h);
}

TEST(GnssReceiver, FixLossOccursAtTheConfiguredRate) {
  lb::GnssConfig cfg;
  cfg.fixed_to_float_per_s = 0.1;
  cfg.fixed_to_single_per_s = 0.02;
  cfg.float_to_fixed_per_s = 0.5;
  cfg.float_to_single_per_s = 0.0;
  cfg.single_to_float_per_s = 0.5;
  const auto fixes = run_static(cfg, lb::Pose::Identity(), 20000.0, 11);
  double t_fixed_s = 0.0, t_float_s = 0.0;
  int to_float = 0, to_single = 0, refix = 0;
  for (std::size_t i = 1; i < fixes.size(); ++i) {
    const auto a = fixes[i - 1].state, b = fixes[i].state;
    if (a == lb::GnssFixState::kRtkFixed) t_fixed_s += 0.1;
    if (a == lb::GnssFixState::kRtkFloat) t_float_s += 0.1;
    if (a == lb::GnssFixState::kRtkFixed && b == lb::GnssFixState::kRtkFloat) ++to_float;
    if (a == lb::GnssFixState::kRtkFixed && b == lb::GnssFixState::kSingle) ++to_single;
    if (a == lb::GnssFixState::kRtkFloat && b == lb::GnssFixState::kRtkFixed) ++refix;
  }
  EXPECT_NEAR(to_float / t_fixed_s, 0.1, 0.01);
  EXPECT_NEAR(to_single / t_fixed_s, 0.02, 0.004);
  EXPECT_NEAR(refix / t_float_s, 0.5, 0.05);  // re-fix after 2 s on average
}

TEST(GnssReceiver, RateLatencyAndEpochOrder) {
  lb::GnssConfig cfg;
  cfg.rate_hz = 20.0;
  cfg.latency_s = 0.03;
  lb::GnssReceiver rx(cfg, monza_origin(), 3);
  std::vector<lb::GnssFix> all;
  for (int i = 0; i <= 100; ++i) {
    const double t = i * 0.01;
    for (const auto& f : rx.update(t, lb::planar_pose(10.0 * t, 0.0, 0.0, 0.0))) {
      EXPECT_LE(f.output_s, t + 1e-9);
      EXPECT_GT(f.output_s, t - 0.01 - 1e-9);  // emitted on the first tick after output time
      all.push_back(f);
    }
  }
  ASSERT_EQ(all.size(), 20u);  // epochs 0.00 .. 0.95 (0.95 + 0.03 <= 1.0)
  for (std::size_t k = 0; k < all.size(); ++k) {
    EXPECT_NEAR(all[k].epoch_s, 0.05 * k, 1e-12);
    EXPECT_NEAR(all[k].output_s, 0.05 * k + 0.03, 1e-12);
    EXPECT_NEAR(all[k].true_antenna_local_m.x(), 10.0 * 0.05 * k, 1e-9);  // pose interpolated
  }
}

TEST(GnssReceiver, OriginLatLonAndZeroNoise) {
  lb::GnssConfig cfg = no_transitions(lb::ego_gnss_config());
  cfg.lever_arm_m.setZero();
  cfg.fixed_sigma_h_m = cfg.fixed_ppm = cfg.fixed_sigma_v_m = cfg.heading_sigma_rad = 0.0;
  lb::GeoOrigin o;  // on the central meridian of zone 32 at the equator: exactly 0 N, 9 E
  o.easting_m = 500000.0;
  o.northing_m = 0.0;
  o.height_m = 100.0;
  lb::GnssReceiver rx(cfg, o, 1);
  const auto fixes = rx.update(1.0, lb::planar_pose(0.0, 0.0, 0.0, 0.25));
  EXPECT_TRUE(fixes.empty());  // epoch 1.0 is measured but held until 1.0 + latency
  const auto later = rx.update(1.05, lb::planar_pose(0.0, 0.0, 0.0, 0.25));
  ASSERT_EQ(later.size(), 1u);
  const lb::GnssFix& f = later.front();
  EXPECT_NEAR(f.lat_deg, 0.0, 1e-12);
  EXPECT_NEAR(f.lon_deg, 9.0, 1e-12);
  EXPECT_NEAR(f.height_m, 100.0, 1e-9);
  EXPECT_DOUBLE_EQ(f.easting_m, 500000.0);
  EXPECT_DOUBLE_EQ(f.northing_m, 0.0);
  ASSERT_TRUE(f.heading_rad.has_value());
  EXPECT_NEAR(*f.heading_rad, 0.25, 1e-12);
}

TEST(GnssReceiver, MonzaOriginIsInLombardy) {
  lb::GnssConfig cfg = no_transitions(lb::ego_gnss_config());
  cfg.lever_arm_m.setZero();
  cfg.fixed_sigma_h_m = cfg.fixed_ppm = cfg.fixed_sigma_v_m = 0.0;
  const auto fixes = run_static(cfg, lb::Pose::Identity(), 0.2);
  ASSERT_FALSE(fixes.empty());
  EXPECT_NEAR(fixes[0].lat_deg, 45.61, 0.02);
  EXPECT_NEAR(fixes[0].lon_deg, 9.24, 0.02);
}

TEST(GnssReceiver, DeterministicBySeed) {
  const lb::GnssConfig cfg = lb::van_gnss_config();
  const auto a = run_static(cfg, lb::Pose::Identity(), 50.0, 42);
  const auto b = run_static(cfg, lb::Pose::Identity(), 50.0, 42);
  const auto c = run_static(cfg, lb::Pose::Identity(), 50.0, 43);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].antenna_local_m, b[i].antenna_local_m);
    EXPECT_EQ(a[i].state, b[i].state);
  }
  EXPECT_NE(a[10].antenna_local_m, c[10].antenna_local_m);
}

TEST(GnssReceiver, HeadingNoiseWrapsAroundPi) {
  lb::GnssConfig cfg = no_transitions(lb::ego_gnss_config());
  const double yaw = 179.9 * kPi / 180.0;
  const auto fixes = run_static(cfg, lb::planar_pose(0, 0, 0, yaw), 2000.0);
  double sq = 0.0;
  for (const auto& f : fixes) {
    ASSERT_TRUE(f.heading_rad.has_value());
    EXPECT_LE(std::abs(*f.heading_rad), kPi);
    const double e = lb::wrap_angle(*f.heading_rad - yaw);
    sq += e * e;
  }
  EXPECT_NEAR(std::sqrt(sq / fixes.size()), cfg.heading_sigma_rad, 0.1 * cfg.heading_sigma_rad);
  EXPECT_FALSE(run_static(lb::van_gnss_config(), lb::Pose::Identity(), 0.2)[0].heading_rad);
}

TEST(Nmea, FixQualityCodesFromStates) {
  lb::GnssConfig cfg;
  lb::GnssFix f;
  const std::pair<lb::GnssFixState, int> codes[] = {{lb::GnssFixState::kRtkFixed, 4},
                                                    {lb::GnssFixState::kRtkFloat, 5},
                                                    {lb::GnssFixState::kSingle, 1},
                                                    {lb::GnssFixState::kDgps, 2}};
  for (const auto& [state, code] : codes) {
    f.state = state;
    f.height_m = 210.0;
    const auto p = lb::parse_gga(lb::format_gga(lb::gga_fields(f, cfg)));
    ASSERT_TRUE(p.has_value());
    EXPECT_EQ(p->quality, code);
    EXPECT_NEAR(p->altitude_msl_m, 210.0 - cfg.geoid_separation_m, 1e-9);
    EXPECT_EQ(p->age_s.has_value(), state != lb::GnssFixState::kSingle);
  }
}

TEST(GnssWriters, CsvAndNmeaAppearOnCommit) {
  const auto dir = std::filesystem::temp_directory_path() / "lb_gnss_test";
  std::filesystem::create_directories(dir);
  const auto csv = dir / "gnss.csv", nmea = dir / "gnss.nmea";
  std::filesystem::remove(csv);
  std::filesystem::remove(nmea);
  const lb::GnssConfig cfg = lb::van_gnss_config();
  const auto fixes = run_static(cfg, lb::Pose::Identity(), 1.0);
  {
    lb::GnssCsvWriter w(csv);
    lb::NmeaWriter n(nmea);
    for (const auto& f : fixes) {
      w.append("van", f);
      n.append(f, cfg);
    }
    EXPECT_FALSE(std::filesystem::exists(csv));
    w.commit();
    n.commit();
  }
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, lb::GnssCsvWriter::header());
  int rows = 0;
  while (std::getline(in, line)) rows += line.rfind("van,", 0) == 0;
  EXPECT_EQ(rows, static_cast<int>(fixes.size()));
  std::ifstream nin(nmea);
  int sentences = 0;
  while (std::getline(nin, line)) {
    EXPECT_EQ(line.back(), '\r');
    EXPECT_TRUE(lb::parse_gga(line).has_value()) << line;
    ++sentences;
  }
  EXPECT_EQ(sentences, static_cast<int>(fixes.size()));
}

lb::Fields yaml_block(const std::string& text) {
  return lb::Fields(lb::load_yaml_text(text, "scenario.yaml"), "scenario.yaml",
                    "vehicles.van.gnss");
}

TEST(GnssYaml, ReadsKeysOverDefaults) {
  lb::GnssConfig cfg = lb::van_gnss_config();
  lb::read_gnss_config(
      yaml_block("lever_arm_m: [-1.0, 0.5, 2.4]\nrate_hz: 20\nlatency_s: 0.02\n"
                 "initial_state: rtk_float\nfixed_sigma_h_m: 0.009\nheading: true\n"),
      cfg);
  EXPECT_EQ(cfg.lever_arm_m, Eigen::Vector3d(-1.0, 0.5, 2.4));
  EXPECT_EQ(cfg.rate_hz, 20.0);
  EXPECT_EQ(cfg.latency_s, 0.02);
  EXPECT_EQ(cfg.initial_state, lb::GnssFixState::kRtkFloat);
  EXPECT_EQ(cfg.fixed_sigma_h_m, 0.009);
  EXPECT_TRUE(cfg.heading);
  EXPECT_EQ(cfg.fixed_sigma_v_m, lb::GnssConfig{}.fixed_sigma_v_m);  // untouched default
}

TEST(GnssYaml, BadValuesNameFileLineAndField) {
  struct Case {
    const char* yaml;
    const char* field;
    int line;
  };
  const Case cases[] = {{"latency_s: 0.1\nrate_hz: 50\n", "vehicles.van.gnss.rate_hz", 2},
                        {"lever_arm_m: [1, 2]\n", "vehicles.van.gnss.lever_arm_m", 1},
                        {"initial_state: lost\n", "vehicles.van.gnss.initial_state", 1},
                        {"rate_hz: 10\nsigma: 1\n", "vehicles.van.gnss.sigma", 2},
                        {"drift_fraction: 1.5\n", "vehicles.van.gnss.drift_fraction", 1},
                        {"hdop: fast\n", "vehicles.van.gnss.hdop", 1}};
  for (const Case& c : cases) {
    lb::GnssConfig cfg;
    try {
      lb::read_gnss_config(yaml_block(c.yaml), cfg);
      ADD_FAILURE() << "accepted: " << c.yaml;
    } catch (const lb::ConfigError& e) {
      EXPECT_EQ(e.field(), c.field);
      EXPECT_EQ(e.file(), "scenario.yaml");
      EXPECT_EQ(e.line(), c.line) << c.yaml;
    }
  }
}

}  // namespace
