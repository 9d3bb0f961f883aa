#include <lb/testing/lidar_scenes.hpp>

namespace lb_test {

std::shared_ptr<lb::RayDevice> device() {
  static auto d = std::make_shared<lb::RayDevice>();
  return d;
}

lb::TriangleMesh ground(float half_m, lb::Material m) {
  lb::TriangleMesh mesh;
  mesh.add_quad({-half_m, -half_m, 0}, {half_m, -half_m, 0}, {half_m, half_m, 0},
                {-half_m, half_m, 0}, m);
  return mesh;
}

lb::TriangleMesh wall(float x_m, float half_width_m, float z0, float z1, lb::Material m) {
  lb::TriangleMesh mesh;
  mesh.add_quad({x_m, -half_width_m, z0}, {x_m, -half_width_m, z1}, {x_m, half_width_m, z1},
                {x_m, half_width_m, z0}, m);
  return mesh;
}

lb::LidarConfig quiet_config() {
  lb::LidarConfig c;
  c.range_noise_sigma_m = 0.0;
  return c;
}

lb::Pose at(double x, double y, double z) { return lb::planar_pose(x, y, z, 0.0); }

lb::TriangleMesh van_mesh() {
  lb::TriangleMesh m;
  m.add_box({-2.5f, -1.0f, 0.0f}, {2.5f, 1.0f, 2.5f}, lb::Material::kVehicleBody);
  return m;
}

}  // namespace lb_test
