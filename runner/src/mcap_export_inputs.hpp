#pragma once
// The run folder's files as ROS 2 messages for the MCAP export (mcap_export.cpp): everything but
// the clouds, which are read frame by frame. Each reader throws ConfigError naming the file, the
// line and the field on malformed input.
#include <cstdint>
#include <filesystem>
#include <lb/runner/run_frames.hpp>
#include <lb/sensors/ros2_msgs.hpp>
#include <string>
#include <vector>

namespace lb::detail {

struct BagMessage {
  std::uint64_t log_ns = 0;  // simulated time the message is logged at [ns]
  std::string topic;
  ros2::MessageType (*type)() = nullptr;  // its schema
  std::string data;                       // CDR
};

// A ROS name token: letters, digits and '_' (anything else becomes '_'; a leading digit gets
// a '_' before it).
std::string ros_token(const std::string& name);

// /tf from trajectories.csv: per tick map -> base_link (the ego) and map -> NAME (every other
// vehicle). None when the file is absent.
std::vector<BagMessage> tf_messages(const std::filesystem::path& file, const std::string& ego);
// /tf_static: base_link -> the LiDAR frame (the mount), at time 0.
BagMessage tf_static_message(const SensorMount& mount);
// /perception/ground_truth/markers: per frame DELETEALL, then a CUBE per actor (sensor frame).
std::vector<BagMessage> ground_truth_markers(const RunFrames& rf);
// From every detections/NAME.jsonl (sorted by name), for each frame of the run:
// /perception/NAME/markers (sensor frame; empty frames only their DELETEALL) and
// /perception/NAME/objects (autoware_perception_msgs/msg/DetectedObjects in base_link, stamped
// at the sweep start as Autoware's detectors stamp theirs), both logged at the sweep end.
std::vector<BagMessage> detector_messages(const std::filesystem::path& run_dir,
                                          const RunFrames& rf);
// /sensing/gnss/VEHICLE/nav_sat_fix from gnss.csv (logged at the output time, stamped at the
// epoch). None when the file is absent.
std::vector<BagMessage> gnss_fixes(const std::filesystem::path& file, const std::string& ego);
// /perception/NAME/target_error (Vector3Stamped: x_est - x_gt, y_est - y_gt in the sensor
// frame [m]) for the matched frames of per_frame.csv. None when the file is absent.
std::vector<BagMessage> target_errors(const std::filesystem::path& file);

}  // namespace lb::detail
