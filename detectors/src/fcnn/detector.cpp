#include <chrono>
#include <filesystem>
#include <lb/detectors/fcnn_box.hpp>
#include <lb/detectors/fcnn_detector.hpp>
#include <lb/detectors/roi_filter.hpp>
#include <stdexcept>

namespace lb {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

}  // namespace

FcnnDetector::FcnnDetector(const FcnnConfig& config)
    : FcnnDetector(config, FcnnNet::load(config.model_path, config.weights_path, config.backend,
                                         config.precision)) {}

FcnnDetector::FcnnDetector(const FcnnConfig& config, FcnnNet net)
    : config_(config), net_(std::move(net)) {
  // What ran, not what was asked for (`precision: auto` resolves once per machine).
  config_.precision = resolve_fcnn_precision(config_.precision, config_.backend);
  validate(config_.grid);
  validate_mirror_passes(config_);
  set_fcnn_threads(config_.threads);
}

std::vector<Obstacle> fcnn_obstacles(const std::vector<FcnnCluster>& clusters,
                                     const std::vector<LidarPoint>& points, FcnnBoxMode mode,
                                     const FcnnGridConfig& grid) {
  std::vector<Obstacle> out;
  out.reserve(clusters.size());
  for (const FcnnCluster& c : clusters) {
    std::vector<Eigen::Vector3d> pts;
    pts.reserve(c.point_indices.size());
    for (const std::uint32_t i : c.point_indices)
      pts.emplace_back(points[i].x, points[i].y, points[i].z);
    FittedBox fit;
    if (mode == FcnnBoxMode::kHeading) {
      fit = heading_box(pts, c.yaw_rad);
    } else if (mode == FcnnBoxMode::kAmodal) {
      // fcnn_cell_centre's mapping, at a fractional cell (row follows -x, column -y).
      const double res = grid.cell_m();
      const Eigen::Vector2d centre(grid.range_m - (c.centre_row + 0.5) * res,
                                   grid.range_m - (c.centre_col + 0.5) * res);
      fit = amodal_box(pts, c.yaw_rad, centre);
    } else {
      fit = min_area_box(pts);
    }
    if (!fit.valid) continue;
    Obstacle o;
    o.id = static_cast<int>(out.size());
    o.centre = fit.box.centre;
    o.length_m = fit.box.length_m;
    o.width_m = fit.box.width_m;
    o.height_m = fit.box.height_m;
    o.yaw_rad = fit.box.yaw_rad;
    o.cls = c.cls;
    o.confidence = c.score;
    o.point_indices = c.point_indices;
    out.push_back(std::move(o));
  }
  return out;
}

std::vector<Obstacle> drop_flat_obstacles(std::vector<Obstacle> obstacles, double min_height_m) {
  if (min_height_m <= 0.0) return obstacles;
  std::vector<Obstacle> out;
  for (Obstacle& o : obstacles) {
    if (o.height_m < min_height_m) continue;
    o.id = static_cast<int>(out.size());
    out.push_back(std::move(o));
  }
  return out;
}

DetectionResult FcnnDetector::detect(const LidarFrame& frame) {
  if (!config_.roi_track) return detect_points(frame.points);
  // `roi: track`: the pipeline runs on the points over the drivable area; obstacles' point
  // indices are mapped back to the frame's.
  const auto t0 = Clock::now();
  const std::vector<std::uint32_t> kept = points_in_drivable_area(frame, config_.grid.range_m);
  std::vector<LidarPoint> points;
  points.reserve(kept.size());
  for (std::uint32_t i : kept) points.push_back(frame.points[i]);
  const double roi_ms = ms_since(t0);
  DetectionResult result = detect_points(points);
  result.timings.insert(result.timings.begin(), {"roi", roi_ms});
  for (Obstacle& o : result.obstacles)
    for (std::uint32_t& i : o.point_indices) i = kept[i];
  return result;
}

DetectionResult FcnnDetector::detect_points(const std::vector<LidarPoint>& points) {
  DetectionResult result;
  auto t0 = Clock::now();
  fcnn_features(points, config_.grid, features_);
  const FcnnFeatures& features = features_;
  result.timings.push_back({"features", ms_since(t0)});
  t0 = Clock::now();
  if (config_.mirror_passes == 1)
    net_.forward(features, raw_);
  else
    raw_ = forward_mirror_averaged(net_, features, config_.mirror_passes);
  decode_fcnn_output(raw_, features, maps_, fcnn_decode_cells(config_.cluster));
  const FcnnMaps& maps = maps_;
  result.timings.push_back({"inference", ms_since(t0)});
  t0 = Clock::now();
  const std::vector<FcnnCluster> clusters =
      cluster2d(maps, features.point_cell, points, config_.grid.cells_per_m(), config_.cluster);
  result.timings.push_back({"clustering", ms_since(t0)});
  t0 = Clock::now();
  // Flat clusters are road returns the network took for an object cell (docs/fcnn.md).
  result.obstacles = drop_flat_obstacles(
      fcnn_obstacles(clusters, points, config_.box, config_.grid), config_.min_height_m);
  result.timings.push_back({"boxes", ms_since(t0)});
  return result;
}

std::unique_ptr<Detector> make_fcnn_detector(const DetectorParams& params) {
  return std::make_unique<FcnnDetector>(parse_fcnn_params(params));
}

std::unique_ptr<Detector> make_fcnn_apollo_detector(const DetectorParams& params) {
  FcnnConfig c = parse_fcnn_params(fcnn_apollo_params(params));
  c.name = "fcnn_apollo";
  return std::make_unique<FcnnDetector>(c);
}

std::unique_ptr<Detector> make_fcnn_apollo16_detector(const DetectorParams& params) {
  FcnnConfig c = parse_fcnn_params(fcnn_apollo16_params(params));
  c.name = "fcnn_apollo16";
  return std::make_unique<FcnnDetector>(c);
}

}  // namespace lb
