#include <lb/detectors/lshape.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace lb {
namespace {

struct Projection {
  std::vector<double> c1, c2;  // [m] coordinates along e1 and e2
  double c1_min, c1_max, c2_min, c2_max;
};

void project(const std::vector<Eigen::Vector2f>& pts, double theta, Projection& p) {
  const double c = std::cos(theta), s = std::sin(theta);
  p.c1.resize(pts.size());
  p.c2.resize(pts.size());
  p.c1_min = p.c2_min = std::numeric_limits<double>::max();
  p.c1_max = p.c2_max = std::numeric_limits<double>::lowest();
  for (std::size_t i = 0; i < pts.size(); ++i) {
    p.c1[i] = c * pts[i].x() + s * pts[i].y();
    p.c2[i] = -s * pts[i].x() + c * pts[i].y();
    p.c1_min = std::min(p.c1_min, p.c1[i]);
    p.c1_max = std::max(p.c1_max, p.c1[i]);
    p.c2_min = std::min(p.c2_min, p.c2[i]);
    p.c2_max = std::max(p.c2_max, p.c2[i]);
  }
}

// Distance of each point to the nearer of the two parallel edges of each axis (Alg. 3, 4).
double edge_distance(double v, double lo, double hi) { return std::min(hi - v, v - lo); }

// Zhang et al. 2017 Alg. 3: sum of 1 / max(min(d1, d2), d0).
double closeness(const Projection& p, double d0) {
  double score = 0.0;
  for (std::size_t i = 0; i < p.c1.size(); ++i) {
    const double d1 = edge_distance(p.c1[i], p.c1_min, p.c1_max);
    const double d2 = edge_distance(p.c2[i], p.c2_min, p.c2_max);
    score += 1.0 / std::max(std::min(d1, d2), d0);
  }
  return score;
}

double variance(const std::vector<double>& v) {
  if (v.empty()) return 0.0;
  double mean = 0.0;
  for (double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  double var = 0.0;
  for (double x : v) var += (x - mean) * (x - mean);
  return var / static_cast<double>(v.size());
}

// Zhang et al. 2017 Alg. 4: each point assigned to its nearer edge; minus the sum of the
// variances of the two sets of edge distances.
double variance_score(const Projection& p, std::vector<double>& e1, std::vector<double>& e2) {
  e1.clear();
  e2.clear();
  for (std::size_t i = 0; i < p.c1.size(); ++i) {
    const double d1 = edge_distance(p.c1[i], p.c1_min, p.c1_max);
    const double d2 = edge_distance(p.c2[i], p.c2_min, p.c2_max);
    (d1 < d2 ? e1 : e2).push_back(d1 < d2 ? d1 : d2);
  }
  return -variance(e1) - variance(e2);
}

struct Scorer {
  const std::vector<Eigen::Vector2f>& pts;
  const LShapeConfig& cfg;
  Projection p;
  std::vector<double> e1, e2;
  double operator()(double theta) {
    project(pts, theta, p);
    return cfg.criterion == LShapeCriterion::kCloseness ? closeness(p, cfg.closeness_min_distance_m)
                                                        : variance_score(p, e1, e2);
  }
};

// Best heading on [lo, hi) with the given step.
double search(Scorer& score, double lo, double hi, double step, double& best_score) {
  double best = lo;
  best_score = std::numeric_limits<double>::lowest();
  for (double theta = lo; theta < hi - 1e-12; theta += step) {
    const double s = score(theta);
    if (s > best_score) {
      best_score = s;
      best = theta;
    }
  }
  return best;
}

}  // namespace

Rectangle2d fit_lshape(const std::vector<Eigen::Vector2f>& points_xy, const LShapeConfig& config) {
  Rectangle2d out;
  if (points_xy.size() < 2) return out;
  // Work about the centroid: keeps the projections well conditioned far from the sensor.
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : points_xy) mean += p.cast<double>();
  mean /= static_cast<double>(points_xy.size());
  std::vector<Eigen::Vector2f> local(points_xy.size());
  for (std::size_t i = 0; i < points_xy.size(); ++i)
    local[i] = (points_xy[i].cast<double>() - mean).cast<float>();
  // The coarse search on an even subsample (cost ~ angles x points), the refinement on all.
  std::vector<Eigen::Vector2f> coarse;
  const std::size_t max_pts = static_cast<std::size_t>(std::max(config.coarse_max_points, 2));
  const std::size_t stride = (local.size() + max_pts - 1) / max_pts;
  for (std::size_t i = 0; i < local.size(); i += stride) coarse.push_back(local[i]);
  Scorer coarse_score{coarse, config, {}, {}, {}};
  Scorer score{local, config, {}, {}, {}};
  const double step = std::max(config.angle_step_deg, 1e-3) * M_PI / 180.0;
  double best_score = 0.0;
  double theta = search(coarse_score, 0.0, M_PI / 2.0, step, best_score);
  if (config.refine_step_deg > 0.0) {
    theta = search(score, theta - step, theta + step, config.refine_step_deg * M_PI / 180.0,
                   best_score);
  }
  project(local, theta, score.p);
  const Projection& p = score.p;
  const Eigen::Vector2d e1(std::cos(theta), std::sin(theta)), e2(-e1.y(), e1.x());
  out.ok = true;
  out.centre = mean + 0.5 * (p.c1_min + p.c1_max) * e1 + 0.5 * (p.c2_min + p.c2_max) * e2;
  out.length_m = p.c1_max - p.c1_min;
  out.width_m = p.c2_max - p.c2_min;
  out.yaw_rad = theta;
  if (out.width_m > out.length_m) {
    std::swap(out.length_m, out.width_m);
    out.yaw_rad += M_PI / 2.0;
  }
  // Into (-pi/2, pi/2]: a rectangle is symmetric under a half turn.
  while (out.yaw_rad > M_PI / 2.0) out.yaw_rad -= M_PI;
  while (out.yaw_rad <= -M_PI / 2.0) out.yaw_rad += M_PI;
  return out;
}

}  // namespace lb
