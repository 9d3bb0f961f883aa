// Fidelity of the emulated VLP-16 against the real captures in ../shared (issue 25, item 5;
// docs/lidar.md "Fidelity against real captures"). A real capture and a simulated frame share
// the sensor's structure, not the scene: channel slots per revolution, the share of slots with a
// return per ring where every surface is near, the ring order, and the range limit. Tests on a
// capture skip with a message when the shared folder is absent.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <lb/eval/point_stats.hpp>
#include <lb/sensors/vlp16_pcap.hpp>
#include <optional>
#include <vector>

#include <lb/testing/lidar_scenes.hpp>

namespace {

namespace fs = std::filesystem;
using namespace lb_test;  // NOLINT: test helpers

constexpr int kRings = 16;
constexpr double kSequenceS = 55.296e-6;  // VLP-16 manual: one firing sequence of 16 lasers

std::optional<lb::Vlp16Capture> load(const char* name, bool include_partial = false) {
  const fs::path p = fs::path(LB_SHARED_DIR) / "data" / "vlp16-captures" / name;
  if (!fs::exists(p)) return std::nullopt;
  return lb::read_vlp16_pcap(p, {include_partial, false});
}

// A decoded frame spans whole blocks of two sequences (it is split where a block's azimuth
// wraps), so its firing sequences are its duration over the sequence period, to rounding of the
// packets' whole-microsecond timestamps.
long long sequences_of(const lb::LidarFrame& f) {
  return 2 * std::llround((f.t_end_s - f.t_start_s) / (2.0 * kSequenceS));
}

// The rotation rate from the points' azimuths against their firing times (least squares), which
// does not use the frame's length: azimuth clockwise from +x in degrees, unwrapped past 360.
double rotation_hz_of(const lb::LidarFrame& f) {
  const double half = 0.5 * (f.t_end_s - f.t_start_s);
  double st = 0, sa = 0, stt = 0, sta = 0;
  for (const auto& p : f.points) {
    double az = std::atan2(-double(p.y), double(p.x)) / kDeg;
    if (az < 0) az += 360.0;
    if (p.time_s > half && az < 180.0) az += 360.0;
    st += p.time_s, sa += az, stt += double(p.time_s) * p.time_s, sta += p.time_s * az;
  }
  const double n = double(f.points.size());
  return (n * sta - st * sa) / (n * stt - st * st) / 360.0;
}

lb::eval::PointStats stats_of(const std::vector<lb::LidarFrame>& frames) {
  lb::eval::PointStats s;
  for (const auto& f : frames) s.add(f);
  return s;
}

// A closed room around the sensor, like the indoor capture's (ranges 0.5-2.84 m): 4 x 3 m, the
// floor 1 m below the sensor and the ceiling 1.2 m above it.
lb::LidarFrame room_frame() {
  lb::TriangleMesh room;
  room.add_box({-2.0f, -1.5f, 0.8f}, {2.0f, 1.5f, 3.0f}, lb::Material::kConcrete);
  lb::RayScene scene(device(), room);
  return lb::LidarScanner(quiet_config()).scan(scene, at(0, 0, 1.8), at(0, 0, 1.8), 0.0, 0);
}

// The bench's firing grid at 10 Hz: sequences n starting at n x 55.296 us inside the sweep;
// 0.1 s / 55.296 us = 1808.45, so sweep 0 (n = 0..1808) has 1809 and sweep 1 has 1808, 18,085
// over the first ten sweeps (1 s / 55.296 us = 18084.49): 28,935.2 channel slots a revolution.
TEST(LidarFidelity, BenchFiringGridAtTenHz) {
  const lb::LidarConfig cfg = quiet_config();
  const lb::FiringGrid g0 = lb::firing_grid(cfg, 0.0), g1 = lb::firing_grid(cfg, 0.1);
  EXPECT_EQ(g0.end - g0.first, 1809);
  EXPECT_EQ(g1.end - g1.first, 1808);
  long long total = 0;
  for (int k = 0; k < 10; ++k) {
    const lb::FiringGrid g = lb::firing_grid(cfg, 0.1 * k);
    total += g.end - g.first;
  }
  EXPECT_EQ(total, 18085);
}

// Real slots per revolution against the bench's grid at the rate the capture itself shows.
TEST(LidarFidelityShared, SlotsPerRevolutionMatchTheFiringGrid) {
  const auto cap = load("mrpt_vlp16_gps.pcap");
  if (!cap) GTEST_SKIP() << "../shared/data/vlp16-captures absent (shared reference data)";
  ASSERT_EQ(cap->frames.size(), 3u);
  for (const auto& f : cap->frames) {
    const double hz = rotation_hz_of(f);
    lb::LidarConfig cfg = quiet_config();
    cfg.rotation_hz = hz;
    const lb::FiringGrid g = lb::firing_grid(cfg, 0.0);
    const long long real = sequences_of(f);
    std::cout << "real: " << real << " sequences (" << 16 * real << " slots), " << 60 * hz
              << " rpm; bench at that rate: " << g.end - g.first << "\n";
    // The real frame ends on a block (2 sequences); the fitted rate is good to ~0.01 %.
    EXPECT_NEAR(double(real), double(g.end - g.first), 2.0);
    // Against the bench's 10 Hz grid (1808.45 sequences): the capture turns at 599.2 rpm and
    // its revolutions hold up to 0.2 % more; 0.5 % leaves room for that much rpm jitter again.
    EXPECT_NEAR(double(real), 0.1 / kSequenceS, 0.005 * 0.1 / kSequenceS);
  }
}

// In a closed room every beam hits a wall within range: the bench returns on every slot, 1809 x
// 16 = 28,944 points, 1809 per ring (the indoor capture is no closed room: see below).
TEST(LidarFidelity, ClosedRoomReturnsOnEverySlot) {
  const lb::LidarFrame f = room_frame();
  EXPECT_EQ(f.points.size(), 1809u * kRings);
  const auto s = stats_of({f});
  ASSERT_EQ(s.returns_per_ring().size(), std::size_t(kRings));
  for (int r = 0; r < kRings; ++r) EXPECT_EQ(s.returns_per_ring()[r], 1809u) << "ring " << r;
}

// Isolated misses on continuous surfaces, per ring: firings whose neighbours on the same laser
// (the sequences before and after) both return within 5 cm of each other, and the share of them
// with no return of their own. A dropout-free sensor scores 0; scene edges barely enter.
struct Holes {
  long long candidates = 0, missing = 0;
  double rate() const { return candidates ? double(missing) / double(candidates) : 0.0; }
};

std::vector<Holes> isolated_misses(const std::vector<lb::LidarFrame>& frames) {
  const lb::LidarSpec spec = lb::vlp16_spec();
  const std::vector<double> offset = lb::laser_firing_offsets_s(spec);
  const std::vector<int> laser = lb::lasers_of_rings(spec);
  std::vector<Holes> holes(kRings);
  for (const auto& f : frames) {
    const long long n = sequences_of(f) + 2;
    std::vector<std::vector<float>> range(kRings, std::vector<float>(std::size_t(n), -1.0f));
    for (const auto& p : f.points) {
      const double t = p.time_s - offset[std::size_t(laser[p.ring])];
      const long long k = std::clamp(std::llround(t / kSequenceS), 0LL, n - 1);
      range[p.ring][std::size_t(k)] = std::sqrt(p.x * p.x + p.y * p.y + p.z * p.z);
    }
    for (int r = 0; r < kRings; ++r)
      for (std::size_t k = 1; k + 1 < range[r].size(); ++k) {
        const float a = range[r][k - 1], b = range[r][k + 1];
        if (a < 0 || b < 0 || std::abs(a - b) > 0.05f) continue;
        ++holes[r].candidates;
        holes[r].missing += range[r][k] < 0 ? 1 : 0;
      }
  }
  return holes;
}

// The indoor capture is no closed room: its low rings see nothing over about 180 degrees of
// azimuth (docs/lidar.md), so its share of slots with a return per ring (0.14 for ring 0 to 0.83)
// says where surfaces are, not how the sensor behaves. Where a surface is continuous the real
// sensor misses few firings, as the bench (no dropout by default) misses none.
TEST(LidarFidelity, ClosedRoomHasNoIsolatedMisses) {
  for (const Holes& h : isolated_misses({room_frame()})) {
    EXPECT_GT(h.candidates, 1700);
    EXPECT_EQ(h.missing, 0);
  }
}

TEST(LidarFidelityShared, IndoorCaptureHasFewIsolatedMissesOnEveryRing) {
  const auto cap = load("mrpt_vlp16_gps.pcap");
  if (!cap) GTEST_SKIP() << "../shared/data/vlp16-captures absent (shared reference data)";
  const std::vector<Holes> holes = isolated_misses(cap->frames);
  for (int r = 0; r < kRings; ++r) {
    std::cout << "ring " << r << ": " << holes[r].missing << " of " << holes[r].candidates << " = "
              << holes[r].rate() << "\n";
    // Measured 0.08 % (ring 3) to 2.4 % (ring 0, 674 candidates): a dropout of 5 % or more of
    // a ring's firings on near surfaces would be a sensor unlike this one.
    EXPECT_GT(holes[r].candidates, 500) << "ring " << r;
    EXPECT_LT(holes[r].rate(), 0.05) << "ring " << r;
  }
}

// Median elevation atan2(z, hypot(x, y)) of each ring's points.
std::vector<double> median_elevations(const std::vector<lb::LidarFrame>& frames) {
  std::vector<std::vector<double>> el(kRings);
  for (const auto& f : frames)
    for (const auto& p : f.points)
      el.at(p.ring).push_back(std::atan2(double(p.z), std::hypot(double(p.x), double(p.y))));
  std::vector<double> m;
  for (auto& e : el) {
    if (e.empty()) return {};
    std::nth_element(e.begin(), e.begin() + long(e.size() / 2), e.end());
    m.push_back(e[e.size() / 2] / kDeg);
  }
  return m;
}

TEST(LidarFidelityShared, RingZeroIsTheLowestBeamInRealAndSimulatedFrames) {
  const auto cap = load("mrpt_vlp16_gps.pcap");
  if (!cap) GTEST_SKIP() << "../shared/data/vlp16-captures absent (shared reference data)";
  const std::vector<double> real = median_elevations(cap->frames);
  const std::vector<double> sim = median_elevations({room_frame()});
  ASSERT_EQ(real.size(), std::size_t(kRings));
  ASSERT_EQ(sim.size(), std::size_t(kRings));
  for (int r = 0; r < kRings; ++r) {
    std::cout << "ring " << r << ": real " << real[r] << " sim " << sim[r] << "\n";
    if (r == 0) continue;
    EXPECT_GT(real[r], real[r - 1]) << "ring " << r;
    EXPECT_GT(sim[r], sim[r - 1]) << "ring " << r;
  }
}

// Outdoors the real sensor reports past its 100 m spec (to 109.8 m here), rarely; the bench cuts
// at max_range_m = 100 m.
TEST(LidarFidelityShared, OutdoorCaptureRarelyReportsPastTheSpecRange) {
  const auto cap = load("rust_lidar_utils_vlp16.pcap", true);
  if (!cap) GTEST_SKIP() << "../shared/data/vlp16-captures absent (shared reference data)";
  const auto s = stats_of(cap->frames);
  ASSERT_GT(s.points(), 10000u);
  const double beyond = double(s.range_beyond()) / double(s.points());
  double r_max = 0.0;
  for (const auto& f : cap->frames)
    for (const auto& p : f.points)
      r_max = std::max(r_max, std::sqrt(double(p.x * p.x + p.y * p.y + p.z * p.z)));
  std::cout << "beyond 100 m: " << s.range_beyond() << " of " << s.points() << ", max " << r_max
            << " m\n";
  EXPECT_LT(beyond, 0.001);  // measured 2 of 19,579
  EXPECT_LT(r_max, 120.0);   // measured 109.8 m: the spec's 100 m is typical, not a cut-off
  EXPECT_EQ(lb::vlp16_spec().max_range_m, 100.0);
}

}  // namespace
