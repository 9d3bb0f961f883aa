// VLP-16 captures (the packet format is pcap_test's): round trips through the writer and
// reader, packet timing, the real captures under LB_SHARED_DIR and malformed files.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <lb/core/error.hpp>
#include <lb/core/pose.hpp>
#include <lb/sensors/vlp16_pcap.hpp>
#include <map>
#include <memory>

namespace fs = std::filesystem;

namespace {

const fs::path kCaptures = fs::path(LB_SHARED_DIR) / "data" / "vlp16-captures";

fs::path temp_dir() {
  const fs::path d = fs::temp_directory_path() / "lb_vlp16_pcap_test";
  fs::create_directories(d);
  return d;
}

std::shared_ptr<lb::RayDevice> device() {
  static auto d = std::make_shared<lb::RayDevice>();
  return d;
}

// Ground, a wall ahead-left and a panel in front of it (two echoes for divergent beams).
lb::TriangleMesh street() {
  lb::TriangleMesh m;
  m.add_quad({-200, -200, 0}, {200, -200, 0}, {200, 200, 0}, {-200, 200, 0},
             lb::Material::kAsphalt);
  m.add_quad({20, -30, 0}, {20, -30, 6}, {20, 30, 6}, {20, 30, 0}, lb::Material::kConcrete);
  m.add_quad({14, -0.5f, 0}, {14, -0.5f, 4}, {14, 0.5f, 4}, {14, 0.5f, 0}, lb::Material::kSign);
  return m;
}

std::vector<lb::LidarFrame> scan_frames(const lb::LidarConfig& cfg, int count) {
  lb::RayScene scene(device(), street());
  const lb::LidarScanner scanner(cfg);
  std::vector<lb::LidarFrame> frames;
  for (int i = 0; i < count; ++i) {
    const double t = i * scanner.sweep_period_s();
    const lb::Pose a = lb::planar_pose(5.0 * t, 0, 1.8, 0.0);
    const lb::Pose b = lb::planar_pose(5.0 * (t + scanner.sweep_period_s()), 0, 1.8, 0.0);
    frames.push_back(scanner.scan(scene, a, b, t, i));
  }
  return frames;
}

fs::path write_capture(const lb::LidarConfig& cfg, const std::vector<lb::LidarFrame>& frames,
                       const std::string& name) {
  const fs::path p = temp_dir() / name;
  lb::Vlp16PcapWriter w(p, cfg, 1.7e9);
  for (const auto& f : frames) w.write_frame(f);
  w.close();
  return p;
}

struct Key {
  long long seq;
  int ring, ret;
  bool operator<(const Key& o) const {
    return std::tie(seq, ring, ret) < std::tie(o.seq, o.ring, o.ret);
  }
};

// Points of many frames by (firing sequence, ring, return) on absolute time.
std::map<Key, lb::LidarPoint> by_firing(const std::vector<lb::LidarFrame>& frames,
                                        double t_offset_s) {
  const std::vector<double> dt = lb::laser_firing_offsets_s(lb::vlp16_spec());
  const std::vector<int> laser = lb::lasers_of_rings(lb::vlp16_spec());
  std::map<Key, lb::LidarPoint> m;
  for (const auto& f : frames)
    for (const auto& p : f.points) {
      const double t = f.t_start_s - t_offset_s + p.time_s - dt[std::size_t(laser[p.ring])];
      m[{std::llround(t / 55.296e-6), p.ring, p.return_index}] = p;
    }
  return m;
}

double range_of(const lb::LidarPoint& p) {
  static const std::vector<int> laser = lb::lasers_of_rings(lb::vlp16_spec());
  const double dz = p.z - lb::vlp16_spec().lasers[std::size_t(laser[p.ring])].vertical_offset_m;
  return std::sqrt(double(p.x) * p.x + double(p.y) * p.y + dz * dz);
}

double azimuth_deg(const lb::LidarPoint& p) { return std::atan2(-p.y, p.x) * 180.0 / M_PI; }

void expect_round_trip(const lb::LidarConfig& cfg, const std::string& name) {
  const auto frames = scan_frames(cfg, 3);
  const lb::Vlp16Capture cap = lb::read_vlp16_pcap(write_capture(cfg, frames, name), {true});
  EXPECT_EQ(cap.return_mode, cfg.return_mode);
  EXPECT_EQ(cap.product_id, 0x22);
  EXPECT_TRUE(cap.warnings.empty());
  const auto want = by_firing(frames, 0.0), got = by_firing(cap.frames, 1.7e9);
  ASSERT_EQ(want.size(), got.size());
  for (const auto& [key, p] : want) {
    const auto it = got.find(key);
    ASSERT_NE(it, got.end()) << "seq " << key.seq << " ring " << key.ring;
    EXPECT_NEAR(range_of(it->second), range_of(p), 0.001 + 1e-4);  // half the 2 mm unit
    EXPECT_NEAR(std::remainder(azimuth_deg(it->second) - azimuth_deg(p), 360.0), 0.0, 0.0101);
    EXPECT_EQ(it->second.intensity, p.intensity);
  }
}

TEST(Vlp16Pcap, StrongestReturnRoundTrip) {
  lb::LidarConfig cfg;
  cfg.seed = 11;
  expect_round_trip(cfg, "strongest.pcap");
}

// A capture written by the bench and decoded by the bench: ring 0 is the lowest beam (-15 deg),
// ring 15 the highest, as ROS drivers number them (the packets hold channels by laser id).
TEST(Vlp16Pcap, DecodedRingZeroIsTheLowestBeam) {
  lb::LidarConfig cfg;
  cfg.seed = 12;
  const auto frames = scan_frames(cfg, 3);
  const lb::Vlp16Capture cap =
      lb::read_vlp16_pcap(write_capture(cfg, frames, "rings.pcap"), {true});
  ASSERT_FALSE(cap.frames.empty());
  std::map<int, double> min_el, max_el;
  static const std::vector<int> laser = lb::lasers_of_rings(lb::vlp16_spec());
  for (const auto& f : cap.frames)
    for (const auto& p : f.points) {
      const double dz = p.z - lb::vlp16_spec().lasers[std::size_t(laser[p.ring])].vertical_offset_m;
      const double el = std::atan2(dz, std::hypot(p.x, p.y)) * 180.0 / M_PI;
      min_el.try_emplace(p.ring, el);
      max_el.try_emplace(p.ring, el);
      min_el[p.ring] = std::min(min_el[p.ring], el);
      max_el[p.ring] = std::max(max_el[p.ring], el);
    }
  ASSERT_TRUE(min_el.count(0));
  EXPECT_NEAR(min_el[0], -15.0, 0.05);
  EXPECT_NEAR(max_el[0], -15.0, 0.05);
  for (const auto& [ring, el] : min_el) EXPECT_NEAR(el, -15.0 + 2.0 * ring, 0.05) << ring;
}

TEST(Vlp16Pcap, DualReturnRoundTrip) {
  lb::LidarConfig cfg;
  cfg.return_mode = lb::ReturnMode::kDual;
  cfg.divergence_rays = 7;
  cfg.spec.beam_divergence_rad = 0.02;  // wide, so the panel's edges give two echoes
  const auto frames = scan_frames(cfg, 1);
  int last = 0;
  for (const auto& p : frames[0].points) last += p.return_index == 1;
  EXPECT_GT(last, 10);
  expect_round_trip(cfg, "dual.pcap");
}

TEST(Vlp16Pcap, OnePacketEvery1327usAt600Rpm) {
  lb::LidarConfig cfg;
  const fs::path p = write_capture(cfg, scan_frames(cfg, 2), "rate.pcap");
  const lb::Vlp16Capture cap = lb::read_vlp16_pcap(p);
  ASSERT_GT(cap.packet_times_s.size(), 100u);
  // 0.2 s of firings in 24-sequence packets, the last one padded.
  EXPECT_EQ(cap.data_packets, static_cast<size_t>(std::ceil(0.2 / 55.296e-6 / 24)));
  for (size_t i = 1; i < cap.packet_times_s.size(); ++i)
    EXPECT_NEAR((cap.packet_times_s[i] - cap.packet_times_s[i - 1]) * 1e6, 1327.104, 1.0);
  EXPECT_EQ(cap.frames.size(), 1u);  // one full revolution between the two azimuth wraps
}

TEST(Vlp16Pcap, DualPacketsComeTwiceAsOften) {
  lb::LidarConfig cfg;
  cfg.return_mode = lb::ReturnMode::kDual;
  const lb::Vlp16Capture cap =
      lb::read_vlp16_pcap(write_capture(cfg, scan_frames(cfg, 1), "dualrate.pcap"));
  for (size_t i = 1; i < cap.packet_times_s.size(); ++i)
    EXPECT_NEAR((cap.packet_times_s[i] - cap.packet_times_s[i - 1]) * 1e6, 663.552, 1.0);
}

TEST(Vlp16Pcap, RealMrptCaptureDecodes) {
  const fs::path p = kCaptures / "mrpt_vlp16_gps.pcap";
  if (!fs::exists(p)) GTEST_SKIP() << "reference capture absent: " << p;
  const lb::Vlp16Capture cap = lb::read_vlp16_pcap(p);
  EXPECT_EQ(cap.data_packets, 293u);
  EXPECT_EQ(cap.position_packets, 57u);
  EXPECT_EQ(cap.product_id, 0x22);
  EXPECT_EQ(cap.return_mode, lb::ReturnMode::kStrongest);
  EXPECT_TRUE(cap.warnings.empty());
  ASSERT_EQ(cap.frames.size(), 3u);
  EXPECT_EQ(cap.frames[0].points.size(), 18561u);
  EXPECT_EQ(cap.frames[1].points.size(), 18554u);
  EXPECT_EQ(cap.frames[2].points.size(), 18482u);
  for (const auto& f : cap.frames) {
    EXPECT_NEAR(f.t_end_s - f.t_start_s, 0.1, 0.005);  // about 600 rpm
    for (const auto& pt : f.points) {
      EXPECT_GE(range_of(pt), 0.49);
      EXPECT_LE(range_of(pt), 2.85);
    }
  }
  ASSERT_EQ(cap.nmea.size(), 57u);
  EXPECT_EQ(cap.nmea[0].rfind("$GPRMC,", 0), 0u);
  for (size_t i = 1; i < cap.packet_times_s.size(); ++i)
    EXPECT_NEAR((cap.packet_times_s[i] - cap.packet_times_s[i - 1]) * 1e6, 1327.0, 250.0);
  const lb::Vlp16Capture all = lb::read_vlp16_pcap(p, {true, false});
  EXPECT_EQ(all.frames.size(), 5u);  // plus the cut-off revolutions at both ends
  EXPECT_TRUE(all.nmea.empty());
}

TEST(Vlp16Pcap, RealCaptureWithProductByte0x21IsToleratedWithAWarning) {
  const fs::path p = kCaptures / "rust_lidar_utils_vlp16.pcap";
  if (!fs::exists(p)) GTEST_SKIP() << "reference capture absent: " << p;
  const lb::Vlp16Capture cap = lb::read_vlp16_pcap(p, {true});
  EXPECT_EQ(cap.data_packets, 84u);
  EXPECT_EQ(cap.position_packets, 16u);
  EXPECT_EQ(cap.product_id, 0x21);
  ASSERT_EQ(cap.warnings.size(), 1u);
  EXPECT_NE(cap.warnings[0].find("0x21"), std::string::npos);
  EXPECT_TRUE(cap.nmea.empty());     // its GPS is all zeros
  ASSERT_EQ(cap.frames.size(), 2u);  // about 1.1 revolutions: no full one
  double r_max = 0;
  for (const auto& f : cap.frames)
    for (const auto& pt : f.points) r_max = std::max(r_max, range_of(pt));
  EXPECT_NEAR(r_max, 109.8, 0.1);
  EXPECT_TRUE(lb::read_vlp16_pcap(p).frames.empty());
}

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void write_bytes(const fs::path& p, const std::string& s) {
  std::ofstream(p, std::ios::binary).write(s.data(), std::streamsize(s.size()));
}

std::string error_of(const fs::path& p) {
  try {
    lb::read_vlp16_pcap(p);
  } catch (const lb::ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Vlp16Pcap, MalformedCapturesThrowClearErrors) {
  lb::LidarConfig cfg;
  const std::string good = read_all(write_capture(cfg, scan_frames(cfg, 1), "good.pcap"));
  const fs::path bad = temp_dir() / "bad.pcap";
  write_bytes(bad, good.substr(0, good.size() - 100));
  EXPECT_NE(error_of(bad).find("truncated"), std::string::npos) << error_of(bad);
  write_bytes(bad, good.substr(0, 30));
  EXPECT_NE(error_of(bad).find("truncated"), std::string::npos) << error_of(bad);
  std::string s = good;
  s[0] = 'X';
  write_bytes(bad, s);
  EXPECT_NE(error_of(bad).find("not a pcap file"), std::string::npos) << error_of(bad);
  s = good;
  const std::uint32_t huge = 2000000000u;  // a 2 GB record
  for (int i = 0; i < 4; ++i) s[24 + 8 + i] = char((huge >> (8 * i)) & 0xFF);
  write_bytes(bad, s);
  EXPECT_NE(error_of(bad).find("absurd"), std::string::npos) << error_of(bad);
  EXPECT_NE(error_of(bad).find("record 1"), std::string::npos) << error_of(bad);
  write_bytes(bad, good.substr(0, 10));
  EXPECT_NE(error_of(bad).find("header"), std::string::npos) << error_of(bad);
  EXPECT_NE(error_of(temp_dir() / "absent.pcap").find("cannot open"), std::string::npos);
}

TEST(Vlp16Pcap, EmptyFramesStillMakePackets) {
  lb::LidarConfig cfg;
  lb::LidarFrame empty;
  const fs::path p = temp_dir() / "empty.pcap";
  lb::Vlp16PcapWriter w(p, cfg);
  w.write_frame(empty);
  w.close();
  const lb::Vlp16Capture cap = lb::read_vlp16_pcap(p, {true});
  EXPECT_EQ(cap.data_packets, w.packets_written());
  EXPECT_GT(cap.data_packets, 70u);
  EXPECT_TRUE(cap.frames.empty());
}

}  // namespace
