// The spray volumes behind vehicles on a wet road: boxes that move with each vehicle
// (sensors/lidar_drops.hpp; docs/lidar.md, "Weather").
#include <algorithm>
#include <cmath>
#include <lb/sensors/lidar_drops.hpp>
#include <limits>

namespace lb {

SprayBox spray_box(const SprayConfig& c, const SprayEmitter& e, const Pose& T_world_vehicle,
                   const Pose& T_world_sensor) {
  SprayBox b;
  b.alpha_per_m = spray_extinction_per_m(c, e.speed_mps);
  if (!(b.alpha_per_m > 0.0)) return b;
  b.drops = spray_drops(b.alpha_per_m, c.mean_drop_mm);
  // From the rear bumper back, over the vehicle's width and height (the wheels throw the water
  // up and the wake carries it behind; docs/lidar.md gives the assumptions).
  const Eigen::Vector3d centre_v(-0.5 * e.length_m - 0.5 * c.length_m, 0.0, 0.5 * e.height_m);
  b.half_m = Eigen::Vector3d(0.5 * c.length_m, 0.5 * e.width_m, 0.5 * e.height_m);
  const Pose T_sensor_vehicle = T_world_sensor.inverse() * T_world_vehicle;
  b.centre_s = T_sensor_vehicle * centre_v;
  b.R_box_sensor = T_sensor_vehicle.linear().transpose();
  return b;
}

SpraySpan ray_through(const SprayBox& box, const Eigen::Vector3d& origin,
                      const Eigen::Vector3d& direction) {
  SpraySpan s;
  if (!(box.alpha_per_m > 0.0)) return s;
  const Eigen::Vector3d o = box.R_box_sensor * (origin - box.centre_s);
  const Eigen::Vector3d d = box.R_box_sensor * direction;
  double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) {  // slabs
    if (std::abs(d[k]) < 1e-12) {
      if (std::abs(o[k]) > box.half_m[k]) return s;
      continue;
    }
    double a = (-box.half_m[k] - o[k]) / d[k], b = (box.half_m[k] - o[k]) / d[k];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return s;
  }
  s.enter_m = t0;
  s.leave_m = t1;
  s.box = &box;
  return s;
}

double spray_transmission(const std::vector<SpraySpan>& spans, double r_m) {
  double tau = 0.0;
  for (const SpraySpan& s : spans)
    tau += s.box->alpha_per_m * std::clamp(r_m - s.enter_m, 0.0, s.leave_m - s.enter_m);
  return std::exp(-2.0 * tau);
}

}  // namespace lb
