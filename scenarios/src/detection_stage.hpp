#pragma once
// The detector and evaluation stage of the runner: every configured detector on every LiDAR
// frame (failures caught and recorded per frame), detections/NAME.jsonl, the exact ground truth
// (gt.csv), and the per-frame records the evaluation summarises.
#include <filesystem>
#include <lb/core/atomic_file.hpp>
#include <lb/detectors/detector.hpp>
#include <lb/eval/ground_truth.hpp>
#include <lb/eval/metrics.hpp>
#include <lb/eval/results.hpp>
#include <lb/scenarios/scenario.hpp>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace lb {

class DetectionStage {
 public:
  DetectionStage(const ScenarioConfig& cfg, const std::filesystem::path& run_dir);
  // One frame: ground truth, detectors, evaluation record. `actors` are the exact states at
  // the frame's end; `rtk_target_xy` the RTK reference of the target in the ego frame.
  void process(const LidarFrame& frame, const std::vector<ActorState>& actors,
               const std::string& phase, const std::optional<Eigen::Vector2d>& rtk_target_xy);
  // Commits gt.csv and the detections, and writes results.json, per_frame.csv and report.html.
  void finish(const std::string& config_text);
  std::size_t failed_frames() const { return failed_frames_; }

 private:
  struct Entry {
    std::string name;
    std::unique_ptr<Detector> detector;
    std::unique_ptr<AtomicOfstream> jsonl;
  };
  eval::DetectorFrame run_detector(Entry& e, const LidarFrame& frame);
  void maybe_snapshot(const LidarFrame& frame, const eval::EvalFrame& ef);

  const ScenarioConfig& cfg_;
  std::filesystem::path dir_;
  std::uint32_t ego_id_ = 0;
  std::vector<Entry> detectors_;
  std::unique_ptr<GtCsvWriter> gt_csv_;
  eval::Evaluator evaluator_;
  std::vector<eval::BevSnapshot> snapshots_;
  std::vector<std::string> snapshot_phases_;
  std::size_t failed_frames_ = 0;
};

}  // namespace lb
