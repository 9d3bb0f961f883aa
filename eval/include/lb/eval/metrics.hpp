#pragma once
// The paper's evaluation (docs/evaluation.md): per-frame records in, per-detector metrics out,
// against the exact ground truth and against the RTK-GNSS ground truth (eq. 1).
#include <Eigen/Core>
#include <cstdint>
#include <lb/core/types.hpp>
#include <lb/eval/association.hpp>
#include <lb/eval/paper_finding.hpp>
#include <lb/eval/tracking.hpp>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace lb::eval {

// One actor other than the ego, in the ego sensor frame (x forward, y left).
struct GtObject {
  std::uint32_t actor_id = 0;
  ObjectClass cls = ObjectClass::kUnknown;
  Box3 box_sensor;           // exact box, sensor frame [m, rad]
  bool is_target = false;    // the vehicle the manoeuvre is about (at most one per frame)
  std::size_t n_points = 0;  // LiDAR returns on this actor in the frame
  bool in_roi = true;        // centre inside the frame's ROI (EvalFrame::has_roi)
};

// A static world object with returns in the frame (docs/evaluation.md, "Static objects").
struct StaticGt {
  std::uint32_t object_id = 0;  // the world's instance id (gt_static.csv, LidarPoint::object_id)
  std::string cls;              // "barrier", "wall", "tree", ...
  Box3 box_sensor;              // sensor frame [m, rad]
  std::size_t n_points = 0;     // returns on it in the frame
};

// What one detector produced for one frame.
struct DetectorFrame {
  std::vector<Obstacle> obstacles;
  double frame_ms = 0.0;  // wall time of detect() [ms]
  std::vector<StageTiming> timings;
  bool failed = false;       // detect() threw: counted as a frame without detections
  bool track_ids = false;    // obstacle ids are track ids, stable across frames (a tracker)
  std::vector<bool> in_roi;  // per obstacle: centre inside the ROI (empty: every one inside)
};

// The phase names a frame may carry (EvalFrame::phase).
inline constexpr const char* kPhaseNames[] = {"following",    "leading",          "overtaking",
                                              "side_by_side", "offset_following", "offset_leading",
                                              "none"};

// Everything the evaluator needs from one LiDAR frame; the runner fills it.
struct EvalFrame {
  std::uint64_t frame = 0;
  double t_s = 0.0;            // simulation time of the sweep end [s]
  std::string phase = "none";  // one of kPhaseNames
  std::vector<GtObject> gt;
  std::optional<Eigen::Vector2d> rtk_target_xy;     // target from RTK via eq. 1, sensor frame [m]
  std::map<std::string, DetectorFrame> detections;  // by detector name
  bool has_roi = false;             // GtObject::in_roi and DetectorFrame::in_roi are filled
  std::vector<StaticGt> static_gt;  // visible static objects (simulated runs)
};

struct MetricsConfig {
  double gate_m = 4.0;  // association gate on BEV centre distance [m] (see docs/evaluation.md)
  std::vector<double> range_bins_m = {0, 10, 20, 40, 70};  // bin edges [m]; the last edge is
                                                           // the evaluated area's radius
  std::size_t target_min_points = 0;  // target frames with fewer returns are not counted
  std::size_t actor_min_points = 1;   // other actors with fewer returns are "don't care"
  std::vector<MatchCriterion> pr_criteria = {{MatchCriterion::Kind::kCentreDistance, 1.0},
                                             {MatchCriterion::Kind::kCentreDistance, 2.0},
                                             {MatchCriterion::Kind::kBevIou, 0.5}};
  double warmup_s = 0.0;          // frames ending less than this after the first frame [s] are not
                                  // scored (the trackers' warm-up)
  double static_gate_m = 1.0;     // an unmatched detection whose centre is this close to a visible
                                  // static object's footprint is a static detection [m]
  double fp_near_static_m = 3.0;  // a false positive this close to a visible static object's
                                  // footprint is listed under its class in
                                  // false_positives_near_static (still a false positive) [m]
};

// A frame in the warm-up: it ended less than warmup_s after the first frame ended (1 us of
// slack, so the frame that ends exactly warmup_s later is scored).
inline bool in_warmup(const MetricsConfig& c, double t_first_s, double t_s) {
  return t_s - t_first_s < c.warmup_s - 1e-6;
}

// ConfigError naming `file`, `line` and the field when a value cannot work (gate <= 0, fewer
// than two range edges, edges not increasing, a threshold <= 0). For the YAML loader.
void validate(const MetricsConfig& c, const std::string& file, int line = 0);

// Mean and sample standard deviation of (estimate - ground truth) [m or rad].
struct OffsetStats {
  std::size_t n = 0;
  std::optional<double> mean;
  std::optional<double> std;
  std::optional<double> rms;
};

// Mean and sample standard deviation of an estimated size [m].
struct SizeStats {
  std::size_t n = 0;
  std::optional<double> mean_m;
  std::optional<double> std_m;
};

struct LatencyStats {
  std::size_t n = 0;
  std::optional<double> median_ms;
  std::optional<double> p95_ms;
  std::optional<double> mean_ms;
};

// The paper's target metrics over one set of frames.
struct TargetMetrics {
  std::size_t frames = 0;              // frames with the target in the evaluated area
  std::size_t detected = 0;            // of those, frames where an obstacle was associated with it
  std::optional<double> availability;  // detected / frames
  // Of the detected frames, those whose obstacle centre lay within 1 m (BEV) of the target's: a
  // detection the tight centre_1m criterion would also accept. availability_centre_1m =
  // centred_1m / frames (a box on one face only counts in availability, not here).
  std::size_t centred_1m = 0;
  std::optional<double> availability_centre_1m;
  OffsetStats x_loc, y_loc;  // estimate - ground truth, sensor x (forward) and y (left) [m]
  SizeStats length, width;   // estimated size of the associated obstacle [m]
};

struct RangeBinMetrics {
  double min_m = 0, max_m = 0;  // [min, max) of the target's horizontal range
  TargetMetrics m;
};

struct PrMetrics {
  std::string criterion;  // MatchCriterion::name()
  std::size_t tp = 0, fp = 0, fn = 0;
  std::optional<double> precision, recall, ap;
};

// Detection counts over the actors and obstacles of one scope (all, or inside the ROI).
struct CountMetrics {
  std::size_t hits = 0, misses = 0, false_positives = 0;  // gate association
  std::optional<double> precision, recall;
  std::vector<PrMetrics> pr;
  std::map<std::string, std::size_t> static_detections;  // per static class, not false positives
  // The false positives by the class of the nearest visible static object within
  // fp_near_static_m ("none": no static object that near): which part of the world they are.
  std::map<std::string, std::size_t> false_positives_near_static;
};

// Metrics of one detector against one ground truth (exact or RTK).
struct GtMetrics {
  TargetMetrics target;
  std::map<std::string, TargetMetrics> by_phase;
  std::vector<RangeBinMetrics> by_range;
  std::size_t hits = 0, misses = 0, false_positives = 0;  // all actors, gate association
  std::optional<double> precision, recall;                // from hits/misses/false_positives
  std::vector<PrMetrics> pr;
  OffsetStats yaw_error_rad;    // folded into (-pi/2, pi/2]; only detectors that give yaw
  std::size_t id_switches = 0;  // changes of the obstacle id associated with the target
  std::map<std::string, std::size_t> static_detections;  // all detections, per static class
  std::optional<CountMetrics> roi;                       // inside the ROI (frames with one)
  std::optional<TrackingMetrics> tracking;  // detectors with track ids; in the ROI when set
};

// RTK ground truth minus exact, and the detector against both, on the same frames.
struct RtkDecomposition {
  OffsetStats det_minus_exact_x, det_minus_exact_y;
  OffsetStats rtk_minus_exact_x, rtk_minus_exact_y;
  OffsetStats det_minus_rtk_x, det_minus_rtk_y;
};

struct DetectorMetrics {
  std::size_t frames = 0, failed_frames = 0;
  GtMetrics exact, rtk;
  LatencyStats frame_ms;
  std::map<std::string, LatencyStats> stage_ms;
  RtkDecomposition rtk_decomposition;
};

struct RunMetrics {
  std::size_t frames = 0;
  std::size_t warmup_frames = 0;  // of those, in the warm-up (latency only, not scored)
  std::size_t frames_with_target = 0, frames_with_rtk = 0;
  OffsetStats rtk_minus_exact_x, rtk_minus_exact_y;  // over every frame with both [m]
  std::optional<double> rtk_horizontal_rms_m;
  std::map<std::string, DetectorMetrics> detectors;
  MetricsConfig config;
  // The paper's findings beside this run (paper_findings.hpp); set by the runner for a scenario
  // with evaluation.paper_findings, absent from results.json otherwise.
  std::optional<std::vector<PaperFinding>> paper_findings;
};

// One (frame, detector) line of per_frame.csv; empty optionals are empty cells.
struct FrameRow {
  double t_s = 0;
  std::uint64_t frame = 0;
  std::string detector, phase;
  bool target_present = false, matched = false, matched_rtk = false, failed = false;
  std::optional<double> range_m, x_gt_m, y_gt_m, x_rtk_m, y_rtk_m, x_est_m, y_est_m;
  std::optional<double> l_est_m, w_est_m, l_gt_m, w_gt_m, yaw_est_rad, yaw_gt_rad;
  std::optional<int> track_id;
  std::size_t n_obstacles = 0;
};

// Accumulates frames; metrics() summarises whatever has been added (also nothing).
class Evaluator {
 public:
  explicit Evaluator(MetricsConfig config = {});
  ~Evaluator();
  Evaluator(const Evaluator&) = delete;
  Evaluator& operator=(const Evaluator&) = delete;

  void add(const EvalFrame& f);
  RunMetrics metrics() const;
  const std::vector<FrameRow>& rows() const { return rows_; }
  // The rows added since the last call, handed over (a long run streams them to per_frame.csv
  // with a PerFrameCsvWriter instead of keeping them all: docs/reliability.md, soak).
  std::vector<FrameRow> take_rows();

  struct State;  // accumulators, defined in metrics.cpp

 private:
  MetricsConfig config_;
  std::unique_ptr<State> state_;
  std::vector<FrameRow> rows_;
};

}  // namespace lb::eval
