#include <algorithm>
#include <cmath>
#include <lb/detectors/fcnn_box.hpp>
#include <limits>

namespace lb {
namespace {

double cross(const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

struct Extent {
  double min_u, max_u, min_v, max_v;
};

// Extent of the points along the unit axis u and its normal v.
template <typename Points>
Extent extent_along(const Points& pts, const Eigen::Vector2d& u) {
  const Eigen::Vector2d v(-u.y(), u.x());
  Extent e{std::numeric_limits<double>::max(), std::numeric_limits<double>::lowest(),
           std::numeric_limits<double>::max(), std::numeric_limits<double>::lowest()};
  for (const auto& p : pts) {
    const Eigen::Vector2d q(p.x(), p.y());
    e.min_u = std::min(e.min_u, q.dot(u));
    e.max_u = std::max(e.max_u, q.dot(u));
    e.min_v = std::min(e.min_v, q.dot(v));
    e.max_v = std::max(e.max_v, q.dot(v));
  }
  return e;
}

FittedBox box_from_extent(const Extent& e, double yaw_rad,
                          const std::vector<Eigen::Vector3d>& pts) {
  double min_z = std::numeric_limits<double>::max(), max_z = std::numeric_limits<double>::lowest();
  for (const auto& p : pts) {
    min_z = std::min(min_z, p.z());
    max_z = std::max(max_z, p.z());
  }
  const Eigen::Vector2d u(std::cos(yaw_rad), std::sin(yaw_rad)), v(-u.y(), u.x());
  const Eigen::Vector2d c = 0.5 * (e.min_u + e.max_u) * u + 0.5 * (e.min_v + e.max_v) * v;
  FittedBox out;
  out.valid = true;
  out.box.centre = Eigen::Vector3d(c.x(), c.y(), 0.5 * (min_z + max_z));
  out.box.length_m = e.max_u - e.min_u;
  out.box.width_m = e.max_v - e.min_v;
  out.box.height_m = max_z - min_z;
  out.box.yaw_rad = yaw_rad;
  return out;
}

// Folds an axis direction into (-pi/2, pi/2] (a box is symmetric under a half turn).
double fold_axis(double yaw_rad) {
  while (yaw_rad > M_PI / 2) yaw_rad -= M_PI;
  while (yaw_rad <= -M_PI / 2) yaw_rad += M_PI;
  return yaw_rad;
}

}  // namespace

std::vector<Eigen::Vector2d> convex_hull(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  std::vector<Eigen::Vector2d> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {  // lower hull
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i-- > 0;) {  // upper hull
    while (k >= t && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  return h;
}

FittedBox min_area_box(const std::vector<Eigen::Vector3d>& points) {
  if (points.empty()) return {};
  std::vector<Eigen::Vector2d> xy;
  xy.reserve(points.size());
  for (const auto& p : points) xy.emplace_back(p.x(), p.y());
  const std::vector<Eigen::Vector2d> hull = convex_hull(std::move(xy));
  if (hull.size() == 1) return box_from_extent(extent_along(hull, {1, 0}), 0.0, points);
  double best_area = std::numeric_limits<double>::max(), best_yaw = 0.0;
  Extent best{};
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d edge = hull[(i + 1) % hull.size()] - hull[i];
    const double len = edge.norm();
    if (len <= 0) continue;
    const Eigen::Vector2d u = edge / len;
    const Extent e = extent_along(hull, u);
    const double area = (e.max_u - e.min_u) * (e.max_v - e.min_v);
    if (area < best_area - 1e-12) {
      best_area = area;
      best = e;
      best_yaw = std::atan2(u.y(), u.x());
    }
  }
  // Length along the long side (Apollo swaps length and width and turns the direction by 90 deg).
  if (best.max_v - best.min_v > best.max_u - best.min_u) best_yaw += M_PI / 2;
  const double yaw = fold_axis(best_yaw);
  return box_from_extent(extent_along(hull, {std::cos(yaw), std::sin(yaw)}), yaw, points);
}

FittedBox heading_box(const std::vector<Eigen::Vector3d>& points, double yaw_rad) {
  if (points.empty()) return {};
  return box_from_extent(extent_along(points, {std::cos(yaw_rad), std::sin(yaw_rad)}), yaw_rad,
                         points);
}

FittedBox amodal_box(const std::vector<Eigen::Vector3d>& points, double yaw_rad,
                     const Eigen::Vector2d& centre_xy) {
  if (points.empty()) return {};
  const Eigen::Vector2d u(std::cos(yaw_rad), std::sin(yaw_rad)), v(-u.y(), u.x());
  const Extent e = extent_along(points, u);
  const double cu = centre_xy.dot(u), cv = centre_xy.dot(v);
  const double half_u = std::max(std::abs(e.min_u - cu), std::abs(e.max_u - cu));
  const double half_v = std::max(std::abs(e.min_v - cv), std::abs(e.max_v - cv));
  return box_from_extent({cu - half_u, cu + half_u, cv - half_v, cv + half_v}, yaw_rad, points);
}

}  // namespace lb
