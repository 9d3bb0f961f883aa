#pragma once
// The detector and evaluation stage of the runner: every configured detector on every LiDAR
// frame (failures caught and recorded per frame), detections/NAME.jsonl, the exact ground truth
// (gt.csv), the per-frame records the evaluation summarises, and the per-frame checkpoint that
// lets a stopped run be resumed (checkpoint.hpp).
#include <filesystem>
#include <lb/core/atomic_file.hpp>
#include <lb/detectors/detector.hpp>
#include <lb/eval/ground_truth.hpp>
#include <lb/eval/metrics.hpp>
#include <lb/eval/results.hpp>
#include <lb/scenarios/scenario.hpp>
#include <lb/sim/track_roi.hpp>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "checkpoint.hpp"
#include "detector_lanes.hpp"
#include "static_gt.hpp"

namespace lb {

class DetectionStage {
 public:
  // `restored`: the detector outputs of frames 0..n-1 from an earlier attempt (empty for a
  // fresh run); `checkpoint_frames`: frames per checkpoint chunk (0 = no checkpoint).
  // `track`: for the evaluation ROI (cfg.roi); must outlive the stage. `parallel`: each
  // detector on a thread of its own (DetectorLanes), the frame's detectors side by side and
  // while the caller goes on; false: one after the other inside process(). The outputs are the
  // same either way.
  DetectionStage(const ScenarioConfig& cfg, const Track& track,
                 const std::filesystem::path& run_dir, RestoredCheckpoint restored = {},
                 std::size_t checkpoint_frames = 0, bool parallel = false);
  ~DetectionStage();
  // One frame: ground truth, detectors, evaluation record. `actors` are the exact states at
  // the frame's end; `rtk_target_xy` the RTK reference of the target in the ego frame. In
  // parallel mode the frame's detectors are started and the frame is evaluated on the next
  // call (or by drain()), after the previous frame's: every output is written in frame order.
  void process(LidarFrame frame, const std::vector<ActorState>& actors, const std::string& phase,
               const std::optional<Eigen::Vector2d>& rtk_target_xy);
  // Waits for the frame in flight (parallel mode) and evaluates it; flush_checkpoint() and
  // finish() call it first.
  void drain();
  // The world's static objects: from now on gt_static*.csv and the static ground truth of the
  // evaluation (a run without a LiDAR has none). `objects` must outlive the stage.
  void set_static_objects(const std::vector<StaticObject>& objects);
  // Writes the buffered checkpoint frames (on a stop).
  void flush_checkpoint();
  // Commits gt.csv and the detections, and writes results.json (with each detector's
  // failed_frame_indices), per_frame.csv and report.html.
  void finish(const std::string& config_text);
  std::size_t failed_frames() const { return failed_frames_; }
  std::size_t restored_frames() const { return restored_.frames.size(); }
  // Wall time each detector spent in this process so far [s] (restored frames cost none).
  // Side by side these overlap each other and the caller's work.
  const std::map<std::string, double>& detector_wall_s() const { return detector_wall_s_; }
  // The calling thread's wall time in the detectors [s]: their detect() calls (serial) or its
  // waits for the lanes (parallel); the rest of its time in the stage is the evaluation.
  double detection_wall_s() const { return detection_wall_s_; }
  // The precision each built-in FCNN detector runs at ("fp32", "bf16"): what `precision: auto`
  // resolved to on this machine (run.json "fcnn_precision").
  std::map<std::string, std::string> fcnn_precisions() const;

 private:
  struct Entry {
    std::string name;
    bool stateful = true;  // carries state (Detector::carries_state): replayed on resume, and
                           // its obstacle ids are track ids (tracking metrics)
    std::unique_ptr<Detector> detector;
    std::unique_ptr<AtomicOfstream> jsonl;
    std::vector<std::uint64_t> failed_indices;
  };
  // A frame between its detectors and its evaluation.
  struct InFlight {
    LidarFrame frame;
    eval::EvalFrame ef;                        // ground truth, phase, RTK; detections below
    std::vector<eval::DetectorFrame> results;  // per detector, in detectors_ order
    std::vector<double> wall_s;                // each detector's wall time on the frame [s]
  };
  void detect(InFlight& f, std::size_t i);  // detector i on f (a lane, or the caller)
  void complete(InFlight& f);               // detections recorded, the frame evaluated
  eval::DetectorFrame run_detector(Entry& e, const LidarFrame& frame);
  eval::DetectorFrame restore_or_run(Entry& e, const LidarFrame& frame);
  void record(Entry& e, const LidarFrame& frame, const eval::DetectorFrame& d);
  void maybe_snapshot(const LidarFrame& frame, const eval::EvalFrame& ef);
  void add_failed_indices() const;

  const ScenarioConfig& cfg_;
  std::filesystem::path dir_;
  std::uint32_t ego_id_ = 0;
  std::optional<TrackRoi> roi_;  // the evaluation ROI (none with evaluation.roi.kind none)
  std::vector<Entry> detectors_;
  std::unique_ptr<GtCsvWriter> gt_csv_;
  std::unique_ptr<StaticGtWriter> static_gt_;
  eval::Evaluator evaluator_;
  std::unique_ptr<eval::PerFrameCsvWriter> per_frame_;  // rows streamed as frames come
  std::unique_ptr<AtomicOfstream> timings_;  // timings.csv: the wall-clock figures, apart
  std::vector<eval::BevSnapshot> snapshots_;
  std::vector<std::string> snapshot_phases_;
  std::size_t failed_frames_ = 0;
  std::map<std::string, double> detector_wall_s_;
  RestoredCheckpoint restored_;
  std::unique_ptr<CheckpointWriter> checkpoint_;
  std::optional<InFlight> in_flight_;     // parallel: the frame on the lanes
  std::unique_ptr<DetectorLanes> lanes_;  // parallel: one thread per detector
  double detection_wall_s_ = 0.0;
};

}  // namespace lb
