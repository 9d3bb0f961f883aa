// CDR encoding and decoding of the ROS 2 messages lidarbench writes into bags, field by field in
// .msg order (ROS 2 Humble definitions, ros2_schemas.cpp).
#include <cmath>
#include <lb/sensors/ros2_msgs.hpp>

#include "ros2_common.hpp"

namespace lb::ros2 {
namespace {
using detail::get_color;
using detail::get_header;
using detail::get_point_cloud2;
using detail::get_quaternion;
using detail::get_time;
using detail::get_vector3;
using detail::put;
using detail::Reader;
using detail::Writer;

void put(Writer& w, const Marker& m) {
  put(w, m.header);
  w.str(m.ns).put(m.id).put(m.type).put(m.action);
  put(w, m.position);
  put(w, m.orientation);
  put(w, m.scale);
  put(w, m.color);
  put(w, m.lifetime);
  w.put<std::uint8_t>(m.frame_locked);
  w.count(m.points.size());
  for (const Vector3& p : m.points) put(w, p);
  w.count(m.colors.size());
  for (const ColorRGBA& c : m.colors) put(w, c);
  w.str(m.texture_resource);
  put(w, m.texture_header);
  w.str(m.texture_format).bytes(m.texture_data);
  w.count(m.uv_coordinates.size());
  for (const auto& [u, v] : m.uv_coordinates) w.put(u).put(v);
  w.str(m.text).str(m.mesh_resource).str(m.mesh_filename).bytes(m.mesh_data);
  w.put<std::uint8_t>(m.mesh_use_embedded_materials);
}

Marker get_marker(Reader& r) {
  Marker m;
  m.header = get_header(r);
  m.ns = r.str();
  m.id = r.get<std::int32_t>();
  m.type = r.get<std::int32_t>();
  m.action = r.get<std::int32_t>();
  m.position = get_vector3(r);
  m.orientation = get_quaternion(r);
  m.scale = get_vector3(r);
  m.color = get_color(r);
  m.lifetime = get_time(r);
  m.frame_locked = r.get<std::uint8_t>() != 0;
  for (std::size_t i = 0, n = r.count(24); i < n; ++i) m.points.push_back(get_vector3(r));
  for (std::size_t i = 0, n = r.count(16); i < n; ++i) m.colors.push_back(get_color(r));
  m.texture_resource = r.str();
  m.texture_header = get_header(r);
  m.texture_format = r.str();
  m.texture_data = r.bytes();
  for (std::size_t i = 0, n = r.count(8); i < n; ++i) {
    const float u = r.get<float>();
    m.uv_coordinates.emplace_back(u, r.get<float>());
  }
  m.text = r.str();
  m.mesh_resource = r.str();
  m.mesh_filename = r.str();
  m.mesh_data = r.bytes();
  m.mesh_use_embedded_materials = r.get<std::uint8_t>() != 0;
  return m;
}

}  // namespace

Time time_of_ns(std::uint64_t ns) {
  return {static_cast<std::int32_t>(ns / 1000000000ULL),
          static_cast<std::uint32_t>(ns % 1000000000ULL)};
}
std::uint64_t ns_of(const Time& t) {
  if (t.sec < 0) return 0;
  return std::uint64_t(t.sec) * 1000000000ULL + t.nanosec;
}
std::uint64_t ns_of_s(double t_s) {
  return t_s > 0 ? static_cast<std::uint64_t>(std::llround(t_s * 1e9)) : 0;
}

std::string encode(const PointCloud2& m) {
  Writer w;
  put(w, m);
  return w.take();
}

PointCloud2 decode_point_cloud2(const std::string& cdr) {
  Reader r(cdr, "sensor_msgs/msg/PointCloud2");
  return get_point_cloud2(r);
}

std::string encode(const TFMessage& m) {
  Writer w;
  w.count(m.transforms.size());
  for (const TransformStamped& t : m.transforms) {
    put(w, t.header);
    w.str(t.child_frame_id);
    put(w, t.translation);
    put(w, t.rotation);
  }
  return w.take();
}

TFMessage decode_tf_message(const std::string& cdr) {
  Reader r(cdr, "tf2_msgs/msg/TFMessage");
  TFMessage m;
  for (std::size_t i = 0, n = r.count(72); i < n; ++i) {
    TransformStamped t;
    t.header = get_header(r);
    t.child_frame_id = r.str();
    t.translation = get_vector3(r);
    t.rotation = get_quaternion(r);
    m.transforms.push_back(std::move(t));
  }
  return m;
}

std::string encode(const MarkerArray& m) {
  Writer w;
  w.count(m.markers.size());
  for (const Marker& k : m.markers) put(w, k);
  return w.take();
}

MarkerArray decode_marker_array(const std::string& cdr) {
  Reader r(cdr, "visualization_msgs/msg/MarkerArray");
  MarkerArray m;
  for (std::size_t i = 0, n = r.count(100); i < n; ++i) m.markers.push_back(get_marker(r));
  return m;
}

std::string encode(const NavSatFix& m) {
  Writer w;
  put(w, m.header);
  w.put(m.status).put(m.service).put(m.latitude).put(m.longitude).put(m.altitude);
  for (double c : m.position_covariance) w.put(c);  // float64[9]: a fixed array, no count
  w.put(m.position_covariance_type);
  return w.take();
}

NavSatFix decode_nav_sat_fix(const std::string& cdr) {
  Reader r(cdr, "sensor_msgs/msg/NavSatFix");
  NavSatFix m;
  m.header = get_header(r);
  m.status = r.get<std::int8_t>();
  m.service = r.get<std::uint16_t>();
  m.latitude = r.get<double>();
  m.longitude = r.get<double>();
  m.altitude = r.get<double>();
  for (double& c : m.position_covariance) c = r.get<double>();
  m.position_covariance_type = r.get<std::uint8_t>();
  return m;
}

std::string encode(const Vector3Stamped& m) {
  Writer w;
  put(w, m.header);
  put(w, m.vector);
  return w.take();
}

Vector3Stamped decode_vector3_stamped(const std::string& cdr) {
  Reader r(cdr, "geometry_msgs/msg/Vector3Stamped");
  Vector3Stamped m;
  m.header = get_header(r);
  m.vector = get_vector3(r);
  return m;
}

}  // namespace lb::ros2
