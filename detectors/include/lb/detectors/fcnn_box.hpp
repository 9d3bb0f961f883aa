#pragma once
// Box builders for FCNN obstacles: Apollo's minimum-area box over the convex hull
// (modules/perception/lidar/lib/object_builder / min_box.cc) and a box aligned with a given
// heading (the network's yaw).
#include <Eigen/Core>
#include <lb/core/types.hpp>
#include <vector>

namespace lb {

// A box fitted to points [m]: length along yaw_rad, width across, height = z extent.
struct FittedBox {
  Box3 box;
  bool valid = false;  // false for an empty point set
};

// Convex hull of 2D points, counter-clockwise, without collinear points (Andrew's monotone
// chain). One or two points for degenerate sets.
std::vector<Eigen::Vector2d> convex_hull(std::vector<Eigen::Vector2d> points);

// Minimum-area rectangle with one side on a hull edge (the optimum has one: Freeman & Shapira
// 1975). length_m >= width_m; yaw_rad along the long side in (-pi/2, pi/2].
FittedBox min_area_box(const std::vector<Eigen::Vector3d>& points);

// Rectangle aligned with yaw_rad enclosing the points; length along yaw_rad.
FittedBox heading_box(const std::vector<Eigen::Vector3d>& points, double yaw_rad);

// Rectangle aligned with yaw_rad, centred on centre_xy (the network's estimate of the object's
// centre), the smallest such that encloses the points: a van seen only from behind gets its
// centre ahead of the visible face, not on it. Height = z extent of the points.
FittedBox amodal_box(const std::vector<Eigen::Vector3d>& points, double yaw_rad,
                     const Eigen::Vector2d& centre_xy);

}  // namespace lb
