// Replay outputs per obstacle (detections.jsonl) and the centre/size errors by range bin.
#include <cmath>
#include <lb/eval/association.hpp>
#include <lb/eval/metrics_stats.hpp>
#include <lb/replay/replay.hpp>

namespace lb {

nlohmann::json obstacle_json(std::uint64_t frame, const ReplayFrame& rf, const Obstacle& o) {
  nlohmann::json j;
  j["frame"] = frame;
  j["source"] = rf.source.string();
  j["source_frame"] = rf.source_frame;
  j["id"] = o.id;
  j["centre"] = {o.centre.x(), o.centre.y(), o.centre.z()};
  j["size"] = {o.length_m, o.width_m, o.height_m};
  j["yaw"] = o.yaw_rad ? nlohmann::json(*o.yaw_rad) : nlohmann::json(nullptr);
  j["class"] = to_string(o.cls);
  j["confidence"] = o.confidence;
  j["points"] = o.point_indices.size();
  return j;
}

RangeErrorAccumulator::RangeErrorAccumulator(eval::MetricsConfig config)
    : config_(std::move(config)),
      bins_(config_.range_bins_m.size() > 1 ? config_.range_bins_m.size() - 1 : 0) {}

void RangeErrorAccumulator::add(const std::vector<eval::GtObject>& gt,
                                const std::vector<Obstacle>& det) {
  std::vector<Eigen::Vector2d> gt_xy, det_xy;
  for (const auto& g : gt) gt_xy.push_back(g.box_sensor.centre.head<2>());
  for (const auto& o : det) det_xy.push_back(o.centre.head<2>());
  const eval::Association a = eval::associate_nearest(det_xy, gt_xy, config_.gate_m);
  std::vector<int> det_of(gt.size(), -1);
  for (const eval::Match& m : a.matches) det_of[std::size_t(m.gt)] = m.det;
  const auto& edges = config_.range_bins_m;
  for (std::size_t i = 0; i < gt.size(); ++i) {
    const double r = gt_xy[i].norm();
    for (std::size_t b = 0; b < bins_.size(); ++b) {
      if (r < edges[b] || r >= edges[b + 1]) continue;
      Bin& bin = bins_[b];
      ++bin.gt;
      if (det_of[i] >= 0) {
        const Obstacle& o = det[std::size_t(det_of[i])];
        const Box3& g = gt[i].box_sensor;
        ++bin.matched;
        bin.dx.push_back(o.centre.x() - g.centre.x());
        bin.dy.push_back(o.centre.y() - g.centre.y());
        bin.dl.push_back(o.length_m - g.length_m);
        bin.dw.push_back(o.width_m - g.width_m);
        bin.dh.push_back(o.height_m - g.height_m);
      }
    }
  }
}

namespace {

nlohmann::json opt(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

nlohmann::json stats(const std::vector<double>& v) {
  return {{"n", v.size()},
          {"mean", opt(eval::mean_of(v))},
          {"std", opt(eval::std_of(v))},
          {"rms", opt(eval::rms_of(v))}};
}

}  // namespace

nlohmann::json RangeErrorAccumulator::to_json() const {
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t b = 0; b < bins_.size(); ++b) {
    const Bin& bin = bins_[b];
    out.push_back({{"min_m", config_.range_bins_m[b]},
                   {"max_m", config_.range_bins_m[b + 1]},
                   {"gt", bin.gt},
                   {"matched", bin.matched},
                   {"recall", opt(eval::ratio(bin.matched, bin.gt))},
                   {"x_error_m", stats(bin.dx)},
                   {"y_error_m", stats(bin.dy)},
                   {"length_error_m", stats(bin.dl)},
                   {"width_error_m", stats(bin.dw)},
                   {"height_error_m", stats(bin.dh)}});
  }
  return out;
}

}  // namespace lb
