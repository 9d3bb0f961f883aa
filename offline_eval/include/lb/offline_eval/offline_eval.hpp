#pragma once
// Offline evaluation (`lidarbench eval`, docs/offline_eval.md): detections that an external
// program made from a simulated run's exported frames (run_dir/frames/NNNNNN.{pcd,bin}) are
// scored with the same Evaluator, metrics and report as the in-process detectors.
// The run folder's frames come from lb/runner/run_frames.hpp.
#include <cstdint>
#include <filesystem>
#include <lb/core/types.hpp>
#include <lb/eval/metrics.hpp>
#include <lb/runner/run_frames.hpp>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace lb {

// kKitti: one NNNNNN.txt per frame, KITTI label_2 line layout with the box in the LiDAR frame:
//   type truncated occluded alpha bbox_l bbox_t bbox_r bbox_b h w l x y z yaw [score]
//   (x y z: bottom centre of the box in the sensor frame, x forward, y left, z up [m];
//   yaw about +z from +x [rad], "nan" = unknown; truncated .. bbox ignored; score 0..1).
// kCsv: one file, header frame,id,x_m,y_m,z_m,length_m,width_m,height_m,yaw_rad,class,confidence
//   (box centre in the sensor frame; empty yaw = unknown, empty confidence = 1).
// kMcap: a ROS 2 bag; the messages of one topic, by the channel's schema name: Autoware's
//   autoware_perception_msgs/msg/DetectedObjects (also autoware_auto_perception_msgs', and
//   tier4_perception_msgs/msg/DetectedObjectsWithFeature), each object a box (pose position,
//   yaw, dimensions or the footprint's extent, existence_probability, the most probable class),
//   or visualization_msgs/msg/MarkerArray CUBE markers (action ADD; pose = centre and yaw,
//   scale = length width height). In the LiDAR frame or base_link (moved by the run's mount);
//   each message the frame whose sweep start (DetectedObjects: Autoware stamps the cloud's
//   stamp) or end (MarkerArray) is its header stamp, within 1 ms (docs/ros2.md).
enum class DetectionsFormat { kKitti, kCsv, kMcap };
const char* to_string(DetectionsFormat f);
std::optional<DetectionsFormat> detections_format_from_string(const std::string& s);

struct ExternalDetections {
  // Obstacles by frame index, in file order. kCsv: keyed by the frame column; kKitti (one file
  // is one frame): everything under key 0, read_detections() re-keys by the file name.
  std::map<std::uint64_t, std::vector<Obstacle>> by_frame;
  std::size_t n_obstacles = 0;
  struct Origin {
    std::string file;
    int line = 0;  // 1-based line of the frame's first obstacle (0: the whole file)
  };
  std::map<std::uint64_t, Origin> origin;  // where each frame's entries came from, for errors
};

// Parses one detections file's text. `file_label` names it in errors. Throws ConfigError
// (file_label, 1-based line, field) on any bad line; never crashes on arbitrary bytes.
ExternalDetections read_detections_text(const std::string& text, const std::string& file_label,
                                        DetectionsFormat format);

// Reads a file (kCsv) or a folder: kKitti NNNNNN.txt files (other extensions ignored; a .txt
// whose name is not a number is an error), kCsv DIR/detections.csv.
ExternalDetections read_detections(const std::filesystem::path& path, DetectionsFormat format);

// kMcap detections of `topic` matched to the run's frames. ConfigError naming the bag and the
// field (--topic, a message) for a missing topic, another type (the supported ones named), a
// truncated message, an unusable box, an unknown frame id or a stamp that is no frame of the run.
ExternalDetections read_mcap_detections(const std::filesystem::path& bag, const std::string& topic,
                                        const RunFrames& rf);

struct OfflineEvalOptions {
  std::filesystem::path run_dir;
  std::filesystem::path detections;  // folder (kitti), file / folder (csv), bag (mcap)
  std::string topic;                 // mcap: the topic of DetectedObjects or MarkerArray
  std::string name = "mine";         // detector name in results.json, [A-Za-z0-9_.-]+
  DetectionsFormat format = DetectionsFormat::kKitti;
  std::filesystem::path out_dir;  // "" = run_dir/offline/NAME
  eval::MetricsConfig metrics;    // the runner's defaults; warmup_s comes from the run
};

struct OfflineEvalSummary {
  std::size_t frames = 0;                  // frames of the run
  std::size_t frames_with_detections = 0;  // frames with at least one obstacle
  std::size_t obstacles = 0;
  std::filesystem::path out_dir;
  eval::RunMetrics metrics;
};

// Validates everything first, then writes results.json, per_frame.csv, report_data.json,
// report.html and offline_eval.json into a temporary folder renamed to out_dir when complete
// (nothing is left on error). out_dir must not exist, be empty, or hold an earlier offline
// evaluation (offline_eval.json), which is replaced.
OfflineEvalSummary run_offline_eval(const OfflineEvalOptions& options);

}  // namespace lb
