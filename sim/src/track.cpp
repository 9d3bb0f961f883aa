// The track model: a C2 periodic cubic spline through the control points of the closed
// centreline, re-parameterised by exact arc length (Gauss-Legendre quadrature of |dr/dt|) and
// tabulated every ~0.5 m. Lookups interpolate the spline parameter between table entries
// (cubic Hermite in s, using dt/ds at both ends) and evaluate the spline itself, so position,
// heading and curvature stay continuous, across the closure too.
#include <algorithm>
#include <cmath>
#include <lb/core/error.hpp>
#include <lb/sim/track.hpp>
#include <limits>
#include <stdexcept>

namespace lb {
namespace {

constexpr double kTableDs_m = 0.5;       // target spacing of the table
constexpr double kSubInterval_m = 0.25;  // quadrature sub-interval of the spline parameter

// 5-point Gauss-Legendre on [0, 1]: exact for polynomials of degree 9.
constexpr double kGlX[5] = {0.04691007703066800, 0.23076534494715845, 0.5, 0.76923465505284155,
                            0.95308992296933200};
constexpr double kGlW[5] = {0.11846344252809454, 0.23931433524968324, 0.28444444444444444,
                            0.23931433524968324, 0.11846344252809454};

double arc_length(const PeriodicSpline2d& sp, double t0, double t1) {
  double sum = 0.0;
  for (int k = 0; k < 5; ++k) sum += kGlW[k] * sp.eval(t0 + kGlX[k] * (t1 - t0)).d1.norm();
  return sum * (t1 - t0);
}

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

std::vector<Eigen::Vector2d> control_points(const TrackDescription& d) {
  std::vector<Eigen::Vector2d> pts = d.polyline;
  // A closing point equal to the first is implied by periodicity: drop it.
  if (pts.size() > 1 && (pts.back() - pts.front()).norm() < 1e-9) pts.pop_back();
  const std::string file = d.name.empty() ? "(track)" : d.name;
  if (pts.size() < 4) throw ConfigError(file, 0, "polyline", "needs at least 4 points");
  for (size_t i = 0; i < pts.size(); ++i)
    if ((pts[(i + 1) % pts.size()] - pts[i]).norm() < 1e-6)
      throw ConfigError(file, 0, "polyline", "duplicate consecutive point " + std::to_string(i));
  return pts;
}

}  // namespace

double wrap_s(double s_m, double length_m) {
  if (!(length_m > 0.0)) return 0.0;
  double s = std::fmod(s_m, length_m);
  if (s < 0.0) s += length_m;
  if (s >= length_m) s = 0.0;  // fmod of a tiny negative number can round up to length
  return s;
}

Track::Track(TrackDescription desc) : desc_(std::move(desc)), spline_(control_points(desc_)) {
  build_table();
  build_grid();
}

TrackSample Track::sample_at_t(double t, double s_m) const {
  const PeriodicSpline2d::Eval e = spline_.eval(t);
  TrackSample out;
  out.s_m = s_m;
  out.position = e.r;
  out.heading_rad = std::atan2(e.d1.y(), e.d1.x());
  const double speed = e.d1.norm();
  out.curvature_1pm = cross(e.d1, e.d2) / (speed * speed * speed);
  return out;
}

void Track::build_table() {
  // Cumulative arc length at the start of fine sub-intervals of the spline parameter.
  std::vector<double> sub_t, sub_s;
  double s = 0.0;
  for (size_t i = 0; i < spline_.size(); ++i) {
    const double t0 = spline_.knot_t(i), t1 = spline_.knot_t(i + 1);
    const int m = std::max(1, static_cast<int>(std::ceil((t1 - t0) / kSubInterval_m)));
    for (int k = 0; k < m; ++k) {
      const double a = t0 + (t1 - t0) * k / m, b = t0 + (t1 - t0) * (k + 1) / m;
      sub_t.push_back(a);
      sub_s.push_back(s);
      s += arc_length(spline_, a, b);
    }
  }
  sub_t.push_back(spline_.period());
  sub_s.push_back(s);
  length_m_ = s;
  const size_t n = std::max<size_t>(8, static_cast<size_t>(std::llround(length_m_ / kTableDs_m)));
  table_ds_m_ = length_m_ / static_cast<double>(n);
  table_.resize(n);
  table_t_.resize(n);
  table_dtds_.resize(n);
  size_t j = 0;
  for (size_t k = 0; k < n; ++k) {
    const double target = static_cast<double>(k) * table_ds_m_;
    while (j + 2 < sub_s.size() && sub_s[j + 1] <= target) ++j;
    // Newton on S(t) = target inside sub-interval j; S is monotone, dS/dt = |dr/dt|.
    const double ta = sub_t[j], tb = sub_t[j + 1];
    double t = ta + (target - sub_s[j]) / (sub_s[j + 1] - sub_s[j]) * (tb - ta);
    for (int it = 0; it < 6; ++it) {
      const double err = sub_s[j] + arc_length(spline_, ta, t) - target;
      t = std::clamp(t - err / spline_.eval(t).d1.norm(), ta, tb);
      if (std::abs(err) < 1e-10) break;
    }
    table_t_[k] = t;
    table_[k] = sample_at_t(t, target);
    table_dtds_[k] = 1.0 / spline_.eval(t).d1.norm();
  }
}

TrackSample Track::at(double s_m) const {
  const double s = wrap_s(s_m, length_m_);
  const size_t n = table_.size();
  const size_t k = std::min(n - 1, static_cast<size_t>(s / table_ds_m_));
  const size_t k1 = (k + 1) % n;
  const double t0 = table_t_[k];
  const double t1 = k1 == 0 ? spline_.period() + table_t_[0] : table_t_[k1];
  // Cubic Hermite interpolation of t(s) on [s_k, s_k + ds].
  const double h = table_ds_m_, u = (s - table_[k].s_m) / h;
  const double u2 = u * u, u3 = u2 * u;
  const double t = (2 * u3 - 3 * u2 + 1) * t0 + (u3 - 2 * u2 + u) * h * table_dtds_[k] +
                   (-2 * u3 + 3 * u2) * t1 + (u3 - u2) * h * table_dtds_[k1];
  return sample_at_t(t, s);
}

Eigen::Vector2d Track::point(double s_m, double lateral_m) const {
  const TrackSample c = at(s_m);
  const Eigen::Vector2d left(-std::sin(c.heading_rad), std::cos(c.heading_rad));
  return c.position + lateral_m * left;
}

double Track::lane_offset_m(int lane) const {
  return (lane + 0.5) * desc_.lane_width_m - road_width_m() / 2.0;
}

std::vector<TrackSample> Track::sample(double ds_m) const {
  if (!(ds_m > 0.0)) throw std::invalid_argument("Track::sample: ds_m must be positive");
  std::vector<TrackSample> out;
  // The last sample lies before the end: s = length would repeat s = 0.
  const size_t n = static_cast<size_t>(std::ceil(length_m_ / ds_m - 1e-9));
  out.reserve(n);
  for (size_t i = 0; i < n; ++i) out.push_back(at(static_cast<double>(i) * ds_m));
  return out;
}

void Track::build_grid() {
  Eigen::Vector2d lo = table_[0].position, hi = lo;
  for (const TrackSample& t : table_) {
    lo = lo.cwiseMin(t.position);
    hi = hi.cwiseMax(t.position);
  }
  grid_lo_ = lo;
  grid_nx_ = static_cast<int>((hi.x() - lo.x()) / grid_cell_m_) + 1;
  grid_ny_ = static_cast<int>((hi.y() - lo.y()) / grid_cell_m_) + 1;
  std::vector<int> cell_of(table_.size());
  grid_start_.assign(static_cast<size_t>(grid_nx_) * grid_ny_ + 1, 0);
  for (size_t i = 0; i < table_.size(); ++i) {
    const Eigen::Vector2d d = (table_[i].position - lo) / grid_cell_m_;
    const int cx = std::min(grid_nx_ - 1, static_cast<int>(d.x()));
    const int cy = std::min(grid_ny_ - 1, static_cast<int>(d.y()));
    cell_of[i] = cy * grid_nx_ + cx;
    ++grid_start_[cell_of[i] + 1];
  }
  for (size_t c = 1; c < grid_start_.size(); ++c) grid_start_[c] += grid_start_[c - 1];
  grid_items_.resize(table_.size());
  std::vector<int> fill(grid_start_.begin(), grid_start_.end() - 1);
  for (size_t i = 0; i < table_.size(); ++i) grid_items_[fill[cell_of[i]]++] = static_cast<int>(i);
}

size_t Track::nearest_table_index(const Eigen::Vector2d& p) const {
  const Eigen::Vector2d d = (p - grid_lo_) / grid_cell_m_;
  const int cx = std::clamp(static_cast<int>(std::floor(d.x())), 0, grid_nx_ - 1);
  const int cy = std::clamp(static_cast<int>(std::floor(d.y())), 0, grid_ny_ - 1);
  double best = std::numeric_limits<double>::infinity();
  size_t best_i = 0;
  const int max_ring = std::max(grid_nx_, grid_ny_);
  for (int r = 0; r <= max_ring; ++r) {
    // Cells in rings >= r lie at least (r - 1) cells from the query point.
    if (best <= (r - 1) * grid_cell_m_) break;
    for (int y = cy - r; y <= cy + r; ++y) {
      if (y < 0 || y >= grid_ny_) continue;
      const bool edge_row = (y == cy - r || y == cy + r);
      for (int x = cx - r; x <= cx + r; x += (edge_row ? 1 : 2 * r)) {
        if (x >= 0 && x < grid_nx_) {
          const int c = y * grid_nx_ + x;
          for (int q = grid_start_[c]; q < grid_start_[c + 1]; ++q) {
            const double dist = (table_[grid_items_[q]].position - p).norm();
            if (dist < best) best = dist, best_i = static_cast<size_t>(grid_items_[q]);
          }
        }
        if (r == 0) break;
      }
    }
  }
  return best_i;
}

TrackProjection Track::project(const Eigen::Vector2d& p) const {
  double s = table_[nearest_table_index(p)].s_m;
  // Newton on the foot-point condition (p - c(s)) . T(s) = 0; the derivative of that
  // condition is -(1 - kappa * lateral).
  TrackProjection out;
  for (int it = 0; it < 8; ++it) {
    const TrackSample c = at(s);
    const Eigen::Vector2d T(std::cos(c.heading_rad), std::sin(c.heading_rad));
    const Eigen::Vector2d N(-T.y(), T.x());
    const Eigen::Vector2d d = p - c.position;
    out.s_m = c.s_m;
    out.lateral_m = d.dot(N);
    const double denom = std::max(0.2, 1.0 - c.curvature_1pm * out.lateral_m);
    const double step = std::clamp(d.dot(T) / denom, -table_ds_m_, table_ds_m_);
    if (std::abs(step) < 1e-9) break;
    s = wrap_s(s + step, length_m_);
  }
  return out;
}

const TrackSection* Track::section_at(double s_m) const {
  // Sections are half-open [from, to); where they nest (Curva del Serraglio inside the
  // Serraglio straight) the shortest, most specific one wins.
  const double s = wrap_s(s_m, length_m_);
  const TrackSection* best = nullptr;
  for (const TrackSection& sec : desc_.sections)
    if (s >= sec.s_from_m && s < sec.s_to_m &&
        (!best || sec.s_to_m - sec.s_from_m < best->s_to_m - best->s_from_m))
      best = &sec;
  return best;
}

const TrackSection* Track::find_section(const std::string& name) const {
  for (const TrackSection& sec : desc_.sections)
    if (sec.name == name) return &sec;
  return nullptr;
}

int Track::orientation() const {
  // Shoelace formula over the table: twice the signed enclosed area.
  double area2 = 0.0;
  for (size_t i = 0; i < table_.size(); ++i)
    area2 += cross(table_[i].position, table_[(i + 1) % table_.size()].position);
  return area2 >= 0.0 ? 1 : -1;
}

}  // namespace lb
