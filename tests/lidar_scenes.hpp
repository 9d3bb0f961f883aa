#pragma once
// Hand-made scenes and configs shared by the LiDAR tests: a ground quad, a wall quad, a box van.
#include <lb/core/pose.hpp>
#include <lb/sensors/lidar_scanner.hpp>
#include <memory>

namespace lb_test {

constexpr double kDeg = M_PI / 180.0;

inline std::shared_ptr<lb::RayDevice> device() {
  static auto d = std::make_shared<lb::RayDevice>();
  return d;
}

inline lb::TriangleMesh ground(float half_m = 500.0f, lb::Material m = lb::Material::kAsphalt) {
  lb::TriangleMesh mesh;
  mesh.add_quad({-half_m, -half_m, 0}, {half_m, -half_m, 0}, {half_m, half_m, 0},
                {-half_m, half_m, 0}, m);
  return mesh;
}

// A wall in the plane x = x_m facing -x, |y| <= half_width_m, z in [z0, z1].
inline lb::TriangleMesh wall(float x_m, float half_width_m, float z0, float z1,
                             lb::Material m = lb::Material::kConcrete) {
  lb::TriangleMesh mesh;
  mesh.add_quad({x_m, -half_width_m, z0}, {x_m, -half_width_m, z1}, {x_m, half_width_m, z1},
                {x_m, half_width_m, z0}, m);
  return mesh;
}

inline lb::LidarConfig quiet_config() {
  lb::LidarConfig c;
  c.range_noise_sigma_m = 0.0;
  return c;
}

inline lb::Pose at(double x, double y, double z) { return lb::planar_pose(x, y, z, 0.0); }

// A box "van" 5 x 2 x 2.5 m, footprint centre at the vehicle origin.
inline lb::TriangleMesh van_mesh() {
  lb::TriangleMesh m;
  m.add_box({-2.5f, -1.0f, 0.0f}, {2.5f, 1.0f, 2.5f}, lb::Material::kVehicleBody);
  return m;
}

}  // namespace lb_test
