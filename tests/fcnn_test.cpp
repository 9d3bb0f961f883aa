// FCNN detector: feature channels, grid mapping, the network's shapes and model files.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <lb/core/error.hpp>
#include <lb/detectors/detector.hpp>
#include <lb/detectors/fcnn_cluster.hpp>
#include <lb/detectors/fcnn_detector.hpp>
#include <lb/detectors/fcnn_features.hpp>
#include <lb/detectors/fcnn_model.hpp>
#include <random>

namespace fs = std::filesystem;

namespace {

// 64 cells over +-6.4 m: 0.2 m cells, so cell centres are exact decimal positions.
lb::FcnnGridConfig small_grid(int channels = 6) {
  lb::FcnnGridConfig g;
  g.cells = 64;
  g.range_m = 6.4;
  g.channels = channels;
  return g;
}

lb::LidarPoint pt(float x, float y, float z, float intensity = 0) {
  lb::LidarPoint p;
  p.x = x;
  p.y = y;
  p.z = z;
  p.intensity = intensity;
  return p;
}

// The centre of cell (row, col) of small_grid().
lb::LidarPoint at_cell(int row, int col, float z, float intensity = 0) {
  return pt(static_cast<float>(6.4 - (row + 0.5) * 0.2),
            static_cast<float>(6.4 - (col + 0.5) * 0.2), z, intensity);
}

std::vector<lb::LidarPoint> random_points(std::size_t n, double range_m, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> xy(static_cast<float>(-range_m),
                                           static_cast<float>(range_m));
  std::uniform_real_distribution<float> z(-2.0f, 1.0f), in(0.0f, 255.0f);
  std::vector<lb::LidarPoint> pts;
  for (std::size_t i = 0; i < n; ++i) pts.push_back(pt(xy(rng), xy(rng), z(rng), in(rng)));
  return pts;
}

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("lb_fcnn_test_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

float max_abs_diff(const std::vector<float>& a, const std::vector<float>& b) {
  EXPECT_EQ(a.size(), b.size());
  float m = 0;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) m = std::max(m, std::abs(a[i] - b[i]));
  return m;
}

}  // namespace

TEST(FcnnFeatures, DefaultsAreApolloVelodyne16) {
  const lb::FcnnGridConfig g;
  EXPECT_EQ(g.cells, 672);
  EXPECT_DOUBLE_EQ(g.range_m, 70.0);
  EXPECT_NEAR(g.cell_m(), 0.2083, 1e-4);
  EXPECT_EQ(g.channels, 6);
  EXPECT_DOUBLE_EQ(g.min_z_m, -5.0);
  EXPECT_DOUBLE_EQ(g.max_z_m, 5.0);
}

TEST(FcnnFeatures, OnePoint) {
  const lb::FcnnFeatures f = lb::fcnn_features({at_cell(10, 20, 0.75f, 51.0f)}, small_grid());
  ASSERT_EQ(f.channels, 6);
  ASSERT_EQ(f.rows, 64);
  ASSERT_EQ(f.point_cell.size(), 1u);
  EXPECT_EQ(f.point_cell[0], 10 * 64 + 20);
  EXPECT_FLOAT_EQ(f.at(lb::kF6MaxHeight, 10, 20), 0.75f);
  EXPECT_FLOAT_EQ(f.at(lb::kF6MeanHeight, 10, 20), 0.75f);
  EXPECT_FLOAT_EQ(f.at(lb::kF6LogCount, 10, 20), static_cast<float>(std::log(2.0)));
  EXPECT_FLOAT_EQ(f.at(lb::kF6TopIntensity, 10, 20), 0.2f);
  EXPECT_FLOAT_EQ(f.at(lb::kF6MeanIntensity, 10, 20), 0.2f);
  EXPECT_FLOAT_EQ(f.at(lb::kF6NonEmpty, 10, 20), 1.0f);
  EXPECT_EQ(f.cell_point_count[10 * 64 + 20], 1);
}

TEST(FcnnFeatures, TwoPointsAtDifferentHeights) {
  // The lower point comes second: the top intensity must still be the higher point's.
  const lb::FcnnFeatures f =
      lb::fcnn_features({at_cell(3, 4, 1.5f, 204.0f), at_cell(3, 4, -0.5f, 51.0f)}, small_grid());
  EXPECT_FLOAT_EQ(f.at(lb::kF6MaxHeight, 3, 4), 1.5f);
  EXPECT_FLOAT_EQ(f.at(lb::kF6MeanHeight, 3, 4), 0.5f);
  EXPECT_FLOAT_EQ(f.at(lb::kF6LogCount, 3, 4), static_cast<float>(std::log(3.0)));
  EXPECT_FLOAT_EQ(f.at(lb::kF6TopIntensity, 3, 4), 0.8f);
  EXPECT_FLOAT_EQ(f.at(lb::kF6MeanIntensity, 3, 4), 0.5f);
  EXPECT_FLOAT_EQ(f.at(lb::kF6NonEmpty, 3, 4), 1.0f);
}

TEST(FcnnFeatures, NegativeOnlyHeightsAndEmptyCells) {
  // Max height starts from the first point, not from 0, so an all-negative cell keeps its max.
  const lb::FcnnFeatures f =
      lb::fcnn_features({at_cell(5, 5, -1.25f), at_cell(5, 5, -2.0f)}, small_grid());
  EXPECT_FLOAT_EQ(f.at(lb::kF6MaxHeight, 5, 5), -1.25f);
  for (int c = 0; c < 6; ++c) {
    EXPECT_EQ(f.at(c, 5, 6), 0.0f) << "channel " << c;
    EXPECT_EQ(f.at(c, 0, 0), 0.0f) << "channel " << c;
  }
  const lb::FcnnFeatures empty = lb::fcnn_features({}, small_grid());
  EXPECT_EQ(empty.data.size(), 6u * 64 * 64);
  for (const float v : empty.data) ASSERT_EQ(v, 0.0f);
}

TEST(FcnnFeatures, OutOfRangePointsAreDropped) {
  const std::vector<lb::LidarPoint> pts = {
      pt(0.1f, 0.1f, 5.5f),  pt(0.1f, 0.1f, -5.01f),  // z outside [-5, 5]
      pt(6.5f, 0.0f, 0.0f),  pt(0.0f, -6.41f, 0.0f),  // outside the grid
      pt(0.1f, 0.1f, -5.0f), pt(0.1f, 0.1f, 5.0f),    // on the z limits: kept
  };
  const lb::FcnnFeatures f = lb::fcnn_features(pts, small_grid());
  for (int i = 0; i < 4; ++i) EXPECT_EQ(f.point_cell[i], -1) << i;
  EXPECT_EQ(f.point_cell[4], 31 * 64 + 31);
  EXPECT_EQ(f.point_cell[5], 31 * 64 + 31);
  EXPECT_FLOAT_EQ(f.at(lb::kF6LogCount, 31, 31), static_cast<float>(std::log(3.0)));
  EXPECT_FLOAT_EQ(f.at(lb::kF6MeanHeight, 31, 31), 0.0f);
}

TEST(FcnnFeatures, RowColumnAtTheCorners) {
  const lb::FcnnGridConfig g = small_grid();
  const auto check = [&](double x, double y, int row, int col) {
    const auto c = lb::fcnn_cell_of(x, y, g);
    ASSERT_TRUE(c.has_value()) << x << "," << y;
    EXPECT_EQ(c->row, row) << x << "," << y;
    EXPECT_EQ(c->col, col) << x << "," << y;
  };
  check(6.4, 6.4, 0, 0);  // x = R, y = R: the first row and column (floor(0))
  check(6.39, 6.39, 0, 0);
  check(-6.39, -6.39, 63, 63);
  check(6.39, -6.39, 0, 63);
  check(-6.39, 6.39, 63, 0);
  check(0.01, 0.01, 31, 31);  // just ahead-left of the sensor
  check(-0.01, -0.01, 32, 32);
  EXPECT_FALSE(lb::fcnn_cell_of(-6.4, 0.0, g));  // x = -R maps to row W: outside
  EXPECT_FALSE(lb::fcnn_cell_of(0.0, -6.4, g));
  EXPECT_FALSE(lb::fcnn_cell_of(6.41, 0.0, g));
  const Eigen::Vector2d c00 = lb::fcnn_cell_centre(0, 0, g);
  EXPECT_NEAR(c00.x(), 6.3, 1e-12);
  EXPECT_NEAR(c00.y(), 6.3, 1e-12);
  // Apollo's full grid: 672 cells over +-70 m.
  const auto far = lb::fcnn_cell_of(-69.99, 69.99, lb::FcnnGridConfig{});
  ASSERT_TRUE(far);
  EXPECT_EQ(far->row, 671);
  EXPECT_EQ(far->col, 0);
}

TEST(FcnnFeatures, EightChannelLayoutAddsDirectionAndDistance) {
  const lb::FcnnFeatures f = lb::fcnn_features({at_cell(0, 63, 1.0f, 255.0f)}, small_grid(8));
  ASSERT_EQ(f.channels, 8);
  // Cell (0, 63): centre x = 6.3, y = -6.3.
  EXPECT_NEAR(f.at(lb::kF8Direction, 0, 63), std::atan2(-6.3, 6.3) / (2 * M_PI), 1e-6);
  EXPECT_NEAR(f.at(lb::kF8Distance, 0, 63), std::hypot(6.3, 6.3) / 60.0 - 0.5, 1e-6);
  // Constant channels are filled in empty cells too.
  EXPECT_NEAR(f.at(lb::kF8Distance, 31, 31), std::hypot(0.1, 0.1) / 60.0 - 0.5, 1e-6);
  EXPECT_FLOAT_EQ(f.at(lb::kF8TopIntensity, 0, 63), 1.0f);
  EXPECT_FLOAT_EQ(f.at(lb::kF8NonEmpty, 0, 63), 1.0f);
  EXPECT_FLOAT_EQ(f.at(lb::kF8NonEmpty, 31, 31), 0.0f);
}

TEST(FcnnFeatures, BadGridIsRejected) {
  lb::FcnnGridConfig g = small_grid();
  g.cells = 100;
  EXPECT_THROW(lb::fcnn_features({}, g), std::invalid_argument);
  g = small_grid(7);
  EXPECT_THROW(lb::fcnn_features({}, g), std::invalid_argument);
}

TEST(FcnnNetwork, ArchitectureHasApollosSize) {
  const lb::FcnnArchitecture full = lb::fcnn_architecture(lb::FcnnVariant::kFull, 6);
  // Sum over the 25 conv/deconv layers of in * out * k * k + out.
  EXPECT_EQ(lb::fcnn_parameter_count(full), 2973996u);
  EXPECT_EQ(full.layers.size(), 29u);  // 25 conv/deconv + 4 concat
  EXPECT_EQ(full.layers.back().name, "deconv0");
  EXPECT_EQ(full.layers.back().out_channels, 12);
  EXPECT_FALSE(full.layers.back().relu);
  const std::size_t compact =
      lb::fcnn_parameter_count(lb::fcnn_architecture(lb::FcnnVariant::kCompact, 6));
  EXPECT_GT(compact, 700000u);
  EXPECT_LT(compact, 800000u);
}

TEST(FcnnNetwork, OutputShapeAndEmptyCellMask) {
  const lb::FcnnArchitecture arch = lb::fcnn_architecture(lb::FcnnVariant::kFull, 6);
  lb::FcnnNet net =
      lb::FcnnNet::build(arch, lb::random_fcnn_weights(arch, 7), lb::FcnnBackend::kOpenCvCpu);
  const lb::FcnnFeatures f = lb::fcnn_features(random_points(300, 6.4, 1), small_grid());
  const lb::FcnnRawOutput raw = net.forward(f);
  EXPECT_EQ(raw.rows, 64);
  EXPECT_EQ(raw.cols, 64);
  ASSERT_EQ(raw.data.size(), 12u * 64 * 64);
  const lb::FcnnMaps maps = lb::decode_fcnn_output(raw, f);
  int empty = 0, full = 0;
  for (int r = 0; r < 64; ++r) {
    for (int c = 0; c < 64; ++c) {
      const float obj = maps.at(lb::kChObjectness, r, c);
      if (f.cell_point_count[r * 64 + c] == 0) {
        ASSERT_EQ(obj, 0.0f) << r << "," << c;
        ++empty;
      } else {
        ASSERT_GT(obj, 0.0f);
        ASSERT_LT(obj, 1.0f);
        ++full;
      }
      for (int k = lb::kChConfidence; k < lb::kChClass + lb::kFcnnClasses; ++k) {
        ASSERT_GT(maps.at(k, r, c), 0.0f);
        ASSERT_LT(maps.at(k, r, c), 1.0f);
      }
    }
  }
  EXPECT_GT(empty, 0);
  EXPECT_GT(full, 0);
}

// Decoding only the non-empty cells' confidence and classes (the detector's default) changes no
// value Cluster2D reads: the same maps where it reads them, the same clusters, bit for bit.
TEST(FcnnNetwork, DecodingNonEmptyCellsOnlyGivesTheSameClusters) {
  const lb::FcnnArchitecture arch = lb::fcnn_architecture(lb::FcnnVariant::kCompact, 6);
  lb::FcnnNet net =
      lb::FcnnNet::build(arch, lb::random_fcnn_weights(arch, 9), lb::FcnnBackend::kOpenCvCpu);
  const lb::FcnnFeatures f = lb::fcnn_features(random_points(300, 6.4, 4), small_grid());
  lb::FcnnRawOutput raw = net.forward(f);
  const std::size_t plane = 64 * 64;
  int empty_cell = -1;
  for (int i = 0; i < 64 * 64 && empty_cell < 0; ++i)
    if (f.cell_point_count[i] == 0) empty_cell = i;
  ASSERT_GE(empty_cell, 0);
  raw.data[lb::kChObjectness * plane + empty_cell] = std::nanf("");  // NaN stays NaN
  lb::FcnnMaps all, some;
  lb::decode_fcnn_output(raw, f, all, lb::FcnnDecodeCells::kAll);
  lb::decode_fcnn_output(raw, f, some, lb::FcnnDecodeCells::kNonEmpty);
  EXPECT_EQ(all.data.size(), some.data.size());
  EXPECT_TRUE(std::isnan(some.data[lb::kChObjectness * plane + empty_cell]));
  int differ = 0;
  for (int ch = 0; ch < lb::kFcnnOutputChannels; ++ch)
    for (std::size_t i = 0; i < plane; ++i) {
      const float a = all.data[ch * plane + i], b = some.data[ch * plane + i];
      const bool sigmoid_ch = ch >= lb::kChConfidence && ch < lb::kChClass + lb::kFcnnClasses;
      if (sigmoid_ch && f.cell_point_count[i] == 0) {
        EXPECT_EQ(b, 0.0f);
        differ += a != b;
      } else if (!(std::isnan(a) && std::isnan(b))) {
        ASSERT_EQ(std::memcmp(&a, &b, sizeof a), 0) << ch << " " << i;
      }
    }
  EXPECT_GT(differ, 0);  // the empty cells really were skipped
  lb::Cluster2DConfig cfg;
  cfg.objectness_thresh = 0.3;
  cfg.min_points = 1;
  const std::vector<lb::LidarPoint> pts = random_points(300, 6.4, 4);
  const auto a = lb::cluster2d(all, f.point_cell, pts, 5.0, cfg);
  const auto b = lb::cluster2d(some, f.point_cell, pts, 5.0, cfg);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_GT(a.size(), 0u);
  for (std::size_t k = 0; k < a.size(); ++k) {
    EXPECT_EQ(a[k].cells, b[k].cells);
    EXPECT_EQ(a[k].point_indices, b[k].point_indices);
    EXPECT_EQ(a[k].score, b[k].score);
    EXPECT_EQ(a[k].class_probs, b[k].class_probs);
    EXPECT_EQ(a[k].yaw_rad, b[k].yaw_rad);
  }
  // Cluster2D reads empty cells only when it may take them as objects.
  EXPECT_EQ(lb::fcnn_decode_cells(cfg), lb::FcnnDecodeCells::kNonEmpty);
  cfg.use_all_grids = true;
  EXPECT_EQ(lb::fcnn_decode_cells(cfg), lb::FcnnDecodeCells::kNonEmpty);
  cfg.objectness_thresh = 0.0;
  EXPECT_EQ(lb::fcnn_decode_cells(cfg), lb::FcnnDecodeCells::kAll);
  // An empty frame: nothing decoded to a probability but the (zero) objectness.
  const lb::FcnnFeatures none = lb::fcnn_features({}, small_grid());
  lb::decode_fcnn_output(net.forward(none), none, some, lb::FcnnDecodeCells::kNonEmpty);
  for (const int ch : {0, 3, 4, 5, 6, 7, 8})
    EXPECT_EQ(
        std::count(some.data.begin() + ch * plane, some.data.begin() + (ch + 1) * plane, 0.0f),
        static_cast<long>(plane))
        << ch;
}

TEST(FcnnModelFile, OnnxRoundTripMatchesInMemoryNet) {
  const fs::path dir = temp_dir("onnx");
  for (const lb::FcnnVariant v : {lb::FcnnVariant::kFull, lb::FcnnVariant::kCompact}) {
    const lb::FcnnArchitecture arch = lb::fcnn_architecture(v, 6);
    const lb::FcnnWeights w = lb::random_fcnn_weights(arch, 42);
    const fs::path file = dir / (std::string(lb::to_string(v)) + ".onnx");
    lb::write_fcnn_onnx(file, arch, w);
    lb::FcnnNet from_file = lb::FcnnNet::load(file.string(), "", lb::FcnnBackend::kOpenCvCpu);
    lb::FcnnNet in_memory = lb::FcnnNet::build(arch, w, lb::FcnnBackend::kOpenCvCpu);
    const lb::FcnnFeatures f = lb::fcnn_features(random_points(400, 6.4, 3), small_grid());
    const lb::FcnnRawOutput a = from_file.forward(f), b = in_memory.forward(f);
    EXPECT_LT(max_abs_diff(a.data, b.data), 1e-4f) << lb::to_string(v);
    // The spatial size is symbolic in the file: the same model runs a 96-cell grid.
    lb::FcnnGridConfig g96 = small_grid();
    g96.cells = 96;
    const lb::FcnnFeatures f96 = lb::fcnn_features(random_points(400, 6.4, 4), g96);
    const lb::FcnnRawOutput a96 = from_file.forward(f96), b96 = in_memory.forward(f96);
    EXPECT_EQ(a96.rows, 96);
    EXPECT_LT(max_abs_diff(a96.data, b96.data), 1e-4f) << lb::to_string(v);
  }
  fs::remove_all(dir);
}

TEST(FcnnModelFile, CaffeRoundTripMatchesInMemoryNet) {
  const fs::path dir = temp_dir("caffe");
  const lb::FcnnArchitecture arch = lb::fcnn_architecture(lb::FcnnVariant::kCompact, 6);
  const lb::FcnnWeights w = lb::random_fcnn_weights(arch, 5);
  lb::write_fcnn_caffe(dir / "net.prototxt", dir / "net.caffemodel", arch, w, 64);
  lb::FcnnNet from_file =
      lb::FcnnNet::load((dir / "net.prototxt").string(), "", lb::FcnnBackend::kOpenCvCpu);
  lb::FcnnNet in_memory = lb::FcnnNet::build(arch, w, lb::FcnnBackend::kOpenCvCpu);
  const lb::FcnnFeatures f = lb::fcnn_features(random_points(400, 6.4, 9), small_grid());
  EXPECT_LT(max_abs_diff(from_file.forward(f).data, in_memory.forward(f).data), 1e-4f);
  fs::remove_all(dir);
}

TEST(FcnnModelFile, MissingOrBadFilesFailClearly) {
  EXPECT_THROW(lb::FcnnNet::load("", "", lb::FcnnBackend::kOpenCvCpu), std::invalid_argument);
  EXPECT_THROW(lb::FcnnNet::load("/nonexistent/x.onnx", "", lb::FcnnBackend::kOpenCvCpu),
               std::invalid_argument);
  const fs::path dir = temp_dir("bad");
  const fs::path junk = dir / "junk.onnx";
  { std::ofstream(junk) << "not a model"; }
  EXPECT_THROW(lb::FcnnNet::load(junk.string(), "", lb::FcnnBackend::kOpenCvCpu), lb::RuntimeError);
  fs::remove_all(dir);
}

TEST(FcnnModelFile, CudaBackendFailsClearlyWhereOpenCvLacksIt) {
  if (lb::fcnn_cuda_available()) GTEST_SKIP() << "this OpenCV has CUDA DNN";
  const lb::FcnnArchitecture arch = lb::fcnn_architecture(lb::FcnnVariant::kCompact, 6);
  EXPECT_THROW(lb::FcnnNet::build(arch, lb::random_fcnn_weights(arch, 1), lb::FcnnBackend::kCuda),
               lb::RuntimeError);
}

TEST(FcnnDetector, RegistryRequiresAModel) {
  ASSERT_TRUE(lb::detector_registry().has("fcnn"));
  // The shipped models (models/fcnn_<variant>.onnx) are the defaults; without one: "model: ...".
  for (const std::string variant : {"compact", "full"}) {
    try {
      lb::detector_registry().create("fcnn", {{"variant", variant}});
      if (!fs::exists(fs::path(LB_SOURCE_DIR) / ("models/fcnn_" + variant + ".onnx")))
        ADD_FAILURE() << "created an fcnn detector without a model file";
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()).rfind("model:", 0), 0u) << e.what();
    }
  }
  EXPECT_THROW(lb::parse_fcnn_params({{"model", "m.onnx"}, {"variant", "huge"}}),
               std::invalid_argument);
  EXPECT_THROW(lb::parse_fcnn_params({{"model", "m.onnx"}, {"grid", "100"}}),
               std::invalid_argument);
  EXPECT_THROW(lb::parse_fcnn_params({{"model", "m.onnx"}, {"colour", "red"}}),
               std::invalid_argument);
  EXPECT_THROW(lb::parse_fcnn_params({{"model", "m.onnx"}, {"min_points", "2.5"}}),
               std::invalid_argument);
  const lb::FcnnConfig c = lb::parse_fcnn_params(
      {{"model", "m.onnx"}, {"grid", "512"}, {"box", "heading"}, {"confidence_thresh", "0.3"}});
  EXPECT_EQ(c.grid.cells, 512);
  EXPECT_EQ(c.box, lb::FcnnBoxMode::kHeading);
  EXPECT_DOUBLE_EQ(c.cluster.confidence_thresh, 0.3);
}

// The shipped default models are found from any working directory without $LB_SOURCE_DIR (a
// Slurm task runs in its submit folder: the training-domain study failed there).
TEST(FcnnDetector, DefaultModelsAreFoundFromAnyWorkingDirectory) {
  const fs::path shipped = fs::path(LB_SOURCE_DIR) / "models/fcnn_apollo16.onnx";
  ASSERT_TRUE(fs::exists(shipped)) << shipped;
  const char* env = std::getenv("LB_SOURCE_DIR");
  const std::string saved = env ? env : "";
  const fs::path cwd = fs::current_path();
  unsetenv("LB_SOURCE_DIR");
  fs::current_path(temp_dir("elsewhere"));
  std::string model;
  try {
    model = lb::fcnn_apollo16_params({}).at("model");
  } catch (const std::exception& e) {
    model = e.what();
  }
  fs::current_path(cwd);
  if (env) setenv("LB_SOURCE_DIR", saved.c_str(), 1);
  EXPECT_EQ(fs::path(model), shipped);
}

// Apollo cnnseg's input as the fcnn_apollo cards set it: 672 cells over +-70 m, 6 channels,
// the compact widths, amodal boxes.
static void expect_apollo_input(const lb::FcnnConfig& c) {
  EXPECT_EQ(c.grid.cells, 672);
  EXPECT_DOUBLE_EQ(c.grid.range_m, 70.0);
  EXPECT_EQ(c.grid.channels, 6);
  EXPECT_EQ(c.variant, lb::FcnnVariant::kCompact);
  EXPECT_EQ(c.box, lb::FcnnBoxMode::kAmodal);
}

// fcnn_apollo: the fcnn detector with the fcnn_apollo model card's configuration (docs/models.md)
// as its defaults; given params win, and it reports its own name.
TEST(FcnnDetector, ApolloEntryHasTheModelCardsDefaults) {
  ASSERT_TRUE(lb::detector_registry().has("fcnn_apollo"));
  const lb::DetectorParams p = lb::fcnn_apollo_params({{"model", "a.onnx"}, {"grid", "512"}});
  EXPECT_EQ(p.at("model"), "a.onnx");
  EXPECT_EQ(p.at("grid"), "512");
  const lb::FcnnConfig c = lb::parse_fcnn_params(lb::fcnn_apollo_params({{"model", "a.onnx"}}));
  expect_apollo_input(c);
  EXPECT_DOUBLE_EQ(c.cluster.objectness_thresh, 0.9);  // chosen on val (docs/models.md)
  EXPECT_DOUBLE_EQ(c.cluster.confidence_thresh, 0.1);
  EXPECT_EQ(c.cluster.min_points, 3);
  const fs::path shipped = fs::path(LB_SOURCE_DIR) / "models/fcnn_apollo.onnx";
  if (fs::exists(shipped)) {
    const auto det = lb::detector_registry().create("fcnn_apollo", {{"model", shipped.string()}});
    EXPECT_EQ(det->name(), "fcnn_apollo");
    EXPECT_FALSE(det->carries_state());  // each frame on its own
    EXPECT_EQ(lb::detector_registry().create("fcnn", {{"model", shipped.string()}})->name(),
              "fcnn");
  }
}

// fcnn_apollo16: fcnn_apollo's input configuration with its own model and its own val-chosen
// thresholds (docs/models.md, "fcnn_apollo16"); given params win.
TEST(FcnnDetector, Apollo16EntryHasItsModelCardsDefaults) {
  ASSERT_TRUE(lb::detector_registry().has("fcnn_apollo16"));
  const lb::DetectorParams p =
      lb::fcnn_apollo16_params({{"model", "b.onnx"}, {"objectness_thresh", "0.6"}});
  EXPECT_EQ(p.at("model"), "b.onnx");
  EXPECT_EQ(p.at("objectness_thresh"), "0.6");
  const lb::FcnnConfig c = lb::parse_fcnn_params(lb::fcnn_apollo16_params({{"model", "b.onnx"}}));
  expect_apollo_input(c);
  EXPECT_DOUBLE_EQ(c.cluster.objectness_thresh, 0.5);  // chosen on its val (docs/models.md)
  EXPECT_DOUBLE_EQ(c.cluster.confidence_thresh, 0.1);
  EXPECT_EQ(c.cluster.min_points, 3);
  const fs::path shipped = fs::path(LB_SOURCE_DIR) / "models/fcnn_apollo16.onnx";
  ASSERT_TRUE(fs::exists(shipped)) << shipped;
  const auto det = lb::detector_registry().create("fcnn_apollo16", {{"model", shipped.string()}});
  EXPECT_EQ(det->name(), "fcnn_apollo16");
}

TEST(FcnnDetector, RunsFromAModelFileWithStageTimings) {
  const fs::path dir = temp_dir("detector");
  const lb::FcnnArchitecture arch = lb::fcnn_architecture(lb::FcnnVariant::kCompact, 6);
  lb::write_fcnn_onnx(dir / "c.onnx", arch, lb::random_fcnn_weights(arch, 11));
  auto det = lb::detector_registry().create("fcnn", {{"model", (dir / "c.onnx").string()},
                                                     {"variant", "compact"},
                                                     {"grid", "64"},
                                                     {"range_m", "6.4"},
                                                     {"objectness_thresh", "0"},
                                                     {"confidence_thresh", "0"}});
  lb::LidarFrame frame;
  frame.points = random_points(500, 6.4, 21);
  const lb::DetectionResult r = det->detect(frame);
  ASSERT_EQ(r.timings.size(), 4u);
  EXPECT_EQ(r.timings[0].stage, "features");
  EXPECT_EQ(r.timings[1].stage, "inference");
  EXPECT_EQ(r.timings[2].stage, "clustering");
  EXPECT_EQ(r.timings[3].stage, "boxes");
  // With every threshold at 0 each non-empty cell is an object cell: all in-range points that
  // pass the height cut end up in some obstacle of >= 3 points.
  EXPECT_FALSE(r.obstacles.empty());
  for (const lb::Obstacle& o : r.obstacles) {
    EXPECT_GE(o.point_indices.size(), 3u);
    EXPECT_GE(o.length_m, o.width_m);
    EXPECT_TRUE(o.yaw_rad.has_value());
  }
  lb::LidarFrame empty;
  EXPECT_TRUE(det->detect(empty).obstacles.empty());
  // The detector's buffers are reused from frame to frame: a frame after others gives what a
  // fresh detector gives.
  auto fresh = lb::detector_registry().create("fcnn", {{"model", (dir / "c.onnx").string()},
                                                       {"grid", "64"},
                                                       {"range_m", "6.4"},
                                                       {"objectness_thresh", "0"},
                                                       {"confidence_thresh", "0"}});
  const lb::DetectionResult again = det->detect(frame), first = fresh->detect(frame);
  ASSERT_EQ(again.obstacles.size(), first.obstacles.size());
  for (std::size_t i = 0; i < first.obstacles.size(); ++i) {
    EXPECT_EQ(again.obstacles[i].point_indices, first.obstacles[i].point_indices);
    EXPECT_EQ(again.obstacles[i].centre, first.obstacles[i].centre);
  }
  fs::remove_all(dir);
}
