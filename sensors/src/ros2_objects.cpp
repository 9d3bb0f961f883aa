// CDR of Autoware's object messages (ros2_objects.hpp), field by field in .msg order:
// DetectedObject = float32 existence_probability, ObjectClassification[] classification
// {uint8 label, float32 probability}, DetectedObjectKinematics kinematics
// {geometry_msgs/PoseWithCovariance, bool has_position_covariance, uint8
// orientation_availability, geometry_msgs/TwistWithCovariance, bool has_twist, bool
// has_twist_covariance}, Shape shape {uint8 type, geometry_msgs/Polygon footprint,
// geometry_msgs/Vector3 dimensions}.
#include <lb/sensors/ros2_objects.hpp>

#include "ros2_common.hpp"

namespace lb::ros2 {
namespace {
using detail::get_header;
using detail::get_point_cloud2;
using detail::get_quaternion;
using detail::get_vector3;
using detail::put;
using detail::Reader;
using detail::Writer;

// The smallest encoding of one DetectedObject without padding: 4 + 4 (no classification) +
// 56 + 288 (pose, covariance) + 2 + 48 + 288 (twist, covariance) + 2 + 1 + 4 (no footprint) + 24.
constexpr std::size_t kMinObjectBytes = 721;

void put(Writer& w, const std::array<double, 36>& a) {
  for (double v : a) w.put(v);  // float64[36]: a fixed array, no count
}
std::array<double, 36> get_covariance(Reader& r) {
  std::array<double, 36> a{};
  for (double& v : a) v = r.get<double>();
  return a;
}

void put(Writer& w, const DetectedObject& o) {
  w.put(o.existence_probability).count(o.classification.size());
  for (const ObjectClassification& c : o.classification) w.put(c.label).put(c.probability);
  const DetectedObjectKinematics& k = o.kinematics;
  put(w, k.position);
  put(w, k.orientation);
  put(w, k.pose_covariance);
  w.put<std::uint8_t>(k.has_position_covariance).put(k.orientation_availability);
  put(w, k.linear);
  put(w, k.angular);
  put(w, k.twist_covariance);
  w.put<std::uint8_t>(k.has_twist).put<std::uint8_t>(k.has_twist_covariance);
  w.put(o.shape.type).count(o.shape.footprint.size());
  for (const Point32& p : o.shape.footprint) w.put(p.x).put(p.y).put(p.z);
  put(w, o.shape.dimensions);
}

DetectedObject get_object(Reader& r) {
  DetectedObject o;
  o.existence_probability = r.get<float>();
  for (std::size_t i = 0, n = r.count(5); i < n; ++i) {
    ObjectClassification c;
    c.label = r.get<std::uint8_t>();
    c.probability = r.get<float>();
    o.classification.push_back(c);
  }
  DetectedObjectKinematics& k = o.kinematics;
  k.position = get_vector3(r);
  k.orientation = get_quaternion(r);
  k.pose_covariance = get_covariance(r);
  k.has_position_covariance = r.get<std::uint8_t>() != 0;
  k.orientation_availability = r.get<std::uint8_t>();
  k.linear = get_vector3(r);
  k.angular = get_vector3(r);
  k.twist_covariance = get_covariance(r);
  k.has_twist = r.get<std::uint8_t>() != 0;
  k.has_twist_covariance = r.get<std::uint8_t>() != 0;
  o.shape.type = r.get<std::uint8_t>();
  for (std::size_t i = 0, n = r.count(12); i < n; ++i) {
    Point32 p;
    p.x = r.get<float>();
    p.y = r.get<float>();
    p.z = r.get<float>();
    o.shape.footprint.push_back(p);
  }
  o.shape.dimensions = get_vector3(r);
  return o;
}

}  // namespace

std::string encode(const DetectedObjects& m) {
  Writer w;
  put(w, m.header);
  w.count(m.objects.size());
  for (const DetectedObject& o : m.objects) put(w, o);
  return w.take();
}

DetectedObjects decode_detected_objects(const std::string& cdr) {
  Reader r(cdr, "autoware_perception_msgs/msg/DetectedObjects");
  DetectedObjects m;
  m.header = get_header(r);
  for (std::size_t i = 0, n = r.count(kMinObjectBytes); i < n; ++i)
    m.objects.push_back(get_object(r));
  return m;
}

std::string encode(const DetectedObjectsWithFeature& m) {
  Writer w;
  put(w, m.header);
  w.count(m.feature_objects.size());
  for (const DetectedObjectWithFeature& f : m.feature_objects) {
    put(w, f.object);
    put(w, f.cluster);
    w.put(f.roi.x_offset).put(f.roi.y_offset).put(f.roi.height).put(f.roi.width);
    w.put<std::uint8_t>(f.roi.do_rectify);
  }
  return w.take();
}

DetectedObjectsWithFeature decode_detected_objects_with_feature(const std::string& cdr) {
  Reader r(cdr, "tier4_perception_msgs/msg/DetectedObjectsWithFeature");
  DetectedObjectsWithFeature m;
  m.header = get_header(r);
  for (std::size_t i = 0, n = r.count(kMinObjectBytes); i < n; ++i) {
    DetectedObjectWithFeature f;
    f.object = get_object(r);
    f.cluster = get_point_cloud2(r);
    f.roi.x_offset = r.get<std::uint32_t>();
    f.roi.y_offset = r.get<std::uint32_t>();
    f.roi.height = r.get<std::uint32_t>();
    f.roi.width = r.get<std::uint32_t>();
    f.roi.do_rectify = r.get<std::uint8_t>() != 0;
    m.feature_objects.push_back(std::move(f));
  }
  return m;
}

}  // namespace lb::ros2
