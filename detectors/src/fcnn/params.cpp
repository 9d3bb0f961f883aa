// Registry parameters of the "fcnn" detector (flat string map -> FcnnConfig).
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <lb/core/limits.hpp>
#include <lb/detectors/fcnn_detector.hpp>
#include <lb/detectors/roi_filter.hpp>
#include <set>
#include <stdexcept>
#include <vector>

namespace lb {
namespace {

double to_double(const std::string& key, const std::string& v) {
  std::size_t used = 0;
  double d = 0;
  try {
    d = std::stod(v, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != v.size() || !std::isfinite(d))
    throw std::invalid_argument(key + ": '" + v + "' is not a number");
  return d;
}

int to_int(const std::string& key, const std::string& v) {
  const double d = to_double(key, v);
  // Range first: casting 1e300 to int is undefined behaviour.
  if (!(d >= -1e9 && d <= 1e9) || d != std::floor(d))
    throw std::invalid_argument(key + ": '" + v + "' is not an integer");
  return static_cast<int>(d);
}

bool to_bool(const std::string& key, const std::string& v) {
  if (v == "true") return true;
  if (v == "false") return false;
  throw std::invalid_argument(key + ": '" + v + "' is not true or false");
}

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

void parse_choices(FcnnConfig& c, const DetectorParams& p) {
  if (auto it = p.find("variant"); it != p.end()) {
    if (it->second == "full")
      c.variant = FcnnVariant::kFull;
    else if (it->second == "compact")
      c.variant = FcnnVariant::kCompact;
    else
      throw std::invalid_argument("variant: '" + it->second + "' is not full or compact");
  }
  if (auto it = p.find("box"); it != p.end()) {
    if (it->second == "min_area")
      c.box = FcnnBoxMode::kMinArea;
    else if (it->second == "heading")
      c.box = FcnnBoxMode::kHeading;
    else if (it->second == "amodal")
      c.box = FcnnBoxMode::kAmodal;
    else
      throw std::invalid_argument("box: '" + it->second + "' is not min_area, heading or amodal");
  }
  if (auto it = p.find("backend"); it != p.end()) {
    if (it->second == "opencv")
      c.backend = FcnnBackend::kOpenCvCpu;
    else if (it->second == "cuda")
      c.backend = FcnnBackend::kCuda;
    else if (it->second == "onednn")
      c.backend = FcnnBackend::kOneDnn;
    else
      throw std::invalid_argument("backend: '" + it->second + "' is not onednn, opencv or cuda");
  }
  if (auto it = p.find("precision"); it != p.end()) {
    if (it->second == "fp32")
      c.precision = FcnnPrecision::kFp32;
    else if (it->second == "bf16")
      c.precision = FcnnPrecision::kBf16;
    else if (it->second == "auto")
      c.precision = FcnnPrecision::kAuto;
    else
      throw std::invalid_argument("precision: '" + it->second + "' is not fp32, bf16 or auto");
  }
  if (c.precision == FcnnPrecision::kBf16 && c.backend != FcnnBackend::kOneDnn)
    throw std::invalid_argument("precision: '" + p.at("precision") + "' needs backend: onednn");
}

}  // namespace

void validate_mirror_passes(const FcnnConfig& c) {
  check_mirror_passes(c.mirror_passes);
  // The 8-channel layout's direction and distance features are not mirror-invariant.
  if (c.mirror_passes > 1 && c.grid.channels != 6)
    throw std::invalid_argument("mirror_passes: needs the 6-channel features (channels: 6)");
}

FcnnConfig parse_fcnn_params(const DetectorParams& p) {
  static const std::set<std::string> known = {"model",
                                              "weights",
                                              "variant",
                                              "grid",
                                              "range_m",
                                              "channels",
                                              "min_z_m",
                                              "max_z_m",
                                              "objectness_thresh",
                                              "confidence_thresh",
                                              "height_thresh_m",
                                              "min_points",
                                              "use_all_grids",
                                              "box",
                                              "backend",
                                              "precision",
                                              "threads",
                                              "mirror_passes",
                                              "min_height_m",
                                              "roi"};
  for (const auto& [key, value] : p)
    if (!known.count(key)) throw std::invalid_argument(key + ": unknown fcnn parameter");
  FcnnConfig c;
  parse_choices(c, p);
  const auto get = [&](const char* key, auto& field, auto convert) {
    if (auto it = p.find(key); it != p.end()) field = convert(key, it->second);
  };
  get("grid", c.grid.cells, to_int);
  get("range_m", c.grid.range_m, to_double);
  get("channels", c.grid.channels, to_int);
  get("min_z_m", c.grid.min_z_m, to_double);
  get("max_z_m", c.grid.max_z_m, to_double);
  get("objectness_thresh", c.cluster.objectness_thresh, to_double);
  get("confidence_thresh", c.cluster.confidence_thresh, to_double);
  get("height_thresh_m", c.cluster.height_thresh_m, to_double);
  get("min_points", c.cluster.min_points, to_int);
  get("use_all_grids", c.cluster.use_all_grids, to_bool);
  get("threads", c.threads, to_int);
  get("mirror_passes", c.mirror_passes, to_int);
  get("min_height_m", c.min_height_m, to_double);
  if (!(c.min_height_m >= 0.0 && c.min_height_m <= 10.0))
    throw std::invalid_argument("min_height_m: must be in [0, 10] m");
  if (auto it = p.find("roi"); it != p.end()) c.roi_track = parse_roi_param(it->second);
  validate(c.grid);
  validate_mirror_passes(c);
  if (c.threads < 0 || c.threads > kMaxThreads)
    throw std::invalid_argument("threads: must be in [0, " + std::to_string(kMaxThreads) + "]");
  if (auto it = p.find("weights"); it != p.end()) c.weights_path = it->second;
  const auto model = p.find("model");
  c.model_path =
      model != p.end() && !model->second.empty() ? model->second : default_model(c.variant);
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
