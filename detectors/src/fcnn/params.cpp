// Registry parameters of the "fcnn" detector (flat string map -> FcnnConfig).
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <lb/core/limits.hpp>
#include <lb/detectors/detector_params.hpp>
#include <lb/detectors/fcnn_detector.hpp>
#include <lb/detectors/roi_filter.hpp>
#include <stdexcept>
#include <vector>

namespace lb {
namespace {

// A default model file `rel` (models/...): under $LB_SOURCE_DIR when set, else under the source
// tree the binary was built from (as tracks and sensor models are found), else the working
// directory. Without the built-in folder a sweep run from its output folder (a Slurm task's
// working directory is its submit folder) did not find the shipped models.
std::string default_model_file(const std::string& rel) {
  std::vector<std::filesystem::path> tried;
  if (const char* src = std::getenv("LB_SOURCE_DIR"))
    tried.push_back(std::filesystem::path(src) / rel);
  tried.push_back(std::filesystem::path(LB_SOURCE_DIR) / rel);
  tried.push_back(rel);
  for (const auto& p : tried)
    if (std::filesystem::is_regular_file(p)) return p.string();
  throw std::invalid_argument("model: no model file given and " + rel + " is not in " +
                              std::string(LB_SOURCE_DIR) +
                              " nor the working directory (pass model: <file.onnx|file.prototxt>)");
}

// Default model: models/fcnn_<variant>.onnx.
std::string default_model(FcnnVariant variant) {
  return default_model_file(std::string("models/fcnn_") + to_string(variant) + ".onnx");
}

// The fcnn detector's parameters, each into its config field (whose value before parsing is the
// default); `roi` is a word (roi_filter.hpp), parsed after the table.
std::vector<ParamSpec> specs(FcnnConfig& c, std::string& roi) {
  return {
      {"model", &c.model_path},
      {"weights", &c.weights_path},
      param_choice("variant", &c.variant,
                   {{"full", FcnnVariant::kFull}, {"compact", FcnnVariant::kCompact}}),
      {"grid", &c.grid.cells},
      {"range_m", &c.grid.range_m},
      {"channels", &c.grid.channels},
      {"min_z_m", &c.grid.min_z_m},
      {"max_z_m", &c.grid.max_z_m},
      {"objectness_thresh", &c.cluster.objectness_thresh},
      {"confidence_thresh", &c.cluster.confidence_thresh},
      {"height_thresh_m", &c.cluster.height_thresh_m},
      {"min_points", &c.cluster.min_points},
      {"use_all_grids", &c.cluster.use_all_grids},
      param_choice("box", &c.box,
                   {{"min_area", FcnnBoxMode::kMinArea},
                    {"heading", FcnnBoxMode::kHeading},
                    {"amodal", FcnnBoxMode::kAmodal}}),
      param_choice("backend", &c.backend,
                   {{"onednn", FcnnBackend::kOneDnn},
                    {"opencv", FcnnBackend::kOpenCvCpu},
                    {"cuda", FcnnBackend::kCuda}}),
      param_choice("precision", &c.precision,
                   {{"fp32", FcnnPrecision::kFp32},
                    {"bf16", FcnnPrecision::kBf16},
                    {"auto", FcnnPrecision::kAuto}}),
      {"threads", &c.threads, 0, kMaxThreads},
      {"mirror_passes", &c.mirror_passes},
      {"min_height_m", &c.min_height_m, 0, 10},
      {"roi", &roi},
  };
}

}  // namespace

void validate_mirror_passes(const FcnnConfig& c) {
  check_mirror_passes(c.mirror_passes);
  // The 8-channel layout's direction and distance features are not mirror-invariant.
  if (c.mirror_passes > 1 && c.grid.channels != 6)
    throw std::invalid_argument("mirror_passes: needs the 6-channel features (channels: 6)");
}

FcnnConfig parse_fcnn_params(const DetectorParams& p) {
  FcnnConfig c;
  std::string roi;
  apply_params(specs(c, roi), p, "unknown fcnn parameter");
  if (c.precision == FcnnPrecision::kBf16 && c.backend != FcnnBackend::kOneDnn)
    throw std::invalid_argument("precision: '" + p.at("precision") + "' needs backend: onednn");
  if (p.count("roi")) c.roi_track = parse_roi_param(roi);
  validate(c.grid);
  validate_mirror_passes(c);
  if (c.model_path.empty()) c.model_path = default_model(c.variant);
  return c;
}

namespace {

// The Apollo velodyne64 cnnseg input the paper names (672 x 672 cells over +-70 m, 6 channels),
// the amodal box and a model card's val-chosen thresholds, added where `p` lacks them; given
// params win.
DetectorParams apollo_card_params(DetectorParams p, const char* model, const char* objectness,
                                  const char* confidence) {
  const std::pair<const char*, const char*> defaults[] = {
      {"variant", "compact"}, {"grid", "672"},
      {"range_m", "70"},      {"channels", "6"},
      {"box", "amodal"},      {"objectness_thresh", objectness},
      {"min_points", "3"},    {"confidence_thresh", confidence}};
  for (const auto& [key, value] : defaults) p.emplace(key, value);
  if (p["model"].empty()) p["model"] = default_model_file(model);
  return p;
}

}  // namespace

DetectorParams fcnn_apollo_params(DetectorParams p) {
  // The model card's configuration (docs/models.md, "fcnn_apollo").
  return apollo_card_params(std::move(p), "models/fcnn_apollo.onnx", "0.9", "0.1");
}

DetectorParams fcnn_apollo16_params(DetectorParams p) {
  // The model card's configuration (docs/models.md, "fcnn_apollo16"): fcnn_apollo's recipe on
  // 16-beam frames, its thresholds chosen on its own (16-beam) val split.
  return apollo_card_params(std::move(p), "models/fcnn_apollo16.onnx", "0.5", "0.1");
}

}  // namespace lb
