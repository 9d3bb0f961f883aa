// lidarbench's boxes and Autoware's DetectedObject (offline_eval_objects.hpp).
#include <lb/sensors/ros2_boxes.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace lb::ros2 {
namespace {

using ros2::ObjectClassification;

// Autoware's labels (autoware_perception_msgs/msg/ObjectClassification.msg) as lidarbench's
// classes; ANIMAL, HAZARD, OVER_DRIVABLE, UNDER_DRIVABLE and unknown numbers are kUnknown.
ObjectClass class_of_label(std::uint8_t label) {
  switch (label) {
    case ObjectClassification::kCar:
      return ObjectClass::kSmallMotor;
    case ObjectClassification::kTruck:
    case ObjectClassification::kBus:
    case ObjectClassification::kTrailer:
      return ObjectClass::kBigMotor;
    case ObjectClassification::kMotorcycle:
    case ObjectClassification::kBicycle:
      return ObjectClass::kNonMotor;
    case ObjectClassification::kPedestrian:
      return ObjectClass::kPedestrian;
    default:
      return ObjectClass::kUnknown;
  }
}

std::uint8_t label_of_class(ObjectClass c) {
  switch (c) {
    case ObjectClass::kSmallMotor:
      return ObjectClassification::kCar;
    case ObjectClass::kBigMotor:
      return ObjectClassification::kTruck;
    case ObjectClass::kNonMotor:
      return ObjectClassification::kBicycle;
    case ObjectClass::kPedestrian:
      return ObjectClassification::kPedestrian;
    default:
      return ObjectClassification::kUnknown;
  }
}

[[noreturn]] void bad(const std::string& field, const std::string& why) {
  throw std::invalid_argument(field + ": " + why);
}

double finite(double v, const char* field) {
  if (!std::isfinite(v)) bad(field, "not a finite number");
  return v;
}

struct Extent {
  double lo_x = std::numeric_limits<double>::infinity(), hi_x = -lo_x;
  double lo_y = lo_x, hi_y = -lo_x, lo_z = lo_x, hi_z = -lo_x;
  void add(double x, double y, double z) {
    lo_x = std::min(lo_x, x), hi_x = std::max(hi_x, x);
    lo_y = std::min(lo_y, y), hi_y = std::max(hi_y, y);
    lo_z = std::min(lo_z, z), hi_z = std::max(hi_z, z);
  }
  bool empty() const { return lo_x > hi_x; }
};

// The footprint's extent in the object's frame: size and the centre moved to its middle.
void polygon_box(const ros2::DetectedObject& d, Obstacle& o) {
  Extent e;
  for (const ros2::Point32& p : d.shape.footprint) e.add(p.x, p.y, 0.0);
  if (e.empty()) bad("shape.footprint", "a POLYGON without points");
  o.length_m = finite(e.hi_x - e.lo_x, "shape.footprint");
  o.width_m = finite(e.hi_y - e.lo_y, "shape.footprint");
  const ros2::Quaternion& q = d.kinematics.orientation;
  const Eigen::Quaterniond r(q.w, q.x, q.y, q.z);
  if (r.norm() > 0)
    o.centre += r.normalized() * Eigen::Vector3d((e.lo_x + e.hi_x) / 2, (e.lo_y + e.hi_y) / 2, 0);
}

// euclidean_cluster's objects carry their points and no size: the points' axis-aligned extent.
void cluster_box(const ros2::PointCloud2& cluster, Obstacle& o) {
  Extent e;
  for (const LidarPoint& p : ros2::from_point_cloud2(cluster).points) e.add(p.x, p.y, p.z);
  if (e.empty()) return;  // no points either: a box without size, as published
  o.centre = {(e.lo_x + e.hi_x) / 2, (e.lo_y + e.hi_y) / 2, (e.lo_z + e.hi_z) / 2};
  o.length_m = e.hi_x - e.lo_x;
  o.width_m = e.hi_y - e.lo_y;
  o.height_m = e.hi_z - e.lo_z;
  o.yaw_rad.reset();
}

}  // namespace

double yaw_of(const ros2::Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

Obstacle obstacle_of(const ros2::DetectedObject& d, const ros2::PointCloud2* cluster) {
  Obstacle o;
  const ros2::DetectedObjectKinematics& k = d.kinematics;
  o.centre = {finite(k.position.x, "position.x"), finite(k.position.y, "position.y"),
              finite(k.position.z, "position.z")};
  const ros2::Quaternion& q = k.orientation;
  const bool no_orientation = q.x == 0 && q.y == 0 && q.z == 0 && q.w == 1;
  if (k.orientation_availability != ros2::DetectedObjectKinematics::kUnavailable || !no_orientation)
    o.yaw_rad = finite(yaw_of(q), "orientation");
  const ros2::Vector3& dim = d.shape.dimensions;
  o.height_m = finite(dim.z, "shape.dimensions.z");
  switch (d.shape.type) {
    case ros2::Shape::kBoundingBox:
      o.length_m = finite(dim.x, "shape.dimensions.x");
      o.width_m = finite(dim.y, "shape.dimensions.y");
      break;
    case ros2::Shape::kCylinder:
      o.length_m = o.width_m = finite(dim.x, "shape.dimensions.x");
      break;
    case ros2::Shape::kPolygon:
      polygon_box(d, o);
      break;
    default:
      bad("shape.type", std::to_string(d.shape.type) +
                            ": 0 (BOUNDING_BOX), 1 (CYLINDER) or 2 (POLYGON) expected");
  }
  if (o.length_m < 0 || o.width_m < 0 || o.height_m < 0) bad("shape.dimensions", "negative");
  if (cluster && o.length_m == 0 && o.width_m == 0) cluster_box(*cluster, o);
  const float p = d.existence_probability;
  if (!(p >= 0.0f && p <= 1.0f)) bad("existence_probability", std::to_string(p) + " not in [0, 1]");
  o.confidence = p;
  const ObjectClassification* best = nullptr;
  for (const ObjectClassification& c : d.classification)
    if (!best || c.probability > best->probability) best = &c;
  if (best) o.cls = class_of_label(best->label);
  return o;
}

ros2::DetectedObject detected_object_of(const Obstacle& o, const Pose& T_vehicle_sensor) {
  ros2::DetectedObject d;
  d.existence_probability = static_cast<float>(o.confidence);
  d.classification = {{label_of_class(o.cls), 1.0f}};
  ros2::DetectedObjectKinematics& k = d.kinematics;
  const Eigen::Vector3d c = T_vehicle_sensor * o.centre;
  k.position = {c.x(), c.y(), c.z()};
  if (o.yaw_rad) {
    const Eigen::Matrix3d r = T_vehicle_sensor.rotation();
    const double yaw = *o.yaw_rad + std::atan2(r(1, 0), r(0, 0));
    k.orientation = {0, 0, std::sin(yaw / 2), std::cos(yaw / 2)};
    k.orientation_availability = ros2::DetectedObjectKinematics::kSignUnknown;
  }
  const Eigen::Vector3d v =
      T_vehicle_sensor.rotation() * Eigen::Vector3d(o.velocity_mps.x(), o.velocity_mps.y(), 0);
  k.linear = {v.x(), v.y(), v.z()};
  k.has_twist = !o.velocity_mps.isZero(0.0);
  d.shape.type = ros2::Shape::kBoundingBox;
  d.shape.dimensions = {o.length_m, o.width_m, o.height_m};
  return d;
}

}  // namespace lb::ros2
