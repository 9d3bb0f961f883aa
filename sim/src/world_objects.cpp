// The static objects' ids, classes and boxes (world.hpp, docs/world.md "Static objects").
#include <cmath>
#include <limits>

#include "world_internal.hpp"

namespace lb {

const char* to_string(StaticClass c) {
  switch (c) {
    case StaticClass::kBarrier:
      return "barrier";
    case StaticClass::kWall:
      return "wall";
    case StaticClass::kPole:
      return "pole";
    case StaticClass::kSign:
      return "sign";
    case StaticClass::kTree:
      return "tree";
    case StaticClass::kBuilding:
      return "building";
    case StaticClass::kOverpassSupport:
      return "overpass_support";
    case StaticClass::kBush:
      return "bush";
    case StaticClass::kCatchFence:
      return "catch_fence";
    case StaticClass::kMarshalPost:
      return "marshal_post";
    case StaticClass::kParkedVehicle:
      return "parked_vehicle";
    case StaticClass::kPitWall:
      return "pit_wall";
  }
  return "unknown";
}

std::vector<std::uint32_t> World::triangle_objects() const {
  std::vector<std::uint32_t> out(mesh.triangles.size(), 0);
  for (const StaticObject& o : objects)
    for (std::uint32_t t = o.first_triangle; t < o.end_triangle && t < out.size(); ++t)
      out[t] = o.id;
  return out;
}

namespace world {

void ObjectLog::end(StaticClass cls, double yaw_rad) {
  const std::size_t last = m_.triangles.size();
  if (last == first_) return;  // nothing was added (a rejected placement)
  // The extent of the object's vertices in a frame turned by yaw: a tight oriented box.
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  constexpr double kInf = std::numeric_limits<double>::infinity();
  Eigen::Vector3d lo(kInf, kInf, kInf), hi(-kInf, -kInf, -kInf);
  for (std::size_t t = first_; t < last; ++t)
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d v = m_.vertices[m_.triangles[t][k]].cast<double>();
      const Eigen::Vector3d r(c * v.x() + s * v.y(), -s * v.x() + c * v.y(), v.z());
      lo = lo.cwiseMin(r);
      hi = hi.cwiseMax(r);
    }
  const Eigen::Vector3d mid = 0.5 * (lo + hi);
  StaticObject o;
  o.id = static_cast<std::uint32_t>(objects.size() + 1);
  o.cls = cls;
  o.box_world.centre = {c * mid.x() - s * mid.y(), s * mid.x() + c * mid.y(), mid.z()};
  o.box_world.length_m = hi.x() - lo.x();
  o.box_world.width_m = hi.y() - lo.y();
  o.box_world.height_m = hi.z() - lo.z();
  o.box_world.yaw_rad = yaw_rad;
  o.first_triangle = static_cast<std::uint32_t>(first_);
  o.end_triangle = static_cast<std::uint32_t>(last);
  objects.push_back(o);
}

}  // namespace world
}  // namespace lb
