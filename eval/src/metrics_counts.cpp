// Hits, misses, false positives and PR counts of one frame, per scope (all, inside the ROI).
#include <algorithm>
#include <cmath>
#include <lb/eval/metrics_accum.hpp>
#include <lb/eval/metrics_stats.hpp>

namespace lb::eval::detail {

namespace {

// A static object's footprint with its rotation computed once (footprint_distance_m computes
// the same values per call), and the radius of its corners around the centre [m].
struct Footprint {
  Eigen::Vector2d centre;
  double c = 1.0, s = 0.0, half_l = 0.0, half_w = 0.0, radius_m = 0.0;
};

Footprint footprint(const Box3& b) {
  Footprint f;
  f.centre = b.centre.head<2>();
  f.c = std::cos(b.yaw_rad);
  f.s = std::sin(b.yaw_rad);
  f.half_l = 0.5 * b.length_m;
  f.half_w = 0.5 * b.width_m;
  f.radius_m = std::hypot(f.half_l, f.half_w);
  return f;
}

double distance_m(const Footprint& f, const Eigen::Vector2d& p) {
  const Eigen::Vector2d d = p - f.centre;
  const double lx = std::abs(f.c * d.x() + f.s * d.y()) - f.half_l;
  const double ly = std::abs(-f.s * d.x() + f.c * d.y()) - f.half_w;
  return std::hypot(std::max(lx, 0.0), std::max(ly, 0.0));
}

}  // namespace

double footprint_distance_m(const Box3& b, const Eigen::Vector2d& p) {
  return distance_m(footprint(b), p);
}

// The nearest visible static object within `gate_m` of each obstacle's centre (many obstacles
// may take one object: a long barrier often comes in several clusters), and its distance.
struct NearestStatic {
  const std::string* cls = nullptr;  // nullptr: none within the gate
  double distance_m = 0.0;
};

// An object whose centre is farther than its corner radius plus the best distance so far (with
// 1 mm to spare for rounding) cannot be nearer: its footprint distance is at least the centre
// distance less that radius. Skipping it changes no result; the park world has thousands of
// static objects and a 672-cell FCNN frame a hundred obstacles.
std::vector<NearestStatic> nearest_statics(const std::vector<Obstacle>& obs,
                                           const std::vector<StaticGt>& statics, double gate_m) {
  std::vector<Footprint> prints;
  prints.reserve(statics.size());
  for (const StaticGt& g : statics) prints.push_back(footprint(g.box_sensor));
  constexpr double kSpare_m = 1e-3;
  std::vector<NearestStatic> out(obs.size());
  for (std::size_t i = 0; i < obs.size(); ++i) {
    const Eigen::Vector2d p = obs[i].centre.head<2>();
    double best = gate_m;
    for (std::size_t k = 0; k < statics.size(); ++k) {
      const double reach = best + prints[k].radius_m + kSpare_m;
      if ((p - prints[k].centre).squaredNorm() > reach * reach) continue;
      const double d = distance_m(prints[k], p);
      if (d <= best && (!out[i].cls || d < best)) {
        best = d;
        out[i] = {&statics[k].cls, d};
      }
    }
  }
  return out;
}

FrameAssociations associate_frame(const std::vector<Box3>& gt, const std::vector<Obstacle>& obs,
                                  const std::vector<StaticGt>& statics, const MetricsConfig& c) {
  FrameAssociations a;
  std::vector<Eigen::Vector2d> det_xy, gt_xy;
  std::vector<Box3> det;
  for (const Obstacle& o : obs) {
    det_xy.push_back(o.centre.head<2>());
    det.push_back(obstacle_box(o));
    a.conf.push_back(o.confidence);
  }
  for (const Box3& b : gt) gt_xy.push_back(b.centre.head<2>());
  a.gate = associate_nearest(det_xy, gt_xy, c.gate_m);
  for (const MatchCriterion& k : c.pr_criteria)
    a.pr.push_back(associate_by_confidence(det, a.conf, gt, k));
  // One search over the wider of the two gates: the nearest object within it is also the
  // nearest within the narrower one when it lies that close.
  const double gate_m = std::max(c.static_gate_m, c.fp_near_static_m);
  for (const NearestStatic& n : nearest_statics(obs, statics, gate_m)) {
    a.static_cls.push_back(n.cls && n.distance_m <= c.static_gate_m ? n.cls : nullptr);
    a.near_cls.push_back(n.cls && n.distance_m <= c.fp_near_static_m ? n.cls : nullptr);
  }
  return a;
}

// A match with a ground truth outside the scope (don't care) is neither a hit nor a false
// positive; so is an unmatched obstacle outside it (KITTI's don't-care rule).
void count_scope(CountAccum& acc, const FrameAssociations& a, const Scope& s) {
  for (const Match& m : a.gate.matches) acc.hits += s.gt_counts[m.gt] ? 1 : 0;
  for (int j : a.gate.unmatched_gt) acc.misses += s.gt_counts[j] ? 1 : 0;
  for (int i : a.gate.unmatched_det) {
    if (!s.det_counts[i]) continue;
    if (a.static_cls[i]) {
      ++acc.statics[*a.static_cls[i]];  // a static object: rightly reported, not a false vehicle
      continue;
    }
    ++acc.fps;
    ++acc.fps_near[a.near_cls[i] ? *a.near_cls[i] : "none"];
  }
  if (acc.pr.size() != a.pr.size()) acc.pr.resize(a.pr.size());
  for (std::size_t k = 0; k < a.pr.size(); ++k) {
    PrAccum& p = acc.pr[k];
    for (const Match& m : a.pr[k].matches) {
      if (!s.gt_counts[m.gt]) continue;
      ++p.tp;
      add_scored(p.scored, a.conf[m.det], true);
    }
    for (int i : a.pr[k].unmatched_det) {
      if (!s.det_counts[i] || a.static_cls[i]) continue;
      ++p.fp;
      add_scored(p.scored, a.conf[i], false);
    }
    for (int j : a.pr[k].unmatched_gt) p.fn += s.gt_counts[j] ? 1 : 0;
  }
}

CountMetrics summarise(const CountAccum& a, const MetricsConfig& c) {
  CountMetrics m;
  m.hits = a.hits;
  m.misses = a.misses;
  m.false_positives = a.fps;
  m.precision = ratio(a.hits, a.hits + a.fps);
  m.recall = ratio(a.hits, a.hits + a.misses);
  m.static_detections = a.statics;
  m.false_positives_near_static = a.fps_near;
  for (std::size_t k = 0; k < c.pr_criteria.size(); ++k) {
    PrMetrics p;
    p.criterion = c.pr_criteria[k].name();
    if (k < a.pr.size()) {
      const PrAccum& q = a.pr[k];
      p.tp = q.tp;
      p.fp = q.fp;
      p.fn = q.fn;
      p.precision = ratio(q.tp, q.tp + q.fp);
      p.recall = ratio(q.tp, q.tp + q.fn);
      p.ap = average_precision_of_runs(q.scored, q.tp + q.fn);
    }
    m.pr.push_back(p);
  }
  return m;
}

}  // namespace lb::eval::detail
