#pragma once
// A run folder's frames read back (`lidarbench eval`, the MCAP export): what the runner gave
// the Evaluator, without detections. From lidar_frames.json (every LiDAR frame: index, sweep
// times, phase; ego and target names; the mount), gt.csv (exact boxes in the sensor frame per
// frame), and gnss.csv (RTK epochs; the target's RTK position per frame via eq. 1, as the
// runner does).
#include <filesystem>
#include <lb/core/types.hpp>
#include <lb/eval/metrics.hpp>
#include <string>
#include <vector>

namespace lb {

// The run folder's per-frame context: what the runner gave the Evaluator, without detections.
struct RunFrames {
  std::string ego, target;
  std::string frames_format;  // pcd | bin | pcap | none
  SensorMount mount;
  std::vector<eval::EvalFrame> frames;  // in frame order; detections empty
  struct Sweep {
    double t_start_s = 0.0, t_end_s = 0.0;  // simulation time [s]
    Pose T_world_sensor_end = Pose::Identity();
  };
  std::vector<Sweep> sweeps;  // parallel to frames: what an exported frame file lacks
  // How the run scored (lidar_frames.json "evaluation"; absent in runs made before it): its
  // warm-up, and its ROI (the track's, with this margin) when roi_track.
  double warmup_s = 0.0;
  bool roi_track = false;
  double roi_margin_m = 1.0;
  std::string track;
};
// ConfigError (file, line, field) when lidar_frames.json or gt.csv is missing or malformed,
// or gnss.csv is malformed (a missing gnss.csv means no RTK ground truth).
RunFrames load_run_frames(const std::filesystem::path& run_dir);

}  // namespace lb
