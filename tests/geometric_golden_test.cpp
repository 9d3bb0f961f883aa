// The geometric detector's outputs against golden values (issue 20): recorded from the
// detector before its speed-up (commit 8c02238) on jittered synthetic frames, so a faster
// implementation is shown to give the same detections: the same boxes bit for bit, the same
// points (count and index sum), the same ground planes. A change that alters any result (a
// different RANSAC sampling, float instead of double somewhere) fails here.
#include <gtest/gtest.h>

#include <cstdint>
#include <lb/detectors/geometric.hpp>

#include <lb/testing/synthetic_scene.hpp>
#include "../detectors/src/opencv_adapter.hpp"

namespace lb {
namespace {

struct GoldenObstacle {
  int id;
  Eigen::Vector3d centre;
  double length_m, width_m, height_m, yaw_rad;  // yaw 99: none
  Eigen::Vector2d velocity_mps;
  std::size_t points;
  std::uint64_t index_sum;
};

struct GoldenPlane {
  Eigen::Vector3d normal;
  double offset;
  int fitted;
};

// The bench's traffic (bench/geometric_bench.cpp), frame k, jittered by 3 cm.
LidarFrame traffic_frame(int k) {
  test::SyntheticScene s;
  s.boxes.push_back(test::van(-8.0 + 1.0 * k, 3.5, 0.0, 1));
  s.boxes.push_back(test::van(20.0, 0.0, 0.0, 2));
  s.boxes.push_back(test::van(30.0 - 2.0 * k, -8.0, 0.4, 3));
  LidarFrame f = test::cast_vlp16(s, static_cast<std::uint64_t>(k), 0.1 * (k + 1));
  test::jitter(f, 100 + static_cast<std::uint64_t>(k), 0.03);
  return f;
}

// Three vans on a banked and pitched road, jittered by 5 cm.
LidarFrame tilted_frame() {
  test::SyntheticScene s;
  s.ground_normal = test::tilted_normal(3.0, -2.0);
  s.boxes.push_back(test::van(12.0, -3.0, 0.2, 1));
  s.boxes.push_back(test::van(-15.0, 5.0, 1.0, 2));
  s.boxes.push_back(test::van(35.0, 10.0, 0.0, 3));
  LidarFrame f = test::cast_vlp16(s);
  test::jitter(f, 7, 0.05);
  return f;
}

void expect_golden(const DetectionResult& r, const std::vector<GoldenObstacle>& want,
                   const char* name) {
  ASSERT_EQ(r.obstacles.size(), want.size()) << name;
  for (std::size_t k = 0; k < want.size(); ++k) {
    const Obstacle& o = r.obstacles[k];
    const GoldenObstacle& w = want[k];
    EXPECT_EQ(o.id, w.id) << name << " #" << k;
    EXPECT_EQ(o.centre, w.centre) << name << " #" << k;
    EXPECT_EQ(o.length_m, w.length_m) << name << " #" << k;
    EXPECT_EQ(o.width_m, w.width_m) << name << " #" << k;
    EXPECT_EQ(o.height_m, w.height_m) << name << " #" << k;
    EXPECT_EQ(o.yaw_rad.value_or(99.0), w.yaw_rad) << name << " #" << k;
    EXPECT_EQ(o.velocity_mps, w.velocity_mps) << name << " #" << k;
    EXPECT_EQ(o.point_indices.size(), w.points) << name << " #" << k;
    std::uint64_t sum = 0;
    for (auto i : o.point_indices) sum += i;
    EXPECT_EQ(sum, w.index_sum) << name << " #" << k;
  }
}

DetectionResult detect_once(const LidarFrame& f, const GeometricConfig& c) {
  GeometricDetector det(c);
  return det.detect(f);
}

// Recorded from commit 8c02238. One obstacle per line: id, centre, length, width, height, yaw
// (99: none), velocity, point count, point index sum; one plane per segment along x: normal,
// offset, fitted (0: borrowed from the inner segment).
// clang-format off
const std::vector<GoldenObstacle> kTraffic = {
    {0, {-4.9499999999999993, 3.4499999999999993, -0.53510283139421499}, 5.3999999999999995, 2.3999999999999999, 2.5276496410369873, 99, {0, 0}, 2575, 14150659},
    {1, {17.399999999999991, 0, -0.73244322159298458}, 0.29999999999999999, 2.1000000000000001, 2.1365110874176025, 99, {0, 0}, 132, 891226},
    {2, {23.549999999999997, -7.9499999999999993, -0.66433876407809267}, 4.7999999999999998, 4.2000000000000002, 2.2727293968200684, 99, {0, 0}, 159, 2095597},
};
const std::vector<GoldenObstacle> kTilted = {
    {0, {-14.100000000000001, 4.5, -0.79750763063173657}, 2.6999999999999997, 4.5, 2.5236296653747559, 99, {0, 0}, 378, 2668252},
    {1, {11.249999999999996, -3.1500000000000021, -0.43828648408925308}, 4.2000000000000002, 3, 2.2735514640808105, 99, {0, 0}, 477, 6250793},
    {2, {13.949999999999996, -1.5, -0.56701385414708594}, 0.59999999999999998, 0.29999999999999999, 1.6541626453399658, 99, {0, 0}, 12, 163102},
    {3, {32.699999999999996, 9.8999999999999986, 0.25675363644758065}, 0.89999999999999991, 2.1000000000000001, 0.79815346002578735, 99, {0, 0}, 18, 13779},
};
const std::vector<GoldenObstacle> kTrafficLShape = {
    {0, {-4.9639917242642744, 3.4849864373623745, -0.53510283139421499}, 4.9878003597259521, 2.0297095775604248, 2.5276496410369873, 1.3010426069826053e-18, {0, 0}, 2575, 14150659},
    {1, {17.500617489791267, -0.00015099951898777742, -0.73244322159298458}, 2.002209496005158, 0.063514233346504717, 2.1365110874176025, 1.5655603390389137, {0, 0}, 132, 891226},
    {2, {23.919699955069298, -7.9756903066254079, -0.66433876407809267}, 4.9219781719076412, 1.9711300101824105, 2.2727293968200684, 0.40142572795869597, {0, 0}, 159, 2095597},
};
const std::vector<GoldenObstacle> kTrackedFrame5 = {
    {1, {-2.9698484559843537, 2.9731919447993791, -0.53615771292306813}, 5.0999999999999996, 0.59999999999999998, 2.528430700302124, 99, {9.9196503921443551, -1.3668219397695451}, 3885, 21752094},
    {2, {17.399999999999991, 0, -0.73165317957173115}, 0.29999999999999999, 2.1000000000000001, 2.1319296360015869, 99, {0, 0}, 132, 951898},
    {3, {19.639408722899731, -7.9224599176388013, -0.69163164955534739}, 4.7999999999999998, 4.2000000000000002, 2.210383415222168, 99, {-19.844233132646359, 0.20330102285157736}, 194, 2714806},
};
const std::size_t kTrafficGround = 11043, kTrafficAbove = 2869;
const std::vector<GoldenPlane> kTrafficPlanes = {
    {{0.00070363526933483209, 3.8969846697133438e-05, 0.99999975168934863}, 1.8234821377618442, 1},
    {{3.794793876184721e-05, -4.9527912682605126e-05, 0.99999999805346995}, 1.7992863620066681, 1},
    {{6.4955827621154976e-05, 4.9658006735168004e-05, 0.99999999665741135}, 1.7995685278821825, 1},
    {{-8.2366877757024949e-06, -5.9345063967053322e-05, 0.99999999820516017}, 1.7986270157002804, 1},
};
const std::size_t kTiltedGround = 12247, kTiltedAbove = 937;
const std::vector<GoldenPlane> kTiltedPlanes = {
    {{-0.034802588388122509, -0.052303539682231608, 0.99802460870371135}, 1.7999039279463369, 0},
    {{-0.034802588388122509, -0.052303539682231608, 0.99802460870371135}, 1.7999039279463369, 1},
    {{-0.034927892609422098, -0.052305116020667515, 0.99802014867232469}, 1.8001215035007787, 1},
    {{-0.033834001874484827, -0.052229238935018352, 0.99806180515909249}, 1.7654885704319581, 1},
};
// clang-format on

TEST(GeometricGolden, SameDetectionsAsBeforeTheSpeedUp) {
  GeometricConfig c;
  c.tracking = false;
  expect_golden(detect_once(traffic_frame(3), c), kTraffic, "traffic");
  expect_golden(detect_once(tilted_frame(), c), kTilted, "tilted");
  GeometricConfig l = parse_geometric_params({}, true);
  l.tracking = false;
  expect_golden(detect_once(traffic_frame(3), l), kTrafficLShape, "lshape");
  GeometricDetector tracked(GeometricConfig{});  // six frames: confirmed tracks, velocities
  DetectionResult r;
  for (int k = 0; k < 6; ++k) r = tracked.detect(traffic_frame(k));
  expect_golden(r, kTrackedFrame5, "tracked");
}

void expect_planes(const LidarFrame& f, std::size_t ground, std::size_t above,
                   const std::vector<GoldenPlane>& want, const char* name) {
  const GeometricConfig c;
  OccupancyGrid grid = make_occupancy_grid(c.grid);
  const auto fe = run_geometric_front_end(f, c, grid);
  EXPECT_EQ(fe.ground_points, ground) << name;
  EXPECT_EQ(fe.above_ground_points.size(), above) << name;
  ASSERT_EQ(fe.ground_planes.size(), want.size()) << name;
  for (std::size_t s = 0; s < want.size(); ++s) {
    EXPECT_EQ(fe.ground_planes[s].normal, want[s].normal) << name << " segment " << s;
    EXPECT_EQ(fe.ground_planes[s].offset, want[s].offset) << name << " segment " << s;
    EXPECT_EQ(fe.ground_planes[s].fitted, want[s].fitted != 0) << name << " segment " << s;
  }
}

TEST(GeometricGolden, SameGroundPlanesAsBeforeTheSpeedUp) {
  expect_planes(traffic_frame(3), kTrafficGround, kTrafficAbove, kTrafficPlanes, "traffic");
  expect_planes(tilted_frame(), kTiltedGround, kTiltedAbove, kTiltedPlanes, "tilted");
}

// Random masks, from sparse to dense, in odd sizes: the own morphology and components give
// the OpenCV results cell for cell (labels included) and component for component.
std::vector<std::uint8_t> random_mask(int rows, int cols, double density, std::uint64_t seed) {
  LidarFrame f;  // test::jitter's generator, reused: a point per cell, x in [-1, 1)
  f.points.resize(static_cast<std::size_t>(rows) * cols);
  test::jitter(f, seed, 1.0);
  std::vector<std::uint8_t> m(f.points.size());
  for (std::size_t i = 0; i < m.size(); ++i) m[i] = 0.5 * (f.points[i].x + 1.0) < density;
  return m;
}

TEST(GeometricGolden, GridOpsGiveTheOpenCvResults) {
  GridScratch scratch;
  int cases = 0;
  for (const auto& [rows, cols] : {std::pair{1, 1}, {7, 5}, {33, 41}, {97, 64}, {333, 333}}) {
    GridScratch reuse_scratch;  // one labels vector reused mask after mask, as the detector does
    std::vector<int> reused_labels;
    for (double density : {0.0, 0.02, 0.1, 0.3, 0.6, 0.95})
      for (int k_open : {0, 2, 3})
        for (int k_close : {0, 2, 3}) {
          const auto seed = static_cast<std::uint64_t>(++cases);
          const auto in = random_mask(rows, cols, density, seed);
          auto want = in, got = in;
          opencv_adapter::open_close(want, rows, cols, k_open, k_close);
          open_close(got, rows, cols, k_open, k_close, scratch);
          ASSERT_EQ(got, want) << rows << "x" << cols << " density " << density << " open "
                               << k_open << " close " << k_close;
          std::vector<int> want_labels, got_labels;
          const auto want_cc = opencv_adapter::connected_components(in, rows, cols, want_labels);
          const auto got_cc = connected_components(in, rows, cols, got_labels, scratch);
          ASSERT_EQ(got_labels, want_labels) << rows << "x" << cols << " density " << density;
          connected_components(in, rows, cols, reused_labels, reuse_scratch);
          ASSERT_EQ(reused_labels, want_labels) << rows << "x" << cols << " density " << density;
          ASSERT_EQ(got_cc.size(), want_cc.size());
          for (std::size_t k = 0; k < got_cc.size(); ++k) {
            EXPECT_EQ(got_cc[k].row_min, want_cc[k].row_min);
            EXPECT_EQ(got_cc[k].col_min, want_cc[k].col_min);
            EXPECT_EQ(got_cc[k].rows, want_cc[k].rows);
            EXPECT_EQ(got_cc[k].cols, want_cc[k].cols);
            EXPECT_EQ(got_cc[k].area_cells, want_cc[k].area_cells);
          }
        }
  }
  // A reused labels vector after a wider window: the old corners' labels are cleared.
  GridScratch reuse;
  std::vector<int> labels, want;
  std::vector<std::uint8_t> corners(64, 0), centre(64, 0);
  corners[0] = corners[7] = corners[56] = corners[63] = 1;
  centre[27] = centre[28] = 1;
  for (const auto* mask : {&corners, &centre}) {
    connected_components(*mask, 8, 8, labels, reuse);
    opencv_adapter::connected_components(*mask, 8, 8, want);
    EXPECT_EQ(labels, want);
  }
}

}  // namespace
}  // namespace lb
