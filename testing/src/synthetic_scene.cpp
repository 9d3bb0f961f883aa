#include <algorithm>
#include <cmath>
#include <lb/testing/synthetic_scene.hpp>
#include <limits>

namespace lb::test {

SceneBox van(double x_m, double y_m, double yaw_rad, std::uint32_t id) {
  SceneBox b;
  b.centre = Eigen::Vector3d(x_m, y_m, -1.8 + 1.25);
  b.yaw_rad = yaw_rad;
  b.actor_id = id;
  return b;
}

double ray_box(const Eigen::Vector3d& d, const SceneBox& b) {
  const double c = std::cos(b.yaw_rad), s = std::sin(b.yaw_rad);
  const Eigen::Vector3d o = -b.centre;
  const Eigen::Vector3d ol(c * o.x() + s * o.y(), -s * o.x() + c * o.y(), o.z());
  const Eigen::Vector3d dl(c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z());
  const Eigen::Vector3d half(b.length_m / 2, b.width_m / 2, b.height_m / 2);
  double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (std::abs(dl[a]) < 1e-12) {
      if (std::abs(ol[a]) > half[a]) return std::numeric_limits<double>::infinity();
      continue;
    }
    double ta = (-half[a] - ol[a]) / dl[a], tb = (half[a] - ol[a]) / dl[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return std::numeric_limits<double>::infinity();
  }
  return t0 > 0.0 ? t0 : std::numeric_limits<double>::infinity();
}

LidarFrame cast_vlp16(const SyntheticScene& scene, std::uint64_t index, double t_end_s,
                      const Pose& T_world_sensor) {
  LidarFrame f;
  f.index = index;
  f.t_start_s = t_end_s - 0.1;
  f.t_end_s = t_end_s;
  f.T_world_sensor_start = f.T_world_sensor_end = T_world_sensor;
  f.mount.height_above_ground_m = 1.8;
  const int n_az = static_cast<int>(std::lround(360.0 / scene.azimuth_step_deg));
  for (int a = 0; a < n_az; ++a) {
    const double az = a * scene.azimuth_step_deg * M_PI / 180.0;
    for (int ring = 0; ring < 16; ++ring) {
      const double el = (-15.0 + 2.0 * ring) * M_PI / 180.0;
      const Eigen::Vector3d d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                              std::sin(el));
      double t = std::numeric_limits<double>::infinity();
      std::uint32_t actor = 0;
      const double nd = scene.ground_normal.dot(d);
      if (scene.has_ground && nd < -1e-9) t = -scene.ground_offset_m / nd;
      for (const auto& b : scene.boxes) {
        const double tb = ray_box(d, b);
        if (tb < t) {
          t = tb;
          actor = b.actor_id;
        }
      }
      if (!(t <= scene.max_range_m)) continue;
      LidarPoint p;
      const Eigen::Vector3d q = t * d;
      p.x = static_cast<float>(q.x());
      p.y = static_cast<float>(q.y());
      p.z = static_cast<float>(q.z());
      p.ring = static_cast<std::uint16_t>(ring);
      p.time_s = static_cast<float>(0.1 * a / n_az);
      p.actor_id = actor;
      f.points.push_back(p);
    }
  }
  return f;
}

void jitter(LidarFrame& f, std::uint64_t seed, double amplitude_m) {
  auto next = [&seed] {
    std::uint64_t z = (seed += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;  // [0, 1)
  };
  for (auto& p : f.points) {
    p.x += static_cast<float>(amplitude_m * (2.0 * next() - 1.0));
    p.y += static_cast<float>(amplitude_m * (2.0 * next() - 1.0));
    p.z += static_cast<float>(amplitude_m * (2.0 * next() - 1.0));
  }
}

Eigen::Vector2d visible_centroid(const LidarFrame& f, std::uint32_t actor_id) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  int n = 0;
  for (const auto& p : f.points)
    if (p.actor_id == actor_id) {
      sum += Eigen::Vector2d(p.x, p.y);
      ++n;
    }
  return n > 0 ? Eigen::Vector2d(sum / n) : Eigen::Vector2d::Zero();
}

Eigen::Vector2d visible_rectangle_centre(const LidarFrame& f, std::uint32_t actor_id) {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e9), hi = Eigen::Vector2d::Constant(-1e9);
  for (const auto& p : f.points)
    if (p.actor_id == actor_id) {
      lo = lo.cwiseMin(Eigen::Vector2d(p.x, p.y));
      hi = hi.cwiseMax(Eigen::Vector2d(p.x, p.y));
    }
  return 0.5 * (lo + hi);
}

Eigen::Vector3d tilted_normal(double roll_deg, double pitch_deg) {
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(roll_deg * M_PI / 180.0, Eigen::Vector3d::UnitX()) *
                             Eigen::AngleAxisd(pitch_deg * M_PI / 180.0, Eigen::Vector3d::UnitY()))
                                .toRotationMatrix();
  return R * Eigen::Vector3d::UnitZ();
}

}  // namespace lb::test
