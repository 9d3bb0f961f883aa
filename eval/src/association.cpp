#include <algorithm>
#include <cmath>
#include <cstdio>
#include <lb/eval/association.hpp>
#include <numeric>

namespace lb::eval {

namespace {

// Unmatched indices in ascending order, given which ones were used.
std::vector<int> unused(const std::vector<bool>& used) {
  std::vector<int> out;
  for (std::size_t i = 0; i < used.size(); ++i)
    if (!used[i]) out.push_back(static_cast<int>(i));
  return out;
}

Eigen::Vector2d xy(const Box3& b) { return b.centre.head<2>(); }

}  // namespace

Association associate_nearest(const std::vector<Eigen::Vector2d>& det_xy,
                              const std::vector<Eigen::Vector2d>& gt_xy, double gate_m) {
  struct Pair {
    double d;
    int det, gt;
  };
  std::vector<Pair> pairs;
  for (std::size_t i = 0; i < det_xy.size(); ++i)
    for (std::size_t j = 0; j < gt_xy.size(); ++j) {
      const double d = (det_xy[i] - gt_xy[j]).norm();
      if (d <= gate_m) pairs.push_back({d, static_cast<int>(i), static_cast<int>(j)});
    }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) {
    if (a.d != b.d) return a.d < b.d;
    return a.det != b.det ? a.det < b.det : a.gt < b.gt;
  });
  std::vector<bool> det_used(det_xy.size(), false), gt_used(gt_xy.size(), false);
  Association out;
  for (const Pair& p : pairs) {
    if (det_used[p.det] || gt_used[p.gt]) continue;
    det_used[p.det] = gt_used[p.gt] = true;
    out.matches.push_back({p.det, p.gt, p.d, 0.0});
  }
  out.unmatched_det = unused(det_used);
  out.unmatched_gt = unused(gt_used);
  return out;
}

std::string MatchCriterion::name() const {
  char buf[48];
  if (kind == Kind::kCentreDistance)
    std::snprintf(buf, sizeof buf, "centre_%gm", threshold);
  else
    std::snprintf(buf, sizeof buf, "bev_iou_%g", threshold);
  return buf;
}

Association associate_by_confidence(const std::vector<Box3>& det, const std::vector<double>& conf,
                                    const std::vector<Box3>& gt, const MatchCriterion& c) {
  std::vector<int> order(det.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    const double ca = a < static_cast<int>(conf.size()) ? conf[a] : 1.0;
    const double cb = b < static_cast<int>(conf.size()) ? conf[b] : 1.0;
    return ca > cb;
  });
  std::vector<bool> det_used(det.size(), false), gt_used(gt.size(), false);
  Association out;
  const bool by_iou = c.kind == MatchCriterion::Kind::kBevIou;
  for (int i : order) {
    int best = -1;
    double best_score = 0, best_d = 0, best_iou = 0;
    for (std::size_t j = 0; j < gt.size(); ++j) {
      if (gt_used[j]) continue;
      const double d = (xy(det[i]) - xy(gt[j])).norm();
      const double iou = by_iou ? bev_iou(det[i], gt[j]) : 0.0;
      if (by_iou ? iou < c.threshold : d > c.threshold) continue;
      const double score = by_iou ? iou : -d;
      if (best < 0 || score > best_score) {
        best = static_cast<int>(j);
        best_score = score;
        best_d = d;
        best_iou = iou;
      }
    }
    if (best < 0) continue;
    det_used[i] = gt_used[best] = true;
    out.matches.push_back({i, best, best_d, best_iou});
  }
  out.unmatched_det = unused(det_used);
  out.unmatched_gt = unused(gt_used);
  return out;
}

std::vector<Eigen::Vector2d> bev_corners(const Box3& b) {
  const Eigen::Vector2d c = xy(b);
  const Eigen::Vector2d ax(std::cos(b.yaw_rad), std::sin(b.yaw_rad));
  const Eigen::Vector2d ay(-ax.y(), ax.x());
  const Eigen::Vector2d hx = 0.5 * b.length_m * ax, hy = 0.5 * b.width_m * ay;
  return {c - hx - hy, c + hx - hy, c + hx + hy, c - hx + hy};
}

double polygon_area(const std::vector<Eigen::Vector2d>& poly) {
  double a = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d& p = poly[i];
    const Eigen::Vector2d& q = poly[(i + 1) % poly.size()];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return 0.5 * a;
}

std::vector<Eigen::Vector2d> clip_convex(const std::vector<Eigen::Vector2d>& subject,
                                         const std::vector<Eigen::Vector2d>& clip) {
  std::vector<Eigen::Vector2d> out = subject;
  for (std::size_t e = 0; e < clip.size() && !out.empty(); ++e) {
    const Eigen::Vector2d a = clip[e], b = clip[(e + 1) % clip.size()];
    // Signed distance-like value: > 0 left of a->b (inside for a counter-clockwise clip).
    auto side = [&](const Eigen::Vector2d& p) {
      return (b.x() - a.x()) * (p.y() - a.y()) - (b.y() - a.y()) * (p.x() - a.x());
    };
    std::vector<Eigen::Vector2d> in = std::move(out);
    out.clear();
    for (std::size_t i = 0; i < in.size(); ++i) {
      const Eigen::Vector2d& p = in[i];
      const Eigen::Vector2d& q = in[(i + 1) % in.size()];
      const double sp = side(p), sq = side(q);
      if (sp >= 0) out.push_back(p);
      if ((sp >= 0) != (sq >= 0)) out.push_back(p + (q - p) * (sp / (sp - sq)));
    }
  }
  return out;
}

double bev_iou(const Box3& a, const Box3& b) {
  const double area_a = a.length_m * a.width_m, area_b = b.length_m * b.width_m;
  if (area_a <= 0 || area_b <= 0) return 0.0;
  const double inter = std::max(0.0, polygon_area(clip_convex(bev_corners(a), bev_corners(b))));
  const double uni = area_a + area_b - inter;
  return uni > 0 ? inter / uni : 0.0;
}

Box3 obstacle_box(const Obstacle& o) {
  Box3 b;
  b.centre = o.centre;
  b.length_m = o.length_m;
  b.width_m = o.width_m;
  b.height_m = o.height_m;
  b.yaw_rad = o.yaw_rad.value_or(0.0);
  return b;
}

}  // namespace lb::eval
