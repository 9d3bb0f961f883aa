// The FCNN's oneDNN backend (detectors/src/fcnn/onednn_adapter.cpp) against OpenCV DNN on the
// same network and features: random weights of both widths, the shipped compact model, sizes
// changing between frames, empty frames; bf16 against fp32; the `backend` and `precision`
// parameters.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <lb/core/error.hpp>
#include <lb/detectors/fcnn_detector.hpp>
#include <lb/detectors/fcnn_features.hpp>
#include <lb/detectors/fcnn_model.hpp>
#include <random>

namespace fs = std::filesystem;

namespace {

std::vector<lb::LidarPoint> random_points(std::size_t n, double range_m, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> xy(static_cast<float>(-range_m),
                                           static_cast<float>(range_m));
  std::uniform_real_distribution<float> z(-2.0f, 1.0f), in(0.0f, 255.0f);
  std::vector<lb::LidarPoint> pts(n);
  for (lb::LidarPoint& p : pts) p.x = xy(rng), p.y = xy(rng), p.z = z(rng), p.intensity = in(rng);
  return pts;
}

lb::FcnnFeatures features(int cells, double range_m, std::size_t points, std::uint64_t seed) {
  lb::FcnnGridConfig g;
  g.cells = cells;
  g.range_m = range_m;
  return lb::fcnn_features(random_points(points, range_m, seed), g);
}

// Largest |a - b| relative to the output's scale (its largest |a|, at least 1).
double rel_diff(const lb::FcnnRawOutput& a, const lb::FcnnRawOutput& b) {
  EXPECT_EQ(a.rows, b.rows);
  EXPECT_EQ(a.cols, b.cols);
  EXPECT_EQ(a.data.size(), b.data.size());
  if (a.data.size() != b.data.size()) return 1e30;
  double scale = 1.0, d = 0.0;
  for (std::size_t i = 0; i < a.data.size(); ++i) {
    scale = std::max(scale, std::abs(static_cast<double>(a.data[i])));
    d = std::max(d, std::abs(static_cast<double>(a.data[i]) - b.data[i]));
  }
  return d / scale;
}

lb::FcnnNet build(const lb::FcnnArchitecture& arch, const lb::FcnnWeights& w,
                  lb::FcnnBackend backend, lb::FcnnPrecision precision = lb::FcnnPrecision::kFp32) {
  return lb::FcnnNet::build(arch, w, backend, precision);
}

TEST(FcnnOneDnn, MatchesOpenCvOnRandomWeights) {
  for (const lb::FcnnVariant v : {lb::FcnnVariant::kCompact, lb::FcnnVariant::kFull}) {
    const lb::FcnnArchitecture arch = lb::fcnn_architecture(v, 6);
    const lb::FcnnWeights w = lb::random_fcnn_weights(arch, 11);
    lb::FcnnNet cv = build(arch, w, lb::FcnnBackend::kOpenCvCpu);
    lb::FcnnNet dnnl = build(arch, w, lb::FcnnBackend::kOneDnn);
    const lb::FcnnFeatures f = features(96, 9.6, 600, 5);
    const lb::FcnnRawOutput a = cv.forward(f), b = dnnl.forward(f);
    ASSERT_EQ(b.rows, 96);
    ASSERT_EQ(b.data.size(), 12u * 96 * 96);
    EXPECT_LT(rel_diff(a, b), 1e-5) << lb::to_string(v);
  }
}

TEST(FcnnOneDnn, SizeChangesRebuildAndReuseGivesTheSameOutput) {
  const lb::FcnnArchitecture arch = lb::fcnn_architecture(lb::FcnnVariant::kCompact, 8);
  const lb::FcnnWeights w = lb::random_fcnn_weights(arch, 3);
  lb::FcnnNet cv = build(arch, w, lb::FcnnBackend::kOpenCvCpu);
  lb::FcnnNet dnnl = build(arch, w, lb::FcnnBackend::kOneDnn);
  lb::FcnnGridConfig g;
  g.cells = 64;
  g.range_m = 6.4;
  g.channels = 8;
  const lb::FcnnFeatures f64 = lb::fcnn_features(random_points(300, 6.4, 1), g);
  g.cells = 128;
  const lb::FcnnFeatures f128 = lb::fcnn_features(random_points(300, 6.4, 2), g);
  lb::FcnnRawOutput out;  // one buffer through every size, as the detector keeps it
  dnnl.forward(f64, out);
  const std::vector<float> first = out.data;
  dnnl.forward(f128, out);
  EXPECT_EQ(out.rows, 128);
  EXPECT_LT(rel_diff(cv.forward(f128), out), 1e-5);
  dnnl.forward(f64, out);
  EXPECT_EQ(out.data, first);  // the same plan again: bit-identical
}

// Runs give byte-identical outputs whatever the thread count (docs/reliability.md,
// "Determinism across threads"), at the paper's 672 cells.
TEST(FcnnOneDnn, ThreadCountDoesNotChangeTheOutput) {
  const lb::FcnnArchitecture arch = lb::fcnn_architecture(lb::FcnnVariant::kCompact, 6);
  lb::FcnnNet dnnl = build(arch, lb::random_fcnn_weights(arch, 4), lb::FcnnBackend::kOneDnn);
  const lb::FcnnFeatures f = features(672, 70.0, 29000, 23);
  lb::set_fcnn_threads(1);
  const lb::FcnnRawOutput one = dnnl.forward(f);
  lb::set_fcnn_threads(2);
  const lb::FcnnRawOutput two = dnnl.forward(f);
  EXPECT_EQ(one.data, two.data);
}

TEST(FcnnOneDnn, EmptyFrameMatchesOpenCv) {
  const lb::FcnnArchitecture arch = lb::fcnn_architecture(lb::FcnnVariant::kCompact, 6);
  const lb::FcnnWeights w = lb::random_fcnn_weights(arch, 8);
  lb::FcnnGridConfig g;
  g.cells = 64;
  const lb::FcnnFeatures f = lb::fcnn_features({}, g);  // all-zero features: biases only
  const lb::FcnnRawOutput a = build(arch, w, lb::FcnnBackend::kOpenCvCpu).forward(f);
  const lb::FcnnRawOutput b = build(arch, w, lb::FcnnBackend::kOneDnn).forward(f);
  EXPECT_LT(rel_diff(a, b), 1e-5);
}

TEST(FcnnOneDnn, WrongInputFailsClearly) {
  const lb::FcnnArchitecture arch = lb::fcnn_architecture(lb::FcnnVariant::kCompact, 6);
  lb::FcnnNet dnnl = build(arch, lb::random_fcnn_weights(arch, 1), lb::FcnnBackend::kOneDnn);
  lb::FcnnGridConfig g;
  g.cells = 64;
  g.channels = 8;
  EXPECT_THROW(dnnl.forward(lb::fcnn_features({}, g)), lb::RuntimeError);  // 8 channels, not 6
}

TEST(FcnnOneDnn, MatchesOpenCvOnTheShippedCompactModel) {
  const fs::path model = fs::path(LB_SOURCE_DIR) / "models" / "fcnn_compact.onnx";
  ASSERT_TRUE(fs::exists(model)) << model;
  lb::FcnnNet cv = lb::FcnnNet::load(model.string(), "", lb::FcnnBackend::kOpenCvCpu);
  lb::FcnnNet dnnl = lb::FcnnNet::load(model.string(), "", lb::FcnnBackend::kOneDnn);
  // The model's own grid (256 cells over +-40 m), a VLP-16 frame's worth of points.
  const lb::FcnnFeatures f = features(256, 40.0, 20000, 17);
  const lb::FcnnRawOutput a = cv.forward(f), b = dnnl.forward(f);
  EXPECT_LT(rel_diff(a, b), 1e-5);
  // The decoded maps differ as little: the same cells are object cells.
  const lb::FcnnMaps ma = lb::decode_fcnn_output(a, f), mb = lb::decode_fcnn_output(b, f);
  int differ = 0;
  for (int r = 0; r < 256; ++r)
    for (int c = 0; c < 256; ++c)
      differ +=
          (ma.at(lb::kChObjectness, r, c) >= 0.5f) != (mb.at(lb::kChObjectness, r, c) >= 0.5f);
  EXPECT_EQ(differ, 0);
}

TEST(FcnnOneDnn, FileThatIsNotTheProjectsNetworkFails) {
  // An ONNX file of another network: the compact layers without the last deconvolution.
  lb::FcnnArchitecture arch = lb::fcnn_architecture(lb::FcnnVariant::kCompact, 6);
  const lb::FcnnWeights w = lb::random_fcnn_weights(arch, 2);
  arch.layers.pop_back();  // ends at deconv1_1
  arch.output_name = arch.layers.back().name;
  const fs::path dir = fs::temp_directory_path() / "lb_fcnn_onednn_test";
  fs::create_directories(dir);
  lb::write_fcnn_onnx(dir / "short.onnx", arch, w);
  try {
    lb::FcnnNet::load((dir / "short.onnx").string(), "", lb::FcnnBackend::kOneDnn);
    ADD_FAILURE() << "loaded a network that is not the project's";
  } catch (const lb::RuntimeError& e) {
    EXPECT_NE(std::string(e.what()).find("is not the project's FCNN"), std::string::npos)
        << e.what();
  }
  fs::remove_all(dir);
}

TEST(FcnnOneDnn, Bf16StaysCloseToFp32) {
  if (!lb::fcnn_precision_available(lb::FcnnPrecision::kBf16))
    GTEST_SKIP() << "this CPU has no AVX512_BF16";
  const fs::path model = fs::path(LB_SOURCE_DIR) / "models" / "fcnn_compact.onnx";
  lb::FcnnNet fp32 = lb::FcnnNet::load(model.string(), "", lb::FcnnBackend::kOneDnn);
  lb::FcnnNet bf16 =
      lb::FcnnNet::load(model.string(), "", lb::FcnnBackend::kOneDnn, lb::FcnnPrecision::kBf16);
  const lb::FcnnFeatures f = features(256, 40.0, 20000, 17);
  const double d = rel_diff(fp32.forward(f), bf16.forward(f));
  // bf16 keeps 8 bits of mantissa (relative step 2^-8 = 0.4 %) over 25 layers.
  EXPECT_GT(d, 0.0);  // it really ran in reduced precision
  EXPECT_LT(d, 0.05);
}

TEST(FcnnOneDnn, Bf16NeedsTheOneDnnBackend) {
  const lb::FcnnArchitecture arch = lb::fcnn_architecture(lb::FcnnVariant::kCompact, 6);
  EXPECT_THROW(build(arch, lb::random_fcnn_weights(arch, 1), lb::FcnnBackend::kOpenCvCpu,
                     lb::FcnnPrecision::kBf16),
               lb::RuntimeError);
}

TEST(FcnnOneDnn, BackendAndPrecisionParameters) {
  const std::string model = std::string(LB_SOURCE_DIR) + "/models/fcnn_compact.onnx";
  EXPECT_EQ(lb::parse_fcnn_params({{"model", model}}).backend, lb::FcnnBackend::kOneDnn);
  EXPECT_EQ(lb::parse_fcnn_params({{"model", model}, {"backend", "opencv"}}).backend,
            lb::FcnnBackend::kOpenCvCpu);
  EXPECT_EQ(lb::parse_fcnn_params({{"model", model}, {"precision", "bf16"}}).precision,
            lb::FcnnPrecision::kBf16);
  const auto message = [&](const lb::DetectorParams& p) {
    try {
      lb::parse_fcnn_params(p);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message({{"model", model}, {"backend", "mkl"}}),
            "backend: 'mkl' is not onednn, opencv or cuda");
  EXPECT_EQ(message({{"model", model}, {"precision", "fp16"}}),
            "precision: 'fp16' is not fp32, bf16 or auto");
  EXPECT_EQ(message({{"model", model}, {"backend", "opencv"}, {"precision", "bf16"}}),
            "precision: 'bf16' needs backend: onednn");
  EXPECT_EQ(lb::parse_fcnn_params({{"model", model}, {"precision", "auto"}}).precision,
            lb::FcnnPrecision::kAuto);
  // auto is no error on OpenCV: it falls back to fp32 there.
  EXPECT_EQ(message({{"model", model}, {"backend", "opencv"}, {"precision", "auto"}}), "no error");
}

TEST(FcnnOneDnn, AutoPrecisionIsTheMachinesBf16OrFp32) {
  const bool bf16 = lb::fcnn_precision_available(lb::FcnnPrecision::kBf16);
  EXPECT_TRUE(lb::fcnn_precision_available(lb::FcnnPrecision::kAuto));
  EXPECT_EQ(lb::resolve_fcnn_precision(lb::FcnnPrecision::kAuto, lb::FcnnBackend::kOneDnn),
            bf16 ? lb::FcnnPrecision::kBf16 : lb::FcnnPrecision::kFp32);
  EXPECT_EQ(lb::resolve_fcnn_precision(lb::FcnnPrecision::kAuto, lb::FcnnBackend::kOpenCvCpu),
            lb::FcnnPrecision::kFp32);
  for (const lb::FcnnBackend b : {lb::FcnnBackend::kOneDnn, lb::FcnnBackend::kOpenCvCpu})
    EXPECT_EQ(lb::resolve_fcnn_precision(lb::FcnnPrecision::kFp32, b), lb::FcnnPrecision::kFp32);
  EXPECT_EQ(lb::resolve_fcnn_precision(lb::FcnnPrecision::kBf16, lb::FcnnBackend::kOneDnn),
            lb::FcnnPrecision::kBf16);
  EXPECT_STREQ(lb::to_string(lb::FcnnPrecision::kAuto), "auto");
}

// auto gives exactly the outputs of the precision it resolves to, frame after frame: a run on one
// machine is reproducible bit for bit.
TEST(FcnnOneDnn, AutoPrecisionIsDeterministic) {
  const lb::FcnnArchitecture arch = lb::fcnn_architecture(lb::FcnnVariant::kCompact, 6);
  const lb::FcnnWeights w = lb::random_fcnn_weights(arch, 5);
  const lb::FcnnPrecision resolved =
      lb::resolve_fcnn_precision(lb::FcnnPrecision::kAuto, lb::FcnnBackend::kOneDnn);
  lb::FcnnNet autonet = build(arch, w, lb::FcnnBackend::kOneDnn, lb::FcnnPrecision::kAuto);
  lb::FcnnNet fixed = build(arch, w, lb::FcnnBackend::kOneDnn, resolved);
  const lb::FcnnFeatures f = features(128, 30.0, 8000, 23);
  const lb::FcnnRawOutput first = autonet.forward(f);
  EXPECT_EQ(first.data, fixed.forward(f).data);
  EXPECT_EQ(first.data, autonet.forward(f).data);  // the same net again
  // The detector reports what ran.
  lb::FcnnConfig c;
  c.variant = lb::FcnnVariant::kCompact;
  c.precision = lb::FcnnPrecision::kAuto;
  c.grid.cells = 128;
  c.grid.range_m = 30.0;
  c.grid.channels = 6;
  const lb::FcnnDetector det(c, build(arch, w, lb::FcnnBackend::kOneDnn, c.precision));
  EXPECT_EQ(det.config().precision, resolved);
}

}  // namespace
