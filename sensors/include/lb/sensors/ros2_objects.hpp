#pragma once
// Autoware's object messages in CDR, as they travel in a ros2 bag (ros2_msgs.hpp for the
// encoding): what Autoware's LiDAR detectors publish, and what lidarbench writes of its own
// detectors (docs/ros2.md). Field order and types from the .msg definitions:
//   autoware_perception_msgs (github.com/autowarefoundation/autoware_msgs): DetectedObjects,
//     DetectedObject, ObjectClassification, DetectedObjectKinematics, Shape;
//   autoware_auto_perception_msgs (github.com/tier4/autoware_auto_msgs, the older name used by
//     Autoware Universe until 2024): the same layout under the other package name;
//   tier4_perception_msgs (github.com/tier4/tier4_autoware_msgs): DetectedObjectsWithFeature,
//     DetectedObjectWithFeature (an autoware_perception_msgs/DetectedObject and a Feature),
//     Feature (the cluster's PointCloud2 and a sensor_msgs/RegionOfInterest).
#include <array>
#include <cstdint>
#include <lb/sensors/ros2_msgs.hpp>
#include <string>
#include <vector>

namespace lb::ros2 {

struct Point32 {  // geometry_msgs/Point32
  float x = 0, y = 0, z = 0;
};

struct ObjectClassification {  // autoware_perception_msgs/ObjectClassification
  enum Label : std::uint8_t {
    kUnknown = 0,
    kCar = 1,
    kTruck = 2,
    kBus = 3,
    kTrailer = 4,
    kMotorcycle = 5,
    kBicycle = 6,
    kPedestrian = 7
  };
  std::uint8_t label = kUnknown;
  float probability = 0;  // 0..1
};

struct DetectedObjectKinematics {  // autoware_perception_msgs/DetectedObjectKinematics
  enum Orientation : std::uint8_t { kUnavailable = 0, kSignUnknown = 1, kAvailable = 2 };
  Vector3 position;  // pose_with_covariance.pose.position [m]
  Quaternion orientation;
  std::array<double, 36> pose_covariance{};  // row-major x y z roll pitch yaw
  bool has_position_covariance = false;
  std::uint8_t orientation_availability = kUnavailable;
  Vector3 linear, angular;                    // twist_with_covariance.twist [m/s], [rad/s]
  std::array<double, 36> twist_covariance{};  // row-major
  bool has_twist = false;
  bool has_twist_covariance = false;
};

struct Shape {  // autoware_perception_msgs/Shape
  enum Type : std::uint8_t { kBoundingBox = 0, kCylinder = 1, kPolygon = 2 };
  std::uint8_t type = kBoundingBox;
  std::vector<Point32> footprint;  // POLYGON: the outline in the object's frame [m]
  Vector3 dimensions;              // x length (diameter of a CYLINDER), y width, z height [m]
};

struct DetectedObject {             // autoware_perception_msgs/DetectedObject
  float existence_probability = 0;  // 0..1
  std::vector<ObjectClassification> classification;
  DetectedObjectKinematics kinematics;
  Shape shape;
};

struct DetectedObjects {  // autoware_perception_msgs/DetectedObjects
  Header header;
  std::vector<DetectedObject> objects;
};

struct RegionOfInterest {                                           // sensor_msgs/RegionOfInterest
  std::uint32_t x_offset = 0, y_offset = 0, height = 0, width = 0;  // [px]
  bool do_rectify = false;
};

struct DetectedObjectWithFeature {  // tier4_perception_msgs/DetectedObjectWithFeature
  DetectedObject object;
  PointCloud2 cluster;   // feature.cluster: the object's points (euclidean_cluster)
  RegionOfInterest roi;  // feature.roi: its image box (camera detectors)
};

struct DetectedObjectsWithFeature {  // tier4_perception_msgs/DetectedObjectsWithFeature
  Header header;
  std::vector<DetectedObjectWithFeature> feature_objects;
};

// CDR with its encapsulation header. The autoware_auto_perception_msgs type has the same bytes.
std::string encode(const DetectedObjects& m);
std::string encode(const DetectedObjectsWithFeature& m);
// std::invalid_argument naming the message type and what is wrong (truncated, big-endian CDR).
DetectedObjects decode_detected_objects(const std::string& cdr);
DetectedObjectsWithFeature decode_detected_objects_with_feature(const std::string& cdr);

// The older package's name of DetectedObjects (Autoware Universe until 2024): the same bytes.
inline constexpr const char* kAutoDetectedObjectsName =
    "autoware_auto_perception_msgs/msg/DetectedObjects";

// The ros2msg schemas (name and definition; ros2_schemas.cpp).
MessageType detected_objects_type();               // autoware_perception_msgs/msg/DetectedObjects
MessageType detected_objects_with_feature_type();  // tier4_perception_msgs/msg/...WithFeature

}  // namespace lb::ros2
