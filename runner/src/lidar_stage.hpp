#pragma once
// The LiDAR stage of the runner: the Embree scene of the world and the vehicles, the scanner
// on the ego, and the optional frame files (PCD, KITTI .bin or a VLP-16 pcap); the frame
// index lidar_frames.json (offline evaluation, docs/offline_eval.md) and point_stats.json.
#include <filesystem>
#include <lb/core/atomic_file.hpp>
#include <lb/eval/point_stats.hpp>
#include <lb/scenarios/scenario.hpp>
#include <lb/sensors/lidar_scanner.hpp>
#include <lb/sensors/vlp16_pcap.hpp>
#include <lb/sim/ray_scene.hpp>
#include <lb/sim/track.hpp>
#include <lb/sim/track_roi.hpp>
#include <lb/sim/world.hpp>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "kitti_tracking.hpp"
#include "pose_history.hpp"

namespace lb {

class LidarStage {
 public:
  LidarStage(const ScenarioConfig& cfg, const Track& track, const std::filesystem::path& run_dir);
  // Casts every sweep whose end time has been simulated; returns the frames in time order.
  std::vector<LidarFrame> poll(double t_now_s, const PoseHistory& history);
  void finish();  // commits the capture, lidar_frames.json and point_stats.json
  double period_s() const { return scanner_.sweep_period_s(); }
  // The world's static objects (ids, classes, boxes): the static ground truth.
  const std::vector<StaticObject>& static_objects() const { return static_objects_; }

 private:
  LidarFrame cast(double t0_s, const PoseHistory& history);
  void write(const LidarFrame& frame);
  void index(const LidarFrame& frame, const PoseHistory& history);
  std::string index_document() const;  // lidar_frames.json with "frames": []

  const ScenarioConfig& cfg_;
  const Track& track_;
  std::filesystem::path run_dir_;
  size_t ego_index_ = 0, target_index_ = 0;
  std::filesystem::path frames_dir_;
  std::shared_ptr<RayDevice> device_;
  std::unique_ptr<RayScene> scene_;
  std::vector<StaticObject> static_objects_;
  std::optional<TrackRoi> drivable_;  // set when a detector has `roi: track`
  LidarScanner scanner_;
  std::unique_ptr<Vlp16PcapWriter> pcap_;
  std::unique_ptr<KittiTrackingWriter> tracking_;  // outputs.kitti_tracking
  long next_sweep_ = -1;                           // index k of the next sweep [k/f, (k+1)/f]
  std::uint64_t frames_ = 0;
  // lidar_frames.json, its "frames" entries streamed as frames come (a long run keeps none);
  // index_tail_ is what follows the array in the document.
  std::unique_ptr<AtomicOfstream> index_;
  std::string index_tail_;
  eval::PointStats point_stats_;
};

}  // namespace lb
