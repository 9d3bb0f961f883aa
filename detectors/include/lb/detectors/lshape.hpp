#pragma once
// Search-based rectangle fitting (Zhang et al. 2017, "Efficient L-shape fitting for vehicle
// detection using laser scanners", Alg. 1-4): every heading in [0, pi/2) is scored by a
// criterion on the points projected onto the rectangle's two axes; the best one gives the box.
#include <Eigen/Core>
#include <vector>

namespace lb {

enum class LShapeCriterion { kVariance, kCloseness };

struct LShapeConfig {
  double angle_step_deg = 1.0;   // [deg] coarse search step (Zhang's delta)
  double refine_step_deg = 0.1;  // [deg] second search +-angle_step around the best (0: off)
  LShapeCriterion criterion = LShapeCriterion::kVariance;  // Alg. 3 (closeness) or 4 (variance)
  double closeness_min_distance_m = 0.01;  // [m] Zhang's d0 in the closeness criterion
  int coarse_max_points = 200;  // [points] the coarse search runs on an even subsample this big
};

struct Rectangle2d {
  bool ok = false;                                   // false: fewer than 2 points
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  // [m]
  double length_m = 0.0;                             // [m] along yaw_rad, >= width_m
  double width_m = 0.0;                              // [m]
  double yaw_rad = 0.0;                              // [rad] of the long side, (-pi/2, pi/2]
};

// Fits the minimum rectangle of the best heading to ground-plane points (xy).
Rectangle2d fit_lshape(const std::vector<Eigen::Vector2f>& points_xy, const LShapeConfig& config);

}  // namespace lb
