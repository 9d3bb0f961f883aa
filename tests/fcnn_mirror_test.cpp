// FCNN test-time mirror averaging (detectors/src/fcnn/mirror.cpp): cell mapping, the sign of the
// offsets and of sin 2 theta, exact equivariance of the 4-pass average, and its parameter.
#include <gtest/gtest.h>

#include <cmath>
#include <lb/detectors/fcnn_cluster.hpp>
#include <lb/detectors/fcnn_detector.hpp>
#include <lb/detectors/fcnn_features.hpp>
#include <lb/detectors/fcnn_model.hpp>
#include <random>
#include <stdexcept>

namespace {

constexpr int kRows = 64, kCols = 64;

lb::FcnnRawOutput zero_output() {
  lb::FcnnRawOutput o;
  o.rows = kRows;
  o.cols = kCols;
  o.data.assign(static_cast<std::size_t>(lb::kFcnnOutputChannels) * kRows * kCols, 0.0f);
  return o;
}

float& at(lb::FcnnRawOutput& o, int ch, int r, int c) {
  return o.data[(static_cast<std::size_t>(ch) * o.rows + r) * o.cols + c];
}

// 64 x 64 cells over +-6.4 m with random points: a non-trivial 6-channel feature grid.
lb::FcnnFeatures random_features(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> xy(-6.4f, 6.4f), z(-2.0f, 1.0f), in(0.0f, 255.0f);
  std::vector<lb::LidarPoint> pts(400);
  for (lb::LidarPoint& p : pts) {
    p.x = xy(rng);
    p.y = xy(rng);
    p.z = z(rng);
    p.intensity = in(rng);
  }
  lb::FcnnGridConfig g;
  g.cells = kRows;
  g.range_m = 6.4;
  return lb::fcnn_features(pts, g);
}

}  // namespace

TEST(FcnnMirror, FeaturesMoveToTheMirroredCellAndBackExactly) {
  const lb::FcnnFeatures f = random_features(1);
  const lb::FcnnFeatures m = lb::mirror_features(f, true, false);
  for (int ch = 0; ch < f.channels; ++ch)
    for (int r = 0; r < kRows; r += 7)
      for (int c = 0; c < kCols; c += 5) ASSERT_EQ(m.at(ch, kRows - 1 - r, c), f.at(ch, r, c));
  const lb::FcnnFeatures both = lb::mirror_features(f, true, true);
  EXPECT_EQ(both.at(0, 0, 0), f.at(0, kRows - 1, kCols - 1));
  EXPECT_EQ(lb::mirror_features(both, true, true).data, f.data);
  EXPECT_TRUE(lb::mirror_features(lb::FcnnFeatures{}, true, true).data.empty());
}

TEST(FcnnMirror, UnmirroringFlipsTheOffsetAlongTheMirroredAxisAndSinOncePerMirror) {
  lb::FcnnRawOutput o = zero_output();
  at(o, lb::kChObjectness, 10, 20) = 2.0f;
  at(o, lb::kChOffsetRow, 10, 20) = 0.6f;   // [m] toward +row
  at(o, lb::kChOffsetCol, 10, 20) = -0.4f;  // [m] toward -col
  at(o, lb::kChHeadingCos, 10, 20) = 0.5f;
  at(o, lb::kChHeadingSin, 10, 20) = 0.8f;
  lb::FcnnRawOutput r = lb::unmirror_output(o, true, false),
                    c = lb::unmirror_output(o, false, true), b = lb::unmirror_output(o, true, true);
  EXPECT_EQ(at(r, lb::kChObjectness, 53, 20), 2.0f);  // row 10 -> 63 - 10
  EXPECT_EQ(at(r, lb::kChOffsetRow, 53, 20), -0.6f);
  EXPECT_EQ(at(r, lb::kChOffsetCol, 53, 20), -0.4f);
  EXPECT_EQ(at(r, lb::kChHeadingCos, 53, 20), 0.5f);
  EXPECT_EQ(at(r, lb::kChHeadingSin, 53, 20), -0.8f);
  EXPECT_EQ(at(c, lb::kChOffsetRow, 10, 43), 0.6f);
  EXPECT_EQ(at(c, lb::kChOffsetCol, 10, 43), 0.4f);
  EXPECT_EQ(at(c, lb::kChHeadingSin, 10, 43), -0.8f);
  EXPECT_EQ(at(b, lb::kChOffsetRow, 53, 43), -0.6f);
  EXPECT_EQ(at(b, lb::kChOffsetCol, 53, 43), 0.4f);
  EXPECT_EQ(at(b, lb::kChHeadingSin, 53, 43), 0.8f);  // theta + pi: sin 2 theta unchanged
  EXPECT_EQ(at(b, lb::kChObjectness, 10, 20), 0.0f);
}

// The four mirrors form a group, so the 4-pass average of a mirrored grid is the mirrored
// average of the grid, for any network (here random weights); one pass is plain forward().
TEST(FcnnMirror, FourPassAverageIsExactlyMirrorEquivariant) {
  const lb::FcnnArchitecture arch = lb::fcnn_architecture(lb::FcnnVariant::kCompact, 6);
  lb::FcnnNet net =
      lb::FcnnNet::build(arch, lb::random_fcnn_weights(arch, 3), lb::FcnnBackend::kOpenCvCpu);
  const lb::FcnnFeatures f = random_features(2);
  EXPECT_EQ(lb::forward_mirror_averaged(net, f, 1).data, net.forward(f).data);
  const lb::FcnnRawOutput avg = lb::forward_mirror_averaged(net, f, 4);
  const lb::FcnnRawOutput avg_of_mirror = lb::unmirror_output(
      lb::forward_mirror_averaged(net, lb::mirror_features(f, false, true), 4), false, true);
  ASSERT_EQ(avg.data.size(), avg_of_mirror.data.size());
  float max_diff = 0, max_abs = 0;
  for (std::size_t i = 0; i < avg.data.size(); ++i) {
    max_diff = std::max(max_diff, std::abs(avg.data[i] - avg_of_mirror.data[i]));
    max_abs = std::max(max_abs, std::abs(avg.data[i]));
  }
  EXPECT_LT(max_diff, 1e-4f * std::max(1.0f, max_abs));
  // ... which a single pass is not: the strided layers do not commute with a mirror.
  const lb::FcnnRawOutput one = net.forward(f);
  const lb::FcnnRawOutput one_of_mirror =
      lb::unmirror_output(net.forward(lb::mirror_features(f, false, true)), false, true);
  float single_diff = 0;
  for (std::size_t i = 0; i < one.data.size(); ++i)
    single_diff = std::max(single_diff, std::abs(one.data[i] - one_of_mirror.data[i]));
  EXPECT_GT(single_diff, 10 * max_diff + 1e-6f);
  EXPECT_THROW(lb::forward_mirror_averaged(net, f, 3), std::invalid_argument);
}

TEST(FcnnMirror, ParameterAcceptsOneTwoFourAndOnlySixChannels) {
  EXPECT_EQ(lb::parse_fcnn_params({{"model", "m.onnx"}}).mirror_passes, 1);
  EXPECT_EQ(lb::parse_fcnn_params({{"model", "m.onnx"}, {"mirror_passes", "4"}}).mirror_passes, 4);
  EXPECT_THROW(lb::parse_fcnn_params({{"model", "m.onnx"}, {"mirror_passes", "3"}}),
               std::invalid_argument);
  EXPECT_THROW(lb::parse_fcnn_params({{"model", "m.onnx"}, {"mirror_passes", "0"}}),
               std::invalid_argument);
  try {
    lb::parse_fcnn_params({{"model", "m.onnx"}, {"mirror_passes", "2"}, {"channels", "8"}});
    FAIL() << "8 channels with mirrors accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("mirror_passes"), std::string::npos) << e.what();
  }
}
