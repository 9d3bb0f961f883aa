// Periodic (closed) interpolating cubic spline in chord-length parameter.
// For knots t_i with spacing h_i = t_{i+1} - t_i, the second derivatives M_i satisfy the
// C2 conditions (de Boor, "A Practical Guide to Splines", ch. IV):
//   h_{i-1} M_{i-1} + 2 (h_{i-1} + h_i) M_i + h_i M_{i+1}
//     = 6 [(P_{i+1} - P_i) / h_i - (P_i - P_{i-1}) / h_{i-1}],
// with indices taken modulo n: a cyclic tridiagonal system, solved by Sherman-Morrison.
#include <algorithm>
#include <cmath>
#include <lb/sim/track.hpp>
#include <stdexcept>

namespace lb {
namespace {

// Solves the cyclic tridiagonal system a_i x_{i-1} + b_i x_i + c_i x_{i+1} = r_i (i mod n),
// n >= 3, for two right-hand sides at once (x and y), by Sherman-Morrison on a Thomas solve.
std::vector<Eigen::Vector2d> solve_cyclic(const std::vector<double>& a,
                                          const std::vector<double>& b,
                                          const std::vector<double>& c,
                                          const std::vector<Eigen::Vector2d>& r) {
  const size_t n = b.size();
  if (n < 3) throw std::invalid_argument("cyclic system needs n >= 3");
  const double gamma = -b[0];
  std::vector<double> bb(b);
  bb[0] = b[0] - gamma;
  bb[n - 1] = b[n - 1] - a[0] * c[n - 1] / gamma;
  // Thomas forward sweep shared by both solves (same matrix).
  std::vector<double> cp(n), denom(n);
  denom[0] = bb[0];
  cp[0] = c[0] / denom[0];
  for (size_t i = 1; i < n; ++i) {
    denom[i] = bb[i] - a[i] * cp[i - 1];
    cp[i] = c[i] / denom[i];
  }
  auto thomas = [&](auto rhs) {
    using V = typename decltype(rhs)::value_type;
    std::vector<V> x(n);
    x[0] = rhs[0] / denom[0];
    for (size_t i = 1; i < n; ++i) x[i] = (rhs[i] - a[i] * x[i - 1]) / denom[i];
    for (size_t i = n - 1; i-- > 0;) x[i] = x[i] - cp[i] * x[i + 1];
    return x;
  };
  const std::vector<Eigen::Vector2d> x = thomas(r);
  std::vector<double> u(n, 0.0);
  u[0] = gamma;
  u[n - 1] = c[n - 1];
  const std::vector<double> z = thomas(u);
  // v = (1, 0, ..., 0, a_0 / gamma)
  const double vz = z[0] + a[0] / gamma * z[n - 1];
  const Eigen::Vector2d vx = x[0] + a[0] / gamma * x[n - 1];
  const Eigen::Vector2d f = vx / (1.0 + vz);
  std::vector<Eigen::Vector2d> out(n);
  for (size_t i = 0; i < n; ++i) out[i] = x[i] - f * z[i];
  return out;
}

}  // namespace

PeriodicSpline2d::PeriodicSpline2d(const std::vector<Eigen::Vector2d>& points) : points_(points) {
  const size_t n = points_.size();
  if (n < 3) throw std::invalid_argument("a periodic spline needs at least 3 points");
  knots_t_ = {0.0};  // (not assign(n + 1): GCC 12 -Walloc-size-larger-than false positive)
  std::vector<double> h(n);
  for (size_t i = 0; i < n; ++i) {
    h[i] = (points_[(i + 1) % n] - points_[i]).norm();
    if (!(h[i] > 1e-9)) throw std::invalid_argument("consecutive control points coincide");
    knots_t_.push_back(knots_t_.back() + h[i]);
  }
  std::vector<double> a(n), b(n), c(n);
  std::vector<Eigen::Vector2d> r(n);
  for (size_t i = 0; i < n; ++i) {
    const size_t im = (i + n - 1) % n, ip = (i + 1) % n;
    a[i] = h[im];
    b[i] = 2.0 * (h[im] + h[i]);
    c[i] = h[i];
    r[i] = 6.0 * ((points_[ip] - points_[i]) / h[i] - (points_[i] - points_[im]) / h[im]);
  }
  second_ = solve_cyclic(a, b, c, r);
}

PeriodicSpline2d::Eval PeriodicSpline2d::eval(double t) const {
  const double T = period();
  t = std::fmod(t, T);
  if (t < 0.0) t += T;
  // Segment i with knots_t_[i] <= t < knots_t_[i+1].
  auto it = std::upper_bound(knots_t_.begin(), knots_t_.end(), t);
  size_t i = static_cast<size_t>(it - knots_t_.begin());
  i = i == 0 ? 0 : i - 1;
  if (i >= points_.size()) i = points_.size() - 1;
  const size_t j = (i + 1) % points_.size();
  const double h = knots_t_[i + 1] - knots_t_[i];
  const double B = (t - knots_t_[i]) / h, A = 1.0 - B;
  const Eigen::Vector2d& Mi = second_[i];
  const Eigen::Vector2d& Mj = second_[j];
  Eval e;
  e.r = A * points_[i] + B * points_[j] +
        ((A * A * A - A) * Mi + (B * B * B - B) * Mj) * (h * h / 6.0);
  e.d1 = (points_[j] - points_[i]) / h - (3.0 * A * A - 1.0) / 6.0 * h * Mi +
         (3.0 * B * B - 1.0) / 6.0 * h * Mj;
  e.d2 = A * Mi + B * Mj;
  return e;
}

}  // namespace lb
