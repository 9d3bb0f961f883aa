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

// The bounds are kept in locals: through p's members every store to p.c1 could alias them, so
// they were reloaded and compared with a branch per point (issue 25: the park world's ~60
// clusters a frame made this half the L-shape fit's time). The same values in the same order.
void project(const std::vector<Eigen::Vector2f>& pts, double theta, Projection& p) {
  const double c = std::cos(theta), s = std::sin(theta);
  const std::size_t n = pts.size();
  p.c1.resize(n);
  p.c2.resize(n);
  double* c1 = p.c1.data();
  double* c2 = p.c2.data();
  double c1_min = std::numeric_limits<double>::max(), c2_min = c1_min;
  double c1_max = std::numeric_limits<double>::lowest(), c2_max = c1_max;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = c * pts[i].x() + s * pts[i].y();
    const double b = -s * pts[i].x() + c * pts[i].y();
    c1[i] = a;
    c2[i] = b;
    c1_min = std::min(c1_min, a);
    c1_max = std::max(c1_max, a);
    c2_min = std::min(c2_min, b);
    c2_max = std::max(c2_max, b);
  }
  p.c1_min = c1_min;
  p.c1_max = c1_max;
  p.c2_min = c2_min;
  p.c2_max = c2_max;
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

// The population variance of v[0, n), summed in order (mean first, then the squares).
double variance(const double* v, std::size_t n) {
  if (n == 0) return 0.0;
  double mean = 0.0;
  for (std::size_t i = 0; i < n; ++i) mean += v[i];
  mean /= static_cast<double>(n);
  double var = 0.0;
  for (std::size_t i = 0; i < n; ++i) var += (v[i] - mean) * (v[i] - mean);
  return var / static_cast<double>(n);
}

// Zhang et al. 2017 Alg. 4: each point assigned to its nearer edge; minus the sum of the
// variances of the two sets of edge distances. Both candidates are stored and only the chosen
// set's count advances (no branch per point); the bounds in locals, as in project().
double variance_score(const Projection& p, std::vector<double>& e1, std::vector<double>& e2) {
  const std::size_t n = p.c1.size();
  e1.resize(n);
  e2.resize(n);
  double* d1s = e1.data();
  double* d2s = e2.data();
  const double* c1 = p.c1.data();
  const double* c2 = p.c2.data();
  const double c1_min = p.c1_min, c1_max = p.c1_max, c2_min = p.c2_min, c2_max = p.c2_max;
  std::size_t n1 = 0, n2 = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double d1 = edge_distance(c1[i], c1_min, c1_max);
    const double d2 = edge_distance(c2[i], c2_min, c2_max);
    const bool first = d1 < d2;
    d1s[n1] = d1;
    d2s[n2] = d2;
    n1 += first ? 1 : 0;
    n2 += first ? 0 : 1;
  }
  return -variance(d1s, n1) - variance(d2s, n2);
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
