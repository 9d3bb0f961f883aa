#pragma once
// The paper's eq. 1: a target's position in the ego frame from two GNSS (UTM) positions and
// the ego heading, and the interpolation of GNSS epochs to LiDAR frame times.
//
// Sign conventions (docs/gnss.md):
//   - Absolute frame: UTM grid, X = easting, Y = northing (the local world frame is the same
//     grid shifted to the track origin, so deltas are identical in both).
//   - psi: ego heading measured from grid east, counter-clockwise, in radians (the ENU yaw of
//     the ego's x axis; psi = 0 drives east, psi = +pi/2 drives north). Not the compass
//     heading (from north, clockwise): psi = pi/2 - compass.
//   - Ego frame: x forward, y left.
//   - eq. 1: z_loc = R(psi) [dX, dY]^T with dX = X_target - X_ego, dY = Y_target - Y_ego and
//     R(psi) = [[cos psi, sin psi], [-sin psi, cos psi]], i.e. the rotation by -psi.
#include <Eigen/Core>
#include <optional>
#include <vector>

namespace lb {

// eq. 1. target_abs_m and ego_abs_m: (easting, northing) [m]; ego_heading_rad: psi as above.
// Returns (x forward, y left) [m] of the target in the ego frame.
Eigen::Vector2d absolute_to_ego(const Eigen::Vector2d& target_abs_m,
                                const Eigen::Vector2d& ego_abs_m, double ego_heading_rad);

// From an antenna position to the vehicle's footprint centre, both in the ego frame: the
// target's antenna sits at lever_arm_xy_m in the target's own frame (x fwd, y left), and the
// target's yaw relative to the ego is target_yaw_in_ego_rad (0 when driving parallel).
// centre = antenna - R(yaw) * lever. (eq. 1 relates antennas; the boxes relate centres.)
Eigen::Vector2d antenna_to_centre(const Eigen::Vector2d& antenna_ego_m,
                                  const Eigen::Vector2d& lever_arm_xy_m,
                                  double target_yaw_in_ego_rad);

// The inverse of eq. 1: ego-frame (x forward, y left) [m] back to absolute (easting, northing).
Eigen::Vector2d ego_to_absolute(const Eigen::Vector2d& target_ego_m,
                                const Eigen::Vector2d& ego_abs_m, double ego_heading_rad);

// One GNSS solution as the evaluation sees it (converted by the runner from a receiver fix).
struct GnssSample {
  double t_s = 0.0;                                      // epoch time, simulation clock [s]
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();  // (easting, northing) [m]
  double up_m = 0.0;                                     // height [m] (any fixed datum)
  std::optional<double> heading_rad;                     // psi [rad], when the receiver has one
};

struct EpochInterpolationConfig {
  double max_gap_s = 0.25;  // no value across two epochs further apart than this [s]
};

// Linear interpolation of a time-sorted epoch list at t_s (heading unwrapped across +-pi,
// result wrapped into (-pi, pi]). Empty when t_s lies outside [first, last] epoch, when the
// bracketing epochs are more than max_gap_s apart, or when the list is empty. The heading is
// empty when either bracketing epoch lacks one.
std::optional<GnssSample> interpolate_epochs(const std::vector<GnssSample>& epochs, double t_s,
                                             const EpochInterpolationConfig& cfg = {});

// eq. 1 at one LiDAR frame time: both tracks interpolated to t_s, the ego heading from the ego
// track. Empty when either interpolation is empty or the ego has no heading there.
std::optional<Eigen::Vector2d> target_in_ego_frame(const std::vector<GnssSample>& ego_epochs,
                                                   const std::vector<GnssSample>& target_epochs,
                                                   double t_s,
                                                   const EpochInterpolationConfig& cfg = {});

}  // namespace lb
