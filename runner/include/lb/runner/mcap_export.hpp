#pragma once
// A run folder as a ROS 2 bag in MCAP (`lidarbench export mcap`, outputs.mcap; docs/ros2.md):
// the exported clouds, the ego and every vehicle in /tf, the mount in /tf_static, the ground
// truth and each detector's boxes as MarkerArrays, the RTK receivers as NavSatFix and each
// detector's target position error. Log times are the simulated time, so the same run gives a
// byte-identical file.
#include <cstdint>
#include <filesystem>
#include <lb/sensors/mcap.hpp>
#include <map>
#include <string>

namespace lb {

// Topics and frames, as Autoware names them.
inline constexpr const char* kMcapCloudTopic = "/sensing/lidar/top/pointcloud_raw";
inline constexpr const char* kMcapMapFrame = "map";
inline constexpr const char* kMcapBaseFrame = "base_link";      // the ego's footprint centre
inline constexpr const char* kMcapLidarFrame = "velodyne_top";  // the LiDAR's optical centre

struct McapExportOptions {
  std::filesystem::path run_dir;
  std::filesystem::path out_file;          // "" = RUN_DIR/run.mcap
  std::size_t chunk_size_bytes = 1 << 20;  // uncompressed bytes a chunk holds [bytes]
  McapCompression compression = McapCompression::kZstd;
  bool progress = true;  // a progress line on a terminal
};

struct McapExportSummary {
  std::filesystem::path out_file;
  std::size_t frames = 0;                         // clouds written
  std::map<std::string, std::uint64_t> messages;  // by topic
  std::uint64_t bytes = 0;
};

// ConfigError (file, line, field) for a run folder it cannot read (no lidar_frames.json, a
// malformed gt.csv or detections line, a missing frame file); nothing is written then. The file
// is written under a temporary name and renamed when complete.
McapExportSummary export_mcap(const McapExportOptions& options);

}  // namespace lb
