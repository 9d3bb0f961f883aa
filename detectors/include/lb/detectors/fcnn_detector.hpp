#pragma once
// The "fcnn" detector: features -> network (oneDNN or OpenCV DNN) -> Cluster2D -> boxes, Apollo's
// cnnseg pipeline.
#include <lb/detectors/detector.hpp>
#include <lb/detectors/fcnn_cluster.hpp>
#include <lb/detectors/fcnn_config.hpp>
#include <lb/detectors/fcnn_model.hpp>
#include <optional>

namespace lb {

class FcnnDetector : public Detector {
 public:
  // Loads config.model_path; throws std::invalid_argument / RuntimeError (see FcnnNet::load).
  explicit FcnnDetector(const FcnnConfig& config);
  // Uses an already built network (tests and benchmarks).
  FcnnDetector(const FcnnConfig& config, FcnnNet net);
  DetectionResult detect(const LidarFrame& frame) override;
  std::string name() const override { return config_.name; }
  bool carries_state() const override { return false; }  // each frame on its own
  const FcnnConfig& config() const { return config_; }

 private:
  DetectionResult detect_points(const std::vector<LidarPoint>& points);
  FcnnConfig config_;
  FcnnNet net_;
  // Per-frame buffers, their storage reused from frame to frame: no frame-sized allocation.
  FcnnFeatures features_;
  FcnnRawOutput raw_;
  FcnnMaps maps_;
};

// Turns Cluster2D output into obstacles (sensor frame) with the configured box builder; the
// grid maps the clusters' centre votes (cells) to metres for the amodal box.
std::vector<Obstacle> fcnn_obstacles(const std::vector<FcnnCluster>& clusters,
                                     const std::vector<LidarPoint>& points, FcnnBoxMode mode,
                                     const FcnnGridConfig& grid = {});
// The obstacles at least min_height_m high (their points' z extent), renumbered 0, 1, ...;
// all of them when min_height_m <= 0.
std::vector<Obstacle> drop_flat_obstacles(std::vector<Obstacle> obstacles, double min_height_m);

// Parses the registry parameters. Keys: model (path; default models/fcnn_<variant>.onnx under
// the source tree when that file exists), weights (.caffemodel), variant (full|compact),
// grid (cells), range_m, channels (6|8), min_z_m, max_z_m, objectness_thresh,
// confidence_thresh, height_thresh_m, min_points, use_all_grids (true|false),
// box (min_area|heading|amodal), backend (onednn|opencv|cuda), precision (fp32|bf16; bf16
// with onednn only), threads, mirror_passes (1|2|4),
// min_height_m, roi (none|track).
// The layers come from the model file; variant only picks the default file name.
// Throws std::invalid_argument("key: why").
FcnnConfig parse_fcnn_params(const DetectorParams& params);

// Throws std::invalid_argument("mirror_passes: why") unless mirror_passes is 1, 2 or 4, and
// 1 whenever the features are not the (mirror-invariant) 6-channel layout.
void validate_mirror_passes(const FcnnConfig& config);

// What FcnnDetector(config) would refuse, without loading the network (the registry's
// validation): the model and weights files present and readable, an .onnx file a
// protocol-buffers message with a graph, the backend and precision available here. Throws what
// loading throws (std::invalid_argument "model: ..." / "weights: ...", RuntimeError "fcnn: ...").
// A well-formed file of another network is found only when the detector is built.
void check_fcnn_config(const FcnnConfig& config);

// The registry factory: make_fcnn_detector(params) = FcnnDetector(parse_fcnn_params(params)).
std::unique_ptr<Detector> make_fcnn_detector(const DetectorParams& params);

// The "fcnn_apollo" detector's params (docs/models.md, "fcnn_apollo"): `params` with the model
// card's defaults added where absent: model models/fcnn_apollo.onnx (under $LB_SOURCE_DIR
// when set, else the build's source tree, else the working directory), variant compact, grid
// 672, range_m 70, channels 6, box amodal and the thresholds chosen on the model's val split.
// Throws std::invalid_argument when the file is missing and no model is given.
DetectorParams fcnn_apollo_params(DetectorParams params);
// The registry factory of "fcnn_apollo": an FcnnDetector of fcnn_apollo_params(params), named so.
std::unique_ptr<Detector> make_fcnn_apollo_detector(const DetectorParams& params);

// The "fcnn_apollo16" detector's params (docs/models.md, "fcnn_apollo16"): fcnn_apollo's input
// configuration with model models/fcnn_apollo16.onnx (its 16-beam counterpart, the
// training-domain study of docs/paper.md) and the thresholds chosen on that model's val split.
DetectorParams fcnn_apollo16_params(DetectorParams params);
// The registry factory of "fcnn_apollo16": an FcnnDetector of fcnn_apollo16_params(params).
std::unique_ptr<Detector> make_fcnn_apollo16_detector(const DetectorParams& params);

}  // namespace lb
