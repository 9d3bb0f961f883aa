// Drop returns in rain and spray after Kilic et al. 2021 (LISA); the formulas and how the
// Monte Carlo is drawn: sensors/lidar_drops.hpp and docs/lidar.md, "Weather".
#include <algorithm>
#include <cmath>
#include <lb/sensors/lidar_drops.hpp>
#include <limits>

namespace lb {
namespace {

// Refractive index of water near 905 nm, as LISA takes it (m = 1.328).
constexpr double kWaterIndex = 1.328;
// Marshall and Palmer 1948, "The distribution of raindrops with size", J. Meteorol. 5:165, as
// Kilic et al. use it: N(D) = 8000 exp(-4.1 R^-0.21 D) [1/(m^3 mm)]; they sample from 0.05 mm.
constexpr double kMarshallPalmerN0 = 8000.0;
constexpr double kSmallestRainDropMm = 0.05;
// A beam through a spray of absurd density would draw without end; no configuration the
// loader accepts comes near (docs/lidar.md).
constexpr int kMaxDropsPerBeam = 10000;

double uniform01(std::mt19937_64& rng) {
  return std::uniform_real_distribution<double>(0.0, 1.0)(rng);
}

}  // namespace

DropPopulation rain_drops(double rain_rate_mmph) {
  DropPopulation p;
  if (!(rain_rate_mmph > 0.0)) return p;
  p.n0_per_m3_mm = kMarshallPalmerN0;
  p.lambda_per_mm = 4.1 * std::pow(rain_rate_mmph, -0.21);
  p.d_min_mm = kSmallestRainDropMm;
  return p;
}

DropPopulation spray_drops(double extinction_per_m, double mean_mm) {
  DropPopulation p;
  if (!(extinction_per_m > 0.0) || !(mean_mm > 0.0)) return p;
  const double mean_m = mean_mm * 1e-3;
  const double n_per_m3 = extinction_per_m / (M_PI * mean_m * mean_m);
  p.lambda_per_mm = 1.0 / mean_mm;
  p.n0_per_m3_mm = n_per_m3 * p.lambda_per_mm;  // n = n0 / lambda with d_min = 0
  return p;
}

double drops_per_m3(const DropPopulation& p) {
  return p.n0_per_m3_mm / p.lambda_per_mm * std::exp(-p.lambda_per_mm * p.d_min_mm);
}

double water_drop_reflectance() {
  const double r = (kWaterIndex - 1.0) / (kWaterIndex + 1.0);
  return r * r;
}

double drop_power(const DropOptics& o, double d_mm, double r_m, double tau) {
  const double beam_mm = 1e3 * o.divergence_rad * r_m;
  const double fill = std::min(1.0, (d_mm / beam_mm) * (d_mm / beam_mm));
  return water_drop_reflectance() * fill * std::exp(-2.0 * tau) / (r_m * r_m);
}

double min_visible_diameter_mm(const DropOptics& o, double r_m, double tau) {
  // rho_w (D / (theta r))^2 exp(-2 tau) / r^2 >= p_min  <=>  D >= theta r^2 sqrt(p_min e^2tau /
  // rho_w)
  const double beam_m = o.divergence_rad * r_m;
  const double d_m =
      beam_m * r_m * std::sqrt(o.min_power * std::exp(2.0 * tau) / water_drop_reflectance());
  if (d_m > beam_m) return std::numeric_limits<double>::infinity();  // even a full beam is weak
  return 1e3 * d_m;
}

double visible_drops_per_m(const DropPopulation& p, const DropOptics& o, double r_m, double tau) {
  if (p.n0_per_m3_mm <= 0.0 || r_m < o.min_range_m) return 0.0;
  const double d = std::max(p.d_min_mm, min_visible_diameter_mm(o, r_m, tau));
  if (!std::isfinite(d)) return 0.0;
  const double radius_m = 0.5 * o.divergence_rad * r_m;
  return p.n0_per_m3_mm / p.lambda_per_mm * std::exp(-p.lambda_per_mm * d) * M_PI * radius_m *
         radius_m;
}

double DropPath::expected_to(double r_m) const {
  if (expected.size() < 2 || r_m <= r0_m) return 0.0;
  const double x = std::min((r_m - r0_m) / step_m, double(expected.size() - 1));
  const std::size_t i = std::min(std::size_t(x), expected.size() - 2);
  return expected[i] + (x - double(i)) * (expected[i + 1] - expected[i]);
}

DropPath drop_path(const DropPopulation& p, const DropOptics& o, double r0_m, double r1_m,
                   int intervals, double tau0, double alpha_per_m) {
  DropPath path;
  path.drops = p;
  path.r0_m = r0_m;
  path.tau0 = tau0;
  path.alpha_per_m = alpha_per_m;
  if (!(r1_m > r0_m) || intervals < 1 || p.n0_per_m3_mm <= 0.0) return path;
  path.step_m = (r1_m - r0_m) / intervals;
  path.expected.assign(std::size_t(intervals) + 1, 0.0);
  double prev = visible_drops_per_m(p, o, r0_m, tau0);
  for (int i = 1; i <= intervals; ++i) {
    const double r = r0_m + i * path.step_m;
    const double f = visible_drops_per_m(p, o, r, path.tau_at(r));
    path.expected[std::size_t(i)] =
        path.expected[std::size_t(i - 1)] + 0.5 * (prev + f) * path.step_m;
    prev = f;
  }
  return path;
}

DropDraw draw_drops(const DropPath& path, const DropOptics& o, double r_end_m,
                    std::mt19937_64& rng) {
  DropDraw out;
  const double m = path.expected_to(r_end_m);
  if (!(m > 0.0)) return out;
  const int k = std::min(kMaxDropsPerBeam, std::poisson_distribution<int>(m)(rng));
  const DropPopulation& p = path.drops;
  for (int j = 0; j < k; ++j) {
    // The range: invert the running count (piecewise linear between the table's entries).
    const double u = uniform01(rng) * m;
    const auto it = std::upper_bound(path.expected.begin(), path.expected.end(), u);
    const std::size_t i = std::size_t(std::max<std::ptrdiff_t>(1, it - path.expected.begin())) - 1;
    const double e0 = path.expected[i],
                 e1 = path.expected[std::min(i + 1, path.expected.size() - 1)];
    const double r = path.r0_m + path.step_m * (double(i) + (e1 > e0 ? (u - e0) / (e1 - e0) : 0.0));
    const double tau = path.tau_at(r);
    const double d_vis = std::max(p.d_min_mm, min_visible_diameter_mm(o, r, tau));
    const double excess = -std::log(1.0 - uniform01(rng)) / p.lambda_per_mm;
    if (!std::isfinite(d_vis)) continue;  // the interpolated range fell where none is seen
    const double d = d_vis + excess;
    const double beam_mm = 1e3 * o.divergence_rad * r;
    const DropEcho e{r, drop_power(o, d, r, tau), std::min(1.0, (d / beam_mm) * (d / beam_mm)),
                     tau};
    if (e.power > out.strongest.power) out.strongest = e;
    if (e.range_m > out.furthest.range_m) out.furthest = e;
  }
  return out;
}

double spray_extinction_per_m(const SprayConfig& c, double speed_mps) {
  if (!c.enabled || !(speed_mps > 0.0)) return 0.0;
  return c.extinction_per_m * std::pow(speed_mps / c.reference_speed_mps, c.speed_exponent);
}

}  // namespace lb
