#pragma once
// Synthetic scenes for tests and benchmarks (lb_testing): an analytic VLP-16 ray caster over a
// ground plane and oriented boxes, so expected answers are exact. VLP-16: 16 beams at -15..+15 deg
// every 2 deg, azimuth step 0.2 deg, 10 Hz; the sensor at the origin of the sensor frame.
#include <Eigen/Geometry>
#include <cstdint>
#include <lb/core/types.hpp>
#include <vector>

namespace lb::test {

struct SceneBox {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // [m] box centre, sensor frame
  double length_m = 5.0, width_m = 2.0, height_m = 2.5;
  double yaw_rad = 0.0;
  std::uint32_t actor_id = 1;
};

struct SyntheticScene {
  Eigen::Vector3d ground_normal = Eigen::Vector3d::UnitZ();  // n . p + d = 0
  double ground_offset_m = 1.8;                              // d: sensor 1.8 m above
  bool has_ground = true;
  std::vector<SceneBox> boxes;
  double max_range_m = 100.0;
  double azimuth_step_deg = 0.2;
};

// The 5.0 x 2.0 x 2.5 m van standing on flat ground 1.8 m below the sensor.
SceneBox van(double x_m, double y_m, double yaw_rad, std::uint32_t id = 1);

// Ray (from the origin, unit direction d) against an oriented box: entry distance or +inf.
double ray_box(const Eigen::Vector3d& d, const SceneBox& b);

LidarFrame cast_vlp16(const SyntheticScene& scene, std::uint64_t index = 0, double t_end_s = 0.1,
                      const Pose& T_world_sensor = Pose::Identity());

// Every point moved by a seeded uniform offset in [-amplitude_m, amplitude_m] per axis
// (splitmix64, so the frames are the same on every platform): RANSAC then sees a noisy
// ground, not an exact plane.
void jitter(LidarFrame& f, std::uint64_t seed, double amplitude_m);

// Centroid (xy) of the returns from one actor.
Eigen::Vector2d visible_centroid(const LidarFrame& f, std::uint32_t actor_id);

// Centre (xy) of the axis-aligned rectangle around the returns from one actor.
Eigen::Vector2d visible_rectangle_centre(const LidarFrame& f, std::uint32_t actor_id);

// Unit normal of a ground plane rolled (about x) and pitched (about y) by small angles.
Eigen::Vector3d tilted_normal(double roll_deg, double pitch_deg);

}  // namespace lb::test
