#include <algorithm>
#include <cmath>
#include <lb/core/pose.hpp>
#include <lb/eval/ego_frame.hpp>

namespace lb {

Eigen::Vector2d absolute_to_ego(const Eigen::Vector2d& target_abs_m,
                                const Eigen::Vector2d& ego_abs_m, double ego_heading_rad) {
  // eq. 1 of the paper: z_loc = R(psi) * [dX, dY]^T, R(psi) the rotation by -psi.
  const Eigen::Vector2d d = target_abs_m - ego_abs_m;
  const double c = std::cos(ego_heading_rad);
  const double s = std::sin(ego_heading_rad);
  return {c * d.x() + s * d.y(), -s * d.x() + c * d.y()};
}

Eigen::Vector2d ego_to_absolute(const Eigen::Vector2d& target_ego_m,
                                const Eigen::Vector2d& ego_abs_m, double ego_heading_rad) {
  const double c = std::cos(ego_heading_rad);
  const double s = std::sin(ego_heading_rad);
  const Eigen::Vector2d d(c * target_ego_m.x() - s * target_ego_m.y(),
                          s * target_ego_m.x() + c * target_ego_m.y());
  return ego_abs_m + d;
}

Eigen::Vector2d antenna_to_centre(const Eigen::Vector2d& antenna_ego_m,
                                  const Eigen::Vector2d& lever_arm_xy_m,
                                  double target_yaw_in_ego_rad) {
  const double c = std::cos(target_yaw_in_ego_rad);
  const double s = std::sin(target_yaw_in_ego_rad);
  return antenna_ego_m - Eigen::Vector2d(c * lever_arm_xy_m.x() - s * lever_arm_xy_m.y(),
                                         s * lever_arm_xy_m.x() + c * lever_arm_xy_m.y());
}

std::optional<GnssSample> interpolate_epochs(const std::vector<GnssSample>& epochs, double t_s,
                                             const EpochInterpolationConfig& cfg) {
  if (epochs.empty() || t_s < epochs.front().t_s || t_s > epochs.back().t_s) return std::nullopt;
  // First epoch strictly after t_s; the bracket is [it - 1, it].
  auto it = std::upper_bound(epochs.begin(), epochs.end(), t_s,
                             [](double t, const GnssSample& e) { return t < e.t_s; });
  if (it == epochs.end()) return epochs.back();  // t_s equals the last epoch
  const GnssSample& b = *it;
  const GnssSample& a = *(it - 1);
  if (b.t_s - a.t_s > cfg.max_gap_s) return std::nullopt;
  const double span_s = b.t_s - a.t_s;
  const double alpha = span_s > 0.0 ? (t_s - a.t_s) / span_s : 0.0;
  GnssSample out;
  out.t_s = t_s;
  out.position_m = a.position_m + alpha * (b.position_m - a.position_m);
  out.up_m = a.up_m + alpha * (b.up_m - a.up_m);
  if (a.heading_rad && b.heading_rad) {
    // Unwrapped: the short way round from a to b, so 179 deg -> -179 deg passes through 180.
    const double dpsi = wrap_angle(*b.heading_rad - *a.heading_rad);
    out.heading_rad = wrap_angle(*a.heading_rad + alpha * dpsi);
  }
  return out;
}

std::optional<Eigen::Vector2d> target_in_ego_frame(const std::vector<GnssSample>& ego_epochs,
                                                   const std::vector<GnssSample>& target_epochs,
                                                   double t_s,
                                                   const EpochInterpolationConfig& cfg) {
  const auto ego = interpolate_epochs(ego_epochs, t_s, cfg);
  const auto target = interpolate_epochs(target_epochs, t_s, cfg);
  if (!ego || !target || !ego->heading_rad) return std::nullopt;
  return absolute_to_ego(target->position_m, ego->position_m, *ego->heading_rad);
}

}  // namespace lb
