#pragma once
// The geometry of one sweep, private to the scanner: the fixed ray slots of a firing sequence,
// the sensor's motion over the sweep, and the rays of a block of consecutive sequences in the
// world (for the ray caster) and in the sensor frame (for the points). docs/lidar.md, "Ray
// casting".
#include <Eigen/Geometry>
#include <cstdint>
#include <lb/core/pose.hpp>
#include <lb/sensors/lidar_scanner.hpp>
#include <lb/sim/ray_cast.hpp>
#include <vector>

namespace lb::detail {

// One ray of every firing sequence (fixed for a scan): its laser, firing time and direction.
struct RaySlot {
  int laser = 0;           // laser id
  std::uint16_t ring = 0;  // by elevation, 0 = lowest (rings_of_lasers)
  double dt_s = 0.0;       // firing time after the sequence start [s]
  double cos_el = 1.0, sin_el = 0.0;
  double cos_b = 1.0, sin_b = 0.0;  // spin angle after the sequence's (firing time + offsets)
  double vertical_offset_m = 0.0;
  // The direction as a combination of the sequence's spun axes (SweepBlock):
  // dir = cos_el cos_b u + cos_el sin_b v + sin_el z.
  double a = 1.0, b = 0.0;
};

// Ray slots laser by laser (a beam's sub-rays are contiguous, the central one first).
std::vector<RaySlot> build_slots(const LidarConfig& c);

// The sensor's motion over the sweep: linear in position, slerp in rotation (as lb::interpolate),
// written as R(alpha) = R0 * AngleAxis(alpha * angle, axis) so per firing it costs little.
struct SweepMotion {
  Eigen::Matrix3d R0;
  Eigen::Vector3d p0, dp, axis;  // start position [m], displacement over the sweep [m]
  double angle = 0.0;            // rotation over the sweep [rad]

  SweepMotion(const Pose& T_world_sensor_start, const Pose& T_world_sensor_end);
  Eigen::Matrix3d rotation(double alpha) const;
};

// The firing sequences of one block, structure of arrays (index q = sequence in the block) so
// the ray loop runs down contiguous doubles. Each holds the spin and the sensor's axes spun by
// it, in the world at the sequence start: u (the spin direction), v (90 degrees on), z.
struct SweepBlock {
  int size = 0;
  std::vector<double> t_rel_s;       // sequence start after the sweep start [s]
  std::vector<double> cos_a, sin_a;  // spin angle at the sequence start
  std::vector<double> ux, uy, uz, vx, vy, vz, zx, zy, zz;
  std::vector<double> ax, ay, az;  // the sweep's rotation axis in the world
  // w = axis x z: a firing's origin (0, 0, dz) after the rotation R (I + delta [axis]x) is
  // dz (z + delta w), two vectors per sequence instead of a rotation per ray.
  std::vector<double> wx, wy, wz;

  void resize(int n);
};

// Sequences n0 .. n0 + n_seq - 1 of the firing grid (sequence n starts at n * period_s) in a
// sweep starting at t_start_s: the spin exact at the first and rotated by one period from there
// (two sincos a block); start times as n * period_s - t_start_s whatever the block size.
void fill_block(const LidarConfig& cfg, const SweepMotion& motion, long long n0, int n_seq,
                double period_s, double t_start_s, SweepBlock& block);

// The world rays of the block, slot by slot: ray of slot i and sequence q at i * size + q, so
// a packet holds one laser over consecutive sequences, rays a fraction of a degree apart (far
// more coherent than the 30-degree fan of one firing).
void make_block_rays(const LidarConfig& cfg, const SweepMotion& motion,
                     const std::vector<RaySlot>& slots, const SweepBlock& block, RayBatch& rays);

// One ray in the world at its firing, as make_block_rays casts it (deskewing needs it in double).
struct WorldRay {
  Eigen::Vector3d origin, direction;
  double alpha = 0.0;  // sweep fraction at the firing, at most 1
};
WorldRay world_ray(const SweepMotion& motion, double rotation_hz, const RaySlot& s,
                   const SweepBlock& block, int q);

// The ray's direction in the sensor frame at its firing (the sequence's spin plus the slot's
// own angle).
Eigen::Vector3d sensor_direction(bool clockwise, const RaySlot& s, const SweepBlock& block, int q);

}  // namespace lb::detail
