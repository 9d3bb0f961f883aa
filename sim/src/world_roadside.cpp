// Along the road edge: metal barriers (vertical face toward the road), concrete walls further
// out, retroreflective distance boards before braking zones, and poles behind the barriers.
#include <cmath>
#include <functional>
#include <lb/sim/track.hpp>

#include "world_internal.hpp"

namespace lb::world {
namespace {

using OffsetFn = std::function<double(size_t)>;

Eigen::Vector2d xy(const Eigen::Vector3f& v) { return v.head<2>().cast<double>(); }

// Whether a fence may stand at station i: clear of every road edge (the offset point of one
// part of the track can fall on another part, e.g. in a chicane) and not folded back.
bool fence_ok(const Layout& L, int k, size_t i, double d_m, double min_clearance_m) {
  const size_t j = L.next(i);
  const Eigen::Vector2d a = xy(at(L, i, k, d_m, 0.0)), b = xy(at(L, j, k, d_m, 0.0));
  return road_clearance_m(L, a) >= min_clearance_m && (b - a).dot(L.stations[i].t) > 0.0;
}

// Which segments a fence is built on: fence_ok at both ends, and `keep` (pit or not).
std::vector<char> fence_segments(const Layout& L, int k, const OffsetFn& d, double min_clearance_m,
                                 const std::function<bool(size_t)>& keep) {
  const size_t n = L.stations.size();
  std::vector<char> ok(n), seg(n);
  for (size_t i = 0; i < n; ++i) ok[i] = fence_ok(L, k, i, d(i), min_clearance_m);
  for (size_t i = 0; i < n; ++i) seg[i] = ok[i] && ok[L.next(i)] && keep(i);
  return seg;
}

// A fence of given thickness and height whose road face follows `d` on side k: road face,
// top, back face, and end caps where a run of segments starts or stops.
void add_fence(TriangleMesh& m, const Layout& L, int k, const OffsetFn& d, double thick_m,
               double h_m, Material mat, const std::vector<char>& seg, ObjectLog& log,
               StaticClass cls) {
  const size_t n = L.stations.size();
  for (size_t i = 0; i < n; ++i) {
    if (!seg[i]) continue;
    const size_t j = L.next(i);
    const double di = d(i), dj = d(j);
    const auto a0 = at(L, i, k, di, 0), b0 = at(L, j, k, dj, 0);
    const auto a1 = at(L, i, k, di, h_m), b1 = at(L, j, k, dj, h_m);
    const auto c0 = at(L, i, k, di + thick_m, 0), e0 = at(L, j, k, dj + thick_m, 0);
    const auto c1 = at(L, i, k, di + thick_m, h_m), e1 = at(L, j, k, dj + thick_m, h_m);
    log.begin();                      // one object per segment: the box stays straight
    m.add_quad(a0, b0, b1, a1, mat);  // road face
    m.add_quad(a1, b1, e1, c1, mat);  // top
    m.add_quad(c0, c1, e1, e0, mat);  // back
    if (!seg[(i + n - 1) % n]) m.add_quad(a0, a1, c1, c0, mat);
    if (!seg[j]) m.add_quad(b0, e0, e1, b1, mat);
    log.end(cls, std::atan2(b0.y() - a0.y(), b0.x() - a0.x()));
  }
}

OffsetFn barrier_offset(const Layout& L, int k) {
  return [&L, k](size_t i) { return L.side[k][i].barrier_m; };
}
OffsetFn wall_offset(const Layout& L, int k) {
  return [&L, k](size_t i) { return L.side[k][i].wall_m; };
}

// Barriers and pit wall stand where the barrier's rule allows; the pit side has the pit wall.
std::vector<char> barrier_segments(const Layout& L, const WorldConfig& cfg, int k, bool pit) {
  const auto& S = L.side[k];
  return fence_segments(L, k, barrier_offset(L, k), cfg.barrier_min_clearance_m,
                        [&S, pit](size_t i) { return S[i].pit == pit; });
}
std::vector<char> wall_segments(const Layout& L, const WorldConfig& cfg, int k) {
  const auto& S = L.side[k];
  return fence_segments(L, k, wall_offset(L, k), cfg.barrier_min_clearance_m + 2.0,
                        [&S, &L](size_t i) { return !S[i].pit && !S[L.next(i)].pit; });
}

// Arc lengths where a corner of |curvature| >= threshold begins after a straight.
std::vector<double> braking_points(const Track& track, const WorldConfig& cfg) {
  std::vector<double> out;
  const double len = track.length_m();
  double straight_m = 0.0;
  // Two laps so the straight before the first corner of the lap is counted.
  for (double s = 0.0; s < 2.0 * len; s += 1.0) {
    const bool corner = std::abs(track.at(s).curvature_1pm) >= cfg.sign_curvature_1pm;
    if (corner && straight_m >= cfg.sign_min_straight_m && s >= len) out.push_back(s - len);
    straight_m = corner ? 0.0 : straight_m + 1.0;
  }
  return out;
}

}  // namespace

bool barrier_segment_built(const Layout& L, const WorldConfig& cfg, int k, size_t i, bool wall) {
  const double d = wall ? L.side[k][i].wall_m : L.side[k][i].barrier_m;
  const double clearance = cfg.barrier_min_clearance_m + (wall ? 2.0 : 0.0);
  return fence_ok(L, k, i, d, clearance) && fence_ok(L, k, L.next(i), d, clearance) &&
         !(wall && (L.side[k][i].pit || L.side[k][L.next(i)].pit));
}

void add_barriers(TriangleMesh& m, const Layout& L, const WorldConfig& cfg, ObjectLog& log) {
  for (int k = 0; k < 2; ++k)
    add_fence(m, L, k, barrier_offset(L, k), cfg.barrier_thickness_m, cfg.barrier_height_m,
              Material::kMetal, barrier_segments(L, cfg, k, false), log, StaticClass::kBarrier);
}

void add_walls(TriangleMesh& m, const Layout& L, const WorldConfig& cfg, ObjectLog& log) {
  for (int k = 0; k < 2; ++k)
    add_fence(m, L, k, wall_offset(L, k), cfg.wall_thickness_m, cfg.wall_height_m,
              Material::kConcrete, wall_segments(L, cfg, k), log, StaticClass::kWall);
}

void add_pit_wall(TriangleMesh& m, const Layout& L, const WorldConfig& cfg, ObjectLog& log) {
  for (int k = 0; k < 2; ++k)
    add_fence(m, L, k, barrier_offset(L, k), cfg.barrier_thickness_m, cfg.pit.wall_height_m,
              Material::kConcrete, barrier_segments(L, cfg, k, true), log, StaticClass::kPitWall);
}

void add_signs(TriangleMesh& m, const Layout& L, const WorldConfig& cfg, ObjectLog& log) {
  constexpr double kHalfWidth_m = 0.6, kBottom_m = 0.8, kTop_m = 1.7, kGap_m = 0.5;
  const Track& track = *L.track;
  for (double s_entry : braking_points(track, cfg)) {
    const double kappa = track.at(s_entry).curvature_1pm;
    const int k = kappa < 0.0 ? 1 : 0;  // the outside of the corner
    const double lat = side_sign(k) * (L.half_width_m + L.verge_m[k] + kGap_m + kHalfWidth_m);
    for (double dist : cfg.sign_distances_m) {
      const double s = s_entry - dist;
      const Eigen::Vector2d c = track.point(s, lat);
      if (road_clearance_m(L, c) < kGap_m + kHalfWidth_m - 1e-3) continue;
      const double heading = track.at(s).heading_rad;
      log.begin();
      add_oriented_box(m, c, heading, 0.03, kHalfWidth_m, kBottom_m, kTop_m, Material::kMetal,
                       Material::kSign);
      add_oriented_box(m, c, heading, 0.04, 0.04, 0.0, kBottom_m, Material::kMetal,
                       Material::kMetal);
      log.end(StaticClass::kSign, heading);
    }
  }
}

void add_poles(TriangleMesh& m, const Layout& L, const WorldConfig& cfg, ObjectLog& log) {
  constexpr double kHalf_m = 0.1, kBehind_m = 1.0;
  const Track& track = *L.track;
  for (int k = 0; k < 2; ++k) {
    const double phase = k == 0 ? 0.0 : 0.5 * cfg.pole_spacing_m;
    for (double s = phase; s < track.length_m(); s += cfg.pole_spacing_m) {
      const size_t i = station_at(L, s);
      const double d = L.side[k][i].barrier_m + cfg.barrier_thickness_m + kBehind_m;
      const Eigen::Vector2d c = track.point(s, side_sign(k) * d);
      if (road_clearance_m(L, c) < cfg.barrier_min_clearance_m + kBehind_m) continue;
      log.begin();
      add_oriented_box(m, c, track.at(s).heading_rad, kHalf_m, kHalf_m, 0.0, cfg.pole_height_m,
                       Material::kMetal, Material::kMetal);
      log.end(StaticClass::kPole, track.at(s).heading_rad);
    }
  }
}

}  // namespace lb::world
