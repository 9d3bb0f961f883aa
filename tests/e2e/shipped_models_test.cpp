// The shipped FCNN models (models/, docs/models.md) on issue 8's held-out set: the set is
// generated from datasets/fcnn_eval.yaml (deterministic by seed, about a second), each model is
// scored by `lidarbench detect` with the post-processing its model card gives, and the card's
// figures are checked: the count of vehicles found within 1 m of their centre (within 40 m),
// give or take two (float sums may differ between CPUs), and for the model the card says reaches
// it, the target recall of 0.9. Each model runs on the default backend (oneDNN, fp32),
// on OpenCV DNN, and in bf16 (the card's bf16 figures; skipped on CPUs without AVX512_BF16).
// fcnn_apollo (issue 19) is checked on the first frames of its own held-out sets at 64 and 16
// beams, and fcnn672 (the default run's `fcnn`) on the first frames of its own.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <lb/dataset/dataset.hpp>
#include <lb/detectors/fcnn_model.hpp>
#include <nlohmann/json.hpp>
#include <string>

#include "../test_util.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kSrc = LB_SOURCE_DIR;
const fs::path kDir = fs::temp_directory_path() / "lb_shipped_models_test";

struct CardFigures {
  std::string model;   // under models/
  std::string params;  // --param list of the model card
  int true_positives;  // centre within 1 m, of the 162 held-out vehicles
  bool meets_target;   // recall >= 0.9 at 1 m
  std::string name;    // test name
};

void PrintTo(const CardFigures& c, std::ostream* os) { *os << c.name; }

class ShippedModels : public ::testing::TestWithParam<CardFigures> {};

TEST_P(ShippedModels, HeldOutRecallIsTheModelCards) {
  const CardFigures& card = GetParam();
  if (card.params.find("precision=bf16") != std::string::npos &&
      !lb::fcnn_precision_available(lb::FcnnPrecision::kBf16))
    GTEST_SKIP() << "this CPU has no AVX512_BF16";
  const fs::path model = fs::path(kSrc) / "models" / card.model;
  ASSERT_TRUE(fs::exists(model)) << model;
  const std::string bin = std::string(LB_TEST_BIN_DIR) + "/lidarbench";
  // A folder per model: ctest runs the two in parallel processes.
  const fs::path dir = kDir / card.name, data = dir / "eval", out = dir / "detect";
  fs::remove_all(dir);
  lb::generate_dataset(lb::load_dataset_config(kSrc + "/datasets/fcnn_eval.yaml"), data);
  const std::string cmd = bin + " detect " + (data / "training" / "velodyne").string() + " --out " +
                          out.string() + " --detector fcnn --param model=" + model.string() +
                          " --param grid=256 --param range_m=40 " + card.params + " --labels " +
                          (data / "training" / "label_2").string() + " --calib " +
                          (data / "training" / "calib").string() + " --camera-fov 0 > " +
                          (dir / "log.txt").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << lb_test::slurp(dir / "log.txt");
  const nlohmann::json r = nlohmann::json::parse(lb_test::slurp(out / "results.json"));
  const nlohmann::json& pr = r["detectors"]["fcnn"]["exact"]["pr"]["centre_1m"];
  const int tp = pr["tp"], fn = pr["fn"];
  EXPECT_EQ(tp + fn, 162) << "the held-out set changed (datasets/fcnn_eval.yaml)";
  if (card.meets_target) {
    EXPECT_GE(pr["recall"].get<double>(), 0.9) << tp << " of " << tp + fn;
  }
  EXPECT_NEAR(tp, card.true_positives, 2) << "docs/models.md states " << card.true_positives;
  fs::remove_all(dir);
}

// The figures and thresholds of docs/models.md (held-out set in the park world of issue 25;
// before it, the full model's 148 of 162 met the target).
const std::string kCompact =
    "--param box=amodal --param objectness_thresh=0.5 --param confidence_thresh=0.5 "
    "--param min_points=3";
const std::string kFull =
    "--param box=amodal --param objectness_thresh=0.65 --param confidence_thresh=0.5 "
    "--param min_points=3";
INSTANTIATE_TEST_SUITE_P(
    Cards, ShippedModels,
    ::testing::Values(CardFigures{"fcnn_compact.onnx", kCompact, 144, false, "fcnn_compact"},
                      CardFigures{"fcnn_full.onnx", kFull, 145, false, "fcnn_full"},
                      CardFigures{"fcnn_compact.onnx", kCompact + " --param backend=opencv", 144,
                                  false, "fcnn_compact_opencv"},
                      CardFigures{"fcnn_full.onnx", kFull + " --param backend=opencv", 145, false,
                                  "fcnn_full_opencv"},
                      CardFigures{"fcnn_compact.onnx", kCompact + " --param precision=bf16", 144,
                                  false, "fcnn_compact_bf16"},
                      CardFigures{"fcnn_full.onnx", kFull + " --param precision=bf16", 145, false,
                                  "fcnn_full_bf16"}),
    [](const ::testing::TestParamInfo<CardFigures>& i) { return i.param.name; });

// The 672-cell models (docs/models.md: "fcnn_apollo", "fcnn_apollo16", "fcnn672"): the first
// kApolloFrames frames of their held-out sets (a split's first frames do not depend on its
// frame count), scored as each card says; the cards give these subsets' counts.
struct ApolloCard {
  std::string detector;  // the registered entry run; its results key
  std::string model;     // under models/
  std::string set;       // datasets/<set>.yaml
  std::string params;    // --param list; "" where the entry's defaults are the card's
  int true_positives;    // centre within 1 m
  int vehicles;          // labelled vehicles with a point in those frames
  std::string name;      // test name
};
constexpr int kApolloFrames = 10;
void PrintTo(const ApolloCard& c, std::ostream* os) { *os << c.name; }

class ShippedApollo : public ::testing::TestWithParam<ApolloCard> {};

TEST_P(ShippedApollo, HeldOutSubsetIsTheModelCards) {
  const ApolloCard& card = GetParam();
  const fs::path model = fs::path(kSrc) / "models" / card.model;
  ASSERT_TRUE(fs::exists(model)) << model;
  const std::string bin = std::string(LB_TEST_BIN_DIR) + "/lidarbench";
  const fs::path dir = kDir / card.name, data = dir / "eval", out = dir / "detect";
  fs::remove_all(dir);
  lb::DatasetConfig c = lb::load_dataset_config(kSrc + "/datasets/" + card.set + ".yaml");
  c.splits.at(0).scenes = kApolloFrames;
  lb::generate_dataset(c, data, false);
  const std::string cmd = bin + " detect " + (data / "training" / "velodyne").string() + " --out " +
                          out.string() + " --detector " + card.detector +
                          " --param model=" + model.string() + " " + card.params + " --labels " +
                          (data / "training" / "label_2").string() + " --calib " +
                          (data / "training" / "calib").string() + " --camera-fov 0 > " +
                          (dir / "log.txt").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << lb_test::slurp(dir / "log.txt");
  const nlohmann::json r = nlohmann::json::parse(lb_test::slurp(out / "results.json"));
  const nlohmann::json& pr = r["detectors"][card.detector]["exact"]["pr"]["centre_1m"];
  const int tp = pr["tp"], fn = pr["fn"];
  EXPECT_EQ(tp + fn, card.vehicles) << "the held-out set changed";
  EXPECT_NEAR(tp, card.true_positives, 1) << "docs/models.md states " << card.true_positives;
  fs::remove_all(dir);
}

// fcnn672 runs as the default scenario's `fcnn` entry, with its card's parameters.
const std::string kFcnn672 =
    "--param grid=672 --param range_m=70 --param channels=6 --param box=amodal "
    "--param objectness_thresh=0.9 --param confidence_thresh=0.1 --param min_points=3";

INSTANTIATE_TEST_SUITE_P(
    Card, ShippedApollo,
    // In the park world of issue 25 (fcnn_apollo: 32 at 16 beams before it).
    ::testing::Values(
        ApolloCard{"fcnn_apollo", "fcnn_apollo.onnx", "fcnn_apollo_eval", "", 29, 48, "beams64"},
        ApolloCard{"fcnn_apollo", "fcnn_apollo.onnx", "fcnn_apollo_eval16", "", 34, 47, "beams16"},
        ApolloCard{"fcnn_apollo16", "fcnn_apollo16.onnx", "fcnn_apollo_eval", "", 20, 48,
                   "apollo16_beams64"},
        ApolloCard{"fcnn_apollo16", "fcnn_apollo16.onnx", "fcnn_apollo_eval16", "", 14, 47,
                   "apollo16_beams16"},
        ApolloCard{"fcnn", "fcnn672.onnx", "fcnn672_eval", kFcnn672, 31, 40, "fcnn672"}),
    [](const ::testing::TestParamInfo<ApolloCard>& i) { return i.param.name; });

}  // namespace
