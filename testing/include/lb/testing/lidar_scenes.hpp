#pragma once
// Hand-made scenes and configs shared by the LiDAR tests (lb_testing): a ground quad, a wall
// quad, a box van.
#include <cmath>
#include <lb/core/pose.hpp>
#include <lb/sensors/lidar_scanner.hpp>
#include <memory>

namespace lb_test {

constexpr double kDeg = M_PI / 180.0;

std::shared_ptr<lb::RayDevice> device();

lb::TriangleMesh ground(float half_m = 500.0f, lb::Material m = lb::Material::kAsphalt);

// A wall in the plane x = x_m facing -x, |y| <= half_width_m, z in [z0, z1].
lb::TriangleMesh wall(float x_m, float half_width_m, float z0, float z1,
                      lb::Material m = lb::Material::kConcrete);

lb::LidarConfig quiet_config();

lb::Pose at(double x, double y, double z);

// A box "van" 5 x 2 x 2.5 m, footprint centre at the vehicle origin.
lb::TriangleMesh van_mesh();

}  // namespace lb_test
