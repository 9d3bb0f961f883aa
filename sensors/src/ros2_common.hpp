#pragma once
// CDR of the ROS 2 types that several messages embed (std_msgs, geometry_msgs, the PointCloud2
// of a bag's clouds and of a tier4 Feature), shared by ros2_msgs.cpp and ros2_objects.cpp.
// Field by field in .msg order (ROS 2 Humble definitions, ros2_schemas.cpp).
#include <lb/sensors/ros2_msgs.hpp>

#include "ros2_cdr.hpp"

namespace lb::ros2::detail {

using cdr::Reader;
using cdr::Writer;

inline void put(Writer& w, const Time& t) { w.put(t.sec).put(t.nanosec); }
inline void put(Writer& w, const Header& h) {
  put(w, h.stamp);
  w.str(h.frame_id);
}
inline void put(Writer& w, const Vector3& v) { w.put(v.x).put(v.y).put(v.z); }
inline void put(Writer& w, const Quaternion& q) { w.put(q.x).put(q.y).put(q.z).put(q.w); }
inline void put(Writer& w, const ColorRGBA& c) { w.put(c.r).put(c.g).put(c.b).put(c.a); }

inline Time get_time(Reader& r) {
  Time t;
  t.sec = r.get<std::int32_t>();
  t.nanosec = r.get<std::uint32_t>();
  return t;
}
inline Header get_header(Reader& r) {
  Header h;
  h.stamp = get_time(r);
  h.frame_id = r.str();
  return h;
}
inline Vector3 get_vector3(Reader& r) {
  Vector3 v;
  v.x = r.get<double>();
  v.y = r.get<double>();
  v.z = r.get<double>();
  return v;
}
inline Quaternion get_quaternion(Reader& r) {
  Quaternion q;
  q.x = r.get<double>();
  q.y = r.get<double>();
  q.z = r.get<double>();
  q.w = r.get<double>();
  return q;
}
inline ColorRGBA get_color(Reader& r) {
  ColorRGBA c;
  c.r = r.get<float>();
  c.g = r.get<float>();
  c.b = r.get<float>();
  c.a = r.get<float>();
  return c;
}

inline void put(Writer& w, const PointCloud2& m) {
  put(w, m.header);
  w.put(m.height).put(m.width).count(m.fields.size());
  for (const PointField& f : m.fields) w.str(f.name).put(f.offset).put(f.datatype).put(f.count);
  w.put<std::uint8_t>(m.is_bigendian).put(m.point_step).put(m.row_step).bytes(m.data);
  w.put<std::uint8_t>(m.is_dense);
}

inline PointCloud2 get_point_cloud2(Reader& r) {
  PointCloud2 m;
  m.header = get_header(r);
  m.height = r.get<std::uint32_t>();
  m.width = r.get<std::uint32_t>();
  for (std::size_t i = 0, n = r.count(13); i < n; ++i) {
    PointField f;
    f.name = r.str();
    f.offset = r.get<std::uint32_t>();
    f.datatype = r.get<std::uint8_t>();
    f.count = r.get<std::uint32_t>();
    m.fields.push_back(std::move(f));
  }
  m.is_bigendian = r.get<std::uint8_t>() != 0;
  m.point_step = r.get<std::uint32_t>();
  m.row_step = r.get<std::uint32_t>();
  m.data = r.bytes();
  m.is_dense = r.get<std::uint8_t>() != 0;
  return m;
}

}  // namespace lb::ros2::detail
