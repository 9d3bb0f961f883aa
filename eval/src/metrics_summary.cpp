// Summaries of the accumulated values: means, deviations, ratios, percentiles, AP.
#include <cmath>
#include <lb/core/error.hpp>
#include <lb/eval/metrics_accum.hpp>
#include <lb/eval/metrics_stats.hpp>

namespace lb::eval::detail {

OffsetStats offset_stats(const std::vector<double>& v) {
  return {v.size(), mean_of(v), std_of(v), rms_of(v)};
}

SizeStats size_stats(const std::vector<double>& v) { return {v.size(), mean_of(v), std_of(v)}; }

LatencyStats latency_stats(const std::vector<double>& v) {
  return {v.size(), percentile_of(v, 50), percentile_of(v, 95), mean_of(v)};
}

TargetMetrics summarise(const TargetAccum& a) {
  TargetMetrics m;
  m.frames = a.frames;
  m.detected = a.detected;
  m.availability = ratio(a.detected, a.frames);
  for (std::size_t i = 0; i < a.dx.size(); ++i)
    m.centred_1m += std::hypot(a.dx[i], a.dy[i]) <= 1.0 ? 1 : 0;
  m.availability_centre_1m = ratio(m.centred_1m, a.frames);
  m.x_loc = offset_stats(a.dx);
  m.y_loc = offset_stats(a.dy);
  m.length = size_stats(a.l);
  m.width = size_stats(a.w);
  return m;
}

GtMetrics summarise(const GtAccum& a, const MetricsConfig& c) {
  GtMetrics m;
  m.target = summarise(a.target);
  for (const auto& [phase, t] : a.by_phase) m.by_phase[phase] = summarise(t);
  for (std::size_t i = 0; i + 1 < c.range_bins_m.size(); ++i) {
    RangeBinMetrics b{c.range_bins_m[i], c.range_bins_m[i + 1], {}};
    if (i < a.by_range.size()) b.m = summarise(a.by_range[i]);
    m.by_range.push_back(b);
  }
  const CountMetrics all = summarise(a.all, c);
  m.hits = all.hits;
  m.misses = all.misses;
  m.false_positives = all.false_positives;
  m.precision = all.precision;
  m.recall = all.recall;
  m.pr = all.pr;
  m.static_detections = all.static_detections;
  if (a.has_roi) m.roi = summarise(a.roi, c);
  if (a.track_ids) m.tracking = a.tracking.summary();
  m.yaw_error_rad = offset_stats(a.yaw_err);
  m.id_switches = a.id_switches;
  return m;
}

}  // namespace lb::eval::detail

namespace lb::eval {

void validate(const MetricsConfig& c, const std::string& file, int line) {
  if (!(c.gate_m > 0)) throw ConfigError(file, line, "gate_m", "must be > 0 m");
  if (c.range_bins_m.size() < 2)
    throw ConfigError(file, line, "range_bins_m", "needs at least two edges");
  for (std::size_t i = 0; i + 1 < c.range_bins_m.size(); ++i)
    if (!(c.range_bins_m[i] >= 0 && c.range_bins_m[i] < c.range_bins_m[i + 1]))
      throw ConfigError(file, line, "range_bins_m", "edges must be >= 0 and increasing");
  for (const MatchCriterion& k : c.pr_criteria)
    if (!(k.threshold > 0)) throw ConfigError(file, line, "pr_criteria", "threshold must be > 0");
}

}  // namespace lb::eval
