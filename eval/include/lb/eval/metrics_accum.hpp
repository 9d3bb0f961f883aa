#pragma once
// Accumulators behind the Evaluator (raw per-frame values) and their summaries; internal to
// lb_eval, in a header so that accumulation (metrics.cpp) and summary (metrics_summary.cpp)
// stay in files of their own.
#include <lb/eval/metrics.hpp>
#include <lb/eval/metrics_stats.hpp>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace lb::eval::detail {

struct TargetAccum {
  std::size_t frames = 0, detected = 0;
  std::vector<double> dx, dy, l, w;

  void add(const Obstacle* o, const Eigen::Vector2d& gt_xy) {
    ++frames;
    if (!o) return;
    ++detected;
    dx.push_back(o->centre.x() - gt_xy.x());
    dy.push_back(o->centre.y() - gt_xy.y());
    l.push_back(o->length_m);
    w.push_back(o->width_m);
  }
};

struct PrAccum {
  std::size_t tp = 0, fp = 0, fn = 0;
  std::vector<ScoredRun> scored;  // (confidence, true positive) in order, as runs
};

struct CountAccum {
  std::size_t hits = 0, misses = 0, fps = 0;
  std::vector<PrAccum> pr;
  std::map<std::string, std::size_t> statics;   // static detections per class
  std::map<std::string, std::size_t> fps_near;  // false positives per nearest static class
};

// Which ground truth can be missed and which unmatched obstacle is a false positive, in one
// scope of the figures (all, or inside the ROI).
struct Scope {
  std::vector<bool> gt_counts;
  std::vector<bool> det_counts;
};

// One frame's associations: the gate association and one per PR criterion.
struct FrameAssociations {
  Association gate;
  std::vector<Association> pr;
  std::vector<double> conf;
  std::vector<const std::string*> static_cls;  // per obstacle: the static object's class near
                                               // its centre, or nullptr
  std::vector<const std::string*> near_cls;    // the same within fp_near_static_m
};

FrameAssociations associate_frame(const std::vector<Box3>& gt, const std::vector<Obstacle>& obs,
                                  const std::vector<StaticGt>& statics, const MetricsConfig& c);
// BEV distance from a point to a box's footprint, 0 inside [m].
double footprint_distance_m(const Box3& b, const Eigen::Vector2d& p);
void count_scope(CountAccum& acc, const FrameAssociations& a, const Scope& s);
CountMetrics summarise(const CountAccum& a, const MetricsConfig& c);

struct GtAccum {
  TargetAccum target;
  std::map<std::string, TargetAccum> by_phase;
  std::vector<TargetAccum> by_range;
  CountAccum all, roi;
  bool has_roi = false;
  TrackingAccum tracking;
  bool track_ids = false;
  std::vector<double> yaw_err;
  std::size_t id_switches = 0;
  std::optional<int> last_id;
};

struct DetAccum {
  std::size_t frames = 0, failed = 0;
  GtAccum exact, rtk;
  std::vector<double> frame_ms;
  std::map<std::string, std::vector<double>> stage_ms;
  std::vector<double> dme_x, dme_y, rme_x, rme_y, dmr_x, dmr_y;
};

OffsetStats offset_stats(const std::vector<double>& v);
SizeStats size_stats(const std::vector<double>& v);
LatencyStats latency_stats(const std::vector<double>& v);
TargetMetrics summarise(const TargetAccum& a);
GtMetrics summarise(const GtAccum& a, const MetricsConfig& c);

}  // namespace lb::eval::detail
