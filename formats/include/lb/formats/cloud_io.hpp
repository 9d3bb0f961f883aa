#pragma once
// Point-cloud files of LidarFrames: binary PCD (via PCL; fields x y z intensity ring time as
// velodyne_pointcloud's PointXYZIRT, plus the ground-truth labels actor_id material object_id of a
// simulated frame) and KITTI .bin (float32 x y z intensity).
// Writers are atomic; readers throw ConfigError naming the file for malformed input.
#include <cstdint>
#include <filesystem>
#include <lb/core/types.hpp>
#include <vector>

namespace lb {

// Which fields write_pcd writes beyond x y z intensity ring time.
struct PcdFields {
  bool ground_truth = true;  // actor_id material object_id: the simulator's labels
  std::vector<std::uint16_t>
      laser_of_ring;  // non-empty: a laser_id field (firing-order id) by ring
};

// Binary PCD readable by pcl_viewer. `time` is seconds since the sweep's first firing.
void write_pcd(const LidarFrame& frame, const std::filesystem::path& path,
               const PcdFields& fields = {});
// Reads any PCD with x y z; intensity, ring, time, actor_id, material are optional (0 if absent).
LidarFrame read_pcd(const std::filesystem::path& path);
// ConfigError (file, line, field) for a PCD header that is not v0.7-shaped: unknown keys,
// FIELDS/SIZE/TYPE/COUNT of different lengths, WIDTH/HEIGHT/POINTS not whole numbers, no DATA.
// Run it before read_pcd on a file from outside (PCL's reader crashes on some bad headers);
// `lidarbench detect` runs it on every .pcd input.
void check_pcd_header(const std::filesystem::path& file);

// KITTI velodyne format: 16 bytes per point, x y z [m] and intensity scaled to 0..1 (/255).
void write_kitti_bin(const LidarFrame& frame, const std::filesystem::path& path);
// Rejects a size that is not a multiple of 16 bytes; intensity back to 0..255.
LidarFrame read_kitti_bin(const std::filesystem::path& path);

}  // namespace lb
