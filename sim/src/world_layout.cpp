// Where things go across the track: stations along s (short segments on curves, long on
// straights) and, per side, the run-off width, barrier and wall offsets, which widen smoothly
// on the outside of corners and are clamped on the inside of tight ones (an offset curve
// beyond the radius of curvature folds over itself).
#include <algorithm>
#include <cmath>
#include <lb/sim/track.hpp>

#include "world_internal.hpp"

namespace lb::world {
namespace {

constexpr double kInsideClampFraction = 0.8;  // of the local radius of curvature
constexpr double kLocalWindow_m = 10.0;       // curvature neighbourhood for clamps and kerbs

// Curvature every ~1 m around the lap.
struct CurvatureTable {
  double ds_m = 1.0;
  std::vector<double> kappa;
  size_t wrap(long j) const {
    const long n = static_cast<long>(kappa.size());
    return static_cast<size_t>(((j % n) + n) % n);
  }
  size_t index(double s_m) const { return wrap(std::lround(s_m / ds_m)); }
  // Max of f(kappa) over [s - before, s + after].
  template <typename F>
  double window_max(double s_m, double before_m, double after_m, F f) const {
    const long j0 = std::lround((s_m - before_m) / ds_m), j1 = std::lround((s_m + after_m) / ds_m);
    double best = -1e300;
    for (long j = j0; j <= j1; ++j) best = std::max(best, f(kappa[wrap(j)]));
    return best;
  }
};

CurvatureTable curvature_table(const Track& track) {
  CurvatureTable c;
  const size_t n = static_cast<size_t>(std::ceil(track.length_m()));
  c.ds_m = track.length_m() / static_cast<double>(n);
  c.kappa.resize(n);
  for (size_t j = 0; j < n; ++j)
    c.kappa[j] = track.at(static_cast<double>(j) * c.ds_m).curvature_1pm;
  return c;
}

// Corner weight in [0, 1] (with the sign of the corner's curvature) that ramps up over
// `taper_m` before and after each corner, so run-off and barriers widen smoothly.
std::vector<double> signed_corner_weight(const CurvatureTable& c, const WorldConfig& cfg) {
  const size_t n = c.kappa.size();
  const double lo = 0.5 * cfg.corner_curvature_1pm, hi = cfg.corner_curvature_1pm;
  const long taper = std::max(1L, std::lround(cfg.corner_taper_m / c.ds_m));
  std::vector<double> w(n, 0.0);
  for (size_t j = 0; j < n; ++j) {
    const double g = std::clamp((std::abs(c.kappa[j]) - lo) / (hi - lo), 0.0, 1.0);
    if (g <= 0.0) continue;
    for (long dj = -taper; dj <= taper; ++dj) {
      const double v = g * (1.0 - static_cast<double>(std::abs(dj)) / static_cast<double>(taper));
      const size_t q = c.wrap(static_cast<long>(j) + dj);
      if (v > std::abs(w[q])) w[q] = std::copysign(v, c.kappa[j]);
    }
  }
  return w;
}

std::vector<double> station_positions(const Track& track, const CurvatureTable& c,
                                      const WorldConfig& cfg) {
  std::vector<double> s_list;
  const double len = track.length_m();
  for (double s = 0.0; s < len - 0.5 * cfg.ds_curve_m;) {
    s_list.push_back(s);
    const double k = c.window_max(s, 0.0, cfg.ds_straight_m, [](double x) { return std::abs(x); });
    const double ds = k > cfg.curve_curvature_1pm ? cfg.ds_curve_m : cfg.ds_straight_m;
    s += std::min(ds, std::max(cfg.ds_curve_m, len - s));
  }
  return s_list;
}

SideLayout side_layout(const Layout& L, const CurvatureTable& c, double corner_w, double s_m, int k,
                       const WorldConfig& cfg) {
  const TrackDescription& d = L.track->description();
  const int sign = side_sign(k);
  SideLayout out;
  const double k_in =
      c.window_max(s_m, kLocalWindow_m, kLocalWindow_m, [sign](double x) { return sign * x; });
  if (k_in > 0.0) out.max_offset_m = kInsideClampFraction / k_in;
  const bool outside = corner_w * sign < 0.0;
  const double runoff_full = k == 1 ? d.runoff_left_m : d.runoff_right_m;
  out.runoff_m = outside ? std::abs(corner_w) * runoff_full : 0.0;
  const double k_abs =
      c.window_max(s_m, kLocalWindow_m, kLocalWindow_m, [](double x) { return std::abs(x); });
  out.runoff_asphalt = k_abs > cfg.asphalt_runoff_curvature_1pm;
  out.kerb = k_abs > cfg.kerb_curvature_1pm;
  out.barrier_m = L.half_width_m + L.verge_m[k] + std::max(d.barrier_offset_m, out.runoff_m + 1.0);
  out.wall_m = out.barrier_m + cfg.barrier_thickness_m + cfg.wall_gap_m;
  return out;
}

bool in_pit(const WorldConfig& cfg, double s_m, int side, double lap_m) {
  if (!cfg.pit.enabled || !cfg.buildings_enabled) return false;
  for (const BuildingSpec& b : cfg.buildings)
    if (b.pit && b.side == side && in_range(s_m, b.s_from_m, b.s_to_m, lap_m)) return true;
  return false;
}

}  // namespace

Layout make_layout(const Track& track, const WorldConfig& cfg) {
  Layout L;
  L.track = &track;
  L.half_width_m = 0.5 * track.road_width_m();
  L.verge_m[0] = track.description().verge_right_m;
  L.verge_m[1] = track.description().verge_left_m;
  const CurvatureTable c = curvature_table(track);
  const std::vector<double> w = signed_corner_weight(c, cfg);
  for (double s : station_positions(track, c, cfg)) {
    const TrackSample ts = track.at(s);
    Station st;
    st.s_m = s;
    st.p = ts.position;
    st.t = Eigen::Vector2d(std::cos(ts.heading_rad), std::sin(ts.heading_rad));
    st.left = Eigen::Vector2d(-st.t.y(), st.t.x());
    st.kappa_1pm = ts.curvature_1pm;
    L.stations.push_back(st);
    for (int k = 0; k < 2; ++k) {
      L.side[k].push_back(side_layout(L, c, w[c.index(s)], s, k, cfg));
      L.side[k].back().pit = in_pit(cfg, s, side_sign(k), track.length_m());
    }
  }
  return L;
}

size_t station_at(const Layout& L, double s_m) {
  const double s = wrap_s(s_m, L.track->length_m());
  const auto it = std::upper_bound(L.stations.begin(), L.stations.end(), s,
                                   [](double v, const Station& st) { return v < st.s_m; });
  return it == L.stations.begin() ? 0 : static_cast<size_t>(it - L.stations.begin()) - 1;
}

double road_clearance_m(const Layout& L, const Eigen::Vector2d& p) {
  return std::abs(L.track->project(p).lateral_m) - L.half_width_m;
}

double behind_barrier_m(const Layout& L, const WorldConfig& cfg, const Eigen::Vector2d& p) {
  const TrackProjection q = L.track->project(p);
  const int k = side_index(q.lateral_m >= 0.0 ? 1 : -1);
  const SideLayout& S = L.side[k][station_at(L, q.s_m)];
  return std::abs(q.lateral_m) - std::min(S.barrier_m, S.max_offset_m) - cfg.barrier_thickness_m;
}

std::uint64_t family_seed(std::uint64_t seed, WorldFamily family, int side) {
  // splitmix64 of (seed, family, side): streams far apart whatever the seed.
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (1 + 2 * std::uint64_t(family) + side);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

void add_oriented_box(TriangleMesh& m, const Eigen::Vector2d& c, double heading_rad,
                      double half_len_m, double half_wid_m, double z0_m, double z1_m, Material mat,
                      Material front) {
  const Eigen::Vector2d ax(std::cos(heading_rad), std::sin(heading_rad)), ay(-ax.y(), ax.x());
  auto v = [&](int sx, int sy, double z) {
    const Eigen::Vector2d q = c + sx * half_len_m * ax + sy * half_wid_m * ay;
    return Eigen::Vector3f(static_cast<float>(q.x()), static_cast<float>(q.y()),
                           static_cast<float>(z));
  };
  const double z0 = z0_m, z1 = z1_m;
  m.add_quad(v(-1, -1, z0), v(-1, 1, z0), v(-1, 1, z1), v(-1, -1, z1), front);  // -length
  m.add_quad(v(1, 1, z0), v(1, -1, z0), v(1, -1, z1), v(1, 1, z1), mat);        // +length
  m.add_quad(v(1, -1, z0), v(-1, -1, z0), v(-1, -1, z1), v(1, -1, z1), mat);    // -width
  m.add_quad(v(-1, 1, z0), v(1, 1, z0), v(1, 1, z1), v(-1, 1, z1), mat);        // +width
  m.add_quad(v(-1, -1, z1), v(-1, 1, z1), v(1, 1, z1), v(1, -1, z1), mat);      // top
  m.add_quad(v(-1, -1, z0), v(1, -1, z0), v(1, 1, z0), v(-1, 1, z0), mat);      // bottom
}

}  // namespace lb::world
