#include <algorithm>
#include <cmath>
#include <lb/sensors/lidar_weather.hpp>

namespace lb {
namespace {

// The sensor constants of Hahner et al. 2021's fog model (their ParameterSet, for the
// HDL-64 of the Seeing Through Fog data): half-power pulse width tau_H, and the ranges where the
// receiver's field of view starts (R1) and ends (R2) overlapping the transmitted beam, the
// overlap xi(R) linear between them.
constexpr double kLightSpeedMps = 299792458.0;
constexpr double kTauHS = 20e-9;
constexpr double kOverlapStartM = 0.9, kOverlapFullM = 1.0;
// Hahner et al.'s hard-target reflectivity Gamma (beta_0 = Gamma / pi) against which the fog
// return is scaled: their simulation treats every point as this target, so whether fog wins does
// not depend on the point's own reflectivity (its intensity cancels).
constexpr double kHahnerGamma = 1e-6;
// Past R2 + c tau_H every R' of the integral is past the overlap and I(R) only falls: the table
// ends there (rounded up).
constexpr double kTableEndM = 10.0;
constexpr int kSimpsonIntervals = 400;  // even
// Goodin et al.'s simulator MAVS (src/sensors/lidar/lidar.cpp, Lidar::TraceRain) moves every
// return in rain by a uniform error of up to 1.5 cm, whatever the rate.
constexpr double kRainRangeNoiseM = 0.015;
// The running count of visible rain drops along a beam, tabulated every 1 cm (the count rises
// within the first ~15 m, where drops can be seen at all).
constexpr double kRainTableStepM = 0.01;
// A spray span's running count: intervals over the span (at most ~10 m inside one volume).
constexpr int kSprayIntervals = 32;

double overlap(double r_m) {
  if (r_m <= kOverlapStartM) return 0.0;
  if (r_m >= kOverlapFullM) return 1.0;
  return (r_m - kOverlapStartM) / (kOverlapFullM - kOverlapStartM);
}

// I(R) by Simpson's rule over the pulse, t in [0, 2 tau_H].
double fog_integral(double alpha, double r_m) {
  const double h = 2.0 * kTauHS / kSimpsonIntervals;
  double sum = 0.0;
  for (int k = 0; k <= kSimpsonIntervals; ++k) {
    const double t = k * h, rp = r_m - kLightSpeedMps * t / 2.0;
    if (rp <= kOverlapStartM) continue;  // no overlap (and no 1/0 at R' = 0)
    const double s = std::sin(M_PI * t / (2.0 * kTauHS));
    const double f = s * s * std::exp(-2.0 * alpha * rp) * overlap(rp) / (rp * rp);
    sum += f * (k == 0 || k == kSimpsonIntervals ? 1.0 : (k % 2 ? 4.0 : 2.0));
  }
  return sum * h / 3.0;
}

std::vector<FogPeak> fog_peaks(double alpha, double step_m) {
  const int n = int(std::lround(kTableEndM / step_m));
  std::vector<FogPeak> peaks(std::size_t(n) + 1);
  FogPeak best;
  for (int i = 0; i <= n; ++i) {
    const double r = i * step_m, v = fog_integral(alpha, r);
    if (v > best.integral_s_per_m2) best = {r - kLightSpeedMps * kTauHS / 2.0, v};
    peaks[std::size_t(i)] = best;
  }
  return peaks;
}

double round_half_up(double x) { return std::floor(x + 0.5); }

}  // namespace

double fog_extinction_per_m(double v) { return std::log(20.0) / v; }
double fog_backscatter_per_m_sr(double v) { return 0.046 / v; }
double rain_extinction_per_m(double r) { return r > 0.0 ? 0.01 * std::pow(r, 0.6) : 0.0; }
double two_way_transmission(double alpha, double range_m) {
  return std::exp(-2.0 * alpha * range_m);
}

FogPeak Atmosphere::fog_peak(double r0_m) const {
  if (peaks.empty() || !(r0_m >= 0.0)) return {};
  const double i = std::floor(r0_m / table_step_m);  // grid ranges R <= r0
  return peaks[std::size_t(std::min(i, double(peaks.size() - 1)))];
}

Atmosphere make_atmosphere(const Weather& w, const DropOptics& optics) {
  Atmosphere a;
  a.optics = optics;
  a.alpha_per_m = rain_extinction_per_m(w.rain_rate_mmph);
  if (w.rain_rate_mmph > 0.0) a.rain_range_noise_m = kRainRangeNoiseM;
  a.wet_road = w.wet_road;
  if (w.wet_road) a.wet_internal_reflectance = water_internal_reflectance();
  if (w.visibility_m) {
    a.alpha_per_m += fog_extinction_per_m(*w.visibility_m);
    a.beta_per_m_sr = fog_backscatter_per_m_sr(*w.visibility_m);
    // Rain, when there is some, attenuates the backscatter's path too.
    a.peaks = fog_peaks(a.alpha_per_m, a.table_step_m);
  }
  if (w.rain_rate_mmph > 0.0) {  // fog and rain both dim the drops: tau(r) = alpha r
    const double r0 = optics.min_range_m, r1 = optics.max_range_m;
    const int n = std::max(1, int(std::lround((r1 - r0) / kRainTableStepM)));
    a.rain = drop_path(rain_drops(w.rain_rate_mmph), optics, r0, r1, n, a.alpha_per_m * r0,
                       a.alpha_per_m);
  }
  if (w.wet_road) a.spray = w.spray;  // spray only on a wet road
  return a;
}

namespace detail {
namespace {

// The water film's Fresnel terms on road returns (retroreflective paint keeps its beads' gain).
void apply_wet_road(const Atmosphere& a, std::vector<SelectedEcho>& echoes) {
  for (auto& se : echoes) {
    const MaterialInfo& m = material_info(se.echo.label.material);
    if (!is_road_surface(se.echo.label.material) || m.retroreflective) continue;
    const double k =
        wet_surface_return_ratio(se.echo.cos_incidence, m.reflectivity, a.wet_internal_reflectance);
    se.echo.power *= k;
    se.echo.intensity = round_half_up(se.echo.intensity * k);
  }
}

}  // namespace

void apply_atmosphere(const Atmosphere& a, ReturnMode mode, std::vector<SelectedEcho>& echoes) {
  if (echoes.empty()) return;  // Hahner et al. turn points into fog points; a miss has none
  if (a.wet_road) apply_wet_road(a, echoes);
  const Echo clear = echoes[0].echo;  // the strongest (or last) as in clear air
  double r0 = clear.range_m;
  for (auto& se : echoes) {
    r0 = std::min(r0, se.echo.range_m);
    const double t = two_way_transmission(a.alpha_per_m, se.echo.range_m);
    se.echo.power *= t;
    se.echo.intensity = round_half_up(se.echo.intensity * t);
  }
  if (a.beta_per_m_sr <= 0.0 || mode == ReturnMode::kLast) return;
  const FogPeak peak = a.fog_peak(r0);
  // The fog return relative to the clear hard return: P_soft / P_hard = I R0^2 beta / beta_0.
  const double ratio = peak.integral_s_per_m2 * r0 * r0 * a.beta_per_m_sr * M_PI / kHahnerGamma;
  if (!(clear.power * ratio > echoes[0].echo.power)) return;  // the hard target stays strongest
  Echo fog;
  fog.range_m = peak.range_m;
  fog.power = clear.power * ratio;
  fog.intensity = std::min(255.0, round_half_up(clear.intensity * ratio));
  if (mode == ReturnMode::kDual) {  // fog strongest, the hard target's last return after it
    const SelectedEcho last{echoes.back().echo, 1};
    echoes = {{fog, 0}, last};
  } else {
    echoes = {{fog, 0}};
  }
}

namespace {

// A drop as an echo: its power and reflectivity-like intensity (rho_w x fill, attenuated), no
// labels (material unknown, actor 0), like a fog return.
Echo drop_echo(const DropEcho& d, double spray_t) {
  Echo e;
  e.range_m = d.range_m;
  e.power = d.power * spray_t;
  e.intensity =
      round_half_up(100.0 * water_drop_reflectance() * d.fill * std::exp(-2.0 * d.tau) * spray_t);
  return e;
}

}  // namespace

void apply_drops(const Atmosphere& a, ReturnMode mode, const std::vector<SpraySpan>& spans,
                 std::mt19937_64& rng, std::vector<SelectedEcho>& echoes) {
  double r_end = a.optics.max_range_m;  // drops in front of the nearest echo only
  for (auto& se : echoes) {
    r_end = std::min(r_end, se.echo.range_m);
    if (spans.empty()) continue;
    const double t = spray_transmission(spans, se.echo.range_m);
    se.echo.power *= t;
    se.echo.intensity = round_half_up(se.echo.intensity * t);
  }
  Echo strongest, furthest;
  const auto take = [&](const DropDraw& d, bool behind_spray) {
    const auto t = [&](const DropEcho& e) {
      return behind_spray ? spray_transmission(spans, e.range_m) : 1.0;
    };
    if (d.strongest.power > 0.0) {
      const Echo e = drop_echo(d.strongest, t(d.strongest));
      if (e.power > strongest.power) strongest = e;
    }
    if (d.furthest.power > 0.0 && d.furthest.range_m > furthest.range_m)
      furthest = drop_echo(d.furthest, t(d.furthest));
  };
  if (!a.rain.expected.empty()) take(draw_drops(a.rain, a.optics, r_end, rng), !spans.empty());
  for (const SpraySpan& s : spans) {
    const double r0 = std::max(s.enter_m, a.optics.min_range_m), r1 = std::min(s.leave_m, r_end);
    if (!(r1 > r0)) continue;
    const DropPath path = drop_path(s.box->drops, a.optics, r0, r1, kSprayIntervals,
                                    a.alpha_per_m * r0, a.alpha_per_m + s.box->alpha_per_m);
    take(draw_drops(path, a.optics, r1, rng), false);
  }
  if (mode == ReturnMode::kLast) {  // a drop only where the target is missing or too weak
    if (furthest.power > 0.0 && (echoes.empty() || echoes.back().echo.power < a.optics.min_power))
      echoes = {{furthest, 0}};
    return;
  }
  if (!(strongest.power > 0.0)) return;
  if (!echoes.empty() && !(strongest.power > echoes[0].echo.power)) return;
  if (mode == ReturnMode::kDual && !echoes.empty()) {
    const SelectedEcho last{echoes.back().echo, 1};
    echoes = {{strongest, 0}, last};
  } else {
    echoes = {{strongest, 0}};
  }
}

}  // namespace detail
}  // namespace lb
