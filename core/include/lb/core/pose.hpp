#pragma once
// Pose helpers: planar poses and interpolation in time.
#include <lb/core/types.hpp>

namespace lb {

// A pose on the ground plane: position [m] and yaw [rad] about +z from +x.
Pose planar_pose(double x_m, double y_m, double z_m, double yaw_rad);

// Yaw [rad] of a pose's x axis in the parent frame, in (-pi, pi].
double yaw_of(const Pose& T);

// Interpolates between two poses: linear in position, slerp in rotation; alpha in [0, 1].
Pose interpolate(const Pose& a, const Pose& b, double alpha);

// Wraps an angle into (-pi, pi].
double wrap_angle(double a_rad);

}  // namespace lb
