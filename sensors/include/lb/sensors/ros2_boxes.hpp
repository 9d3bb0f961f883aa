#pragma once
// lidarbench's boxes and Autoware's DetectedObject (sensors' ros2_objects.hpp), both ways:
// read by `eval --format mcap` (offline_eval/src/mcap_detections.cpp), written by the MCAP export
// (runner/src/mcap_export_inputs.cpp). docs/ros2.md has the rules.
#include <lb/core/types.hpp>
#include <lb/sensors/ros2_objects.hpp>

namespace lb::ros2 {

// The rotation's yaw about +z [rad] (ZYX Euler angles).
double yaw_of(const ros2::Quaternion& q);

// The box of a DetectedObject, in the message's frame: centre = pose position; yaw from the
// orientation unless orientation_availability is UNAVAILABLE with no orientation (identity);
// size = dimensions (BOUNDING_BOX), diameter x diameter x height (CYLINDER), or the
// footprint's extent in the object's frame and the dimensions' height (POLYGON, the centre
// moved to the extent's middle). A DetectedObjectWithFeature without size (euclidean_cluster's
// clusters) takes the extent of its `cluster` points. confidence = existence_probability, class
// = the most probable classification. std::invalid_argument naming the field when unusable.
Obstacle obstacle_of(const ros2::DetectedObject& o, const ros2::PointCloud2* cluster);

// An obstacle of the sensor frame as Autoware's detectors publish it: in base_link (moved by
// T_vehicle_sensor), BOUNDING_BOX, existence_probability = confidence, one classification of
// probability 1, orientation SIGN_UNKNOWN (lidarbench's yaw is a box axis) or, without a yaw,
// UNAVAILABLE with the identity.
ros2::DetectedObject detected_object_of(const Obstacle& o, const Pose& T_vehicle_sensor);

}  // namespace lb::ros2
