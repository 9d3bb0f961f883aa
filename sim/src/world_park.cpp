// The park the circuit lies in (Parco di Monza): rows of trees beyond the walls, each a trunk
// and an irregular canopy, and bushes between barrier and wall and at the wood's edge;
// wherever no building, pit lane or overpass stands. Seeded: one stream per family and side
// (family_seed), and every candidate draws the same numbers whether it is kept or not, so a
// rejection shifts nothing else.
#include <array>
#include <cmath>
#include <lb/sim/track.hpp>
#include <random>

#include "world_internal.hpp"

namespace lb::world {
namespace {

constexpr int kSegments = 7;  // canopy vertices per ring (odd: no mirror symmetry)
constexpr int kRings = 2;     // rings between the canopy top and bottom

// The draws of one candidate: placement jitter, sizes and the canopy's shape.
struct Blob {
  double along = 0.0, across = 0.0;  // jitter [m]
  double radius_m = 1.0, height_m = 1.0, bottom_m = 0.0;
  double trunk_r_m = 0.0;                              // 0: no trunk (a bush)
  double phase = 0.0;                                  // azimuth of the first vertex [rad]
  std::array<double, kRings * kSegments + 2> scale{};  // per vertex, radial (and top, bottom)
};

class Draws {
 public:
  explicit Draws(std::uint64_t seed) : rng_(seed) {}
  double U(double lo, double hi) { return lo + (hi - lo) * u_(rng_); }
  void shape(Blob& b, double irregularity) {
    b.phase = U(0.0, 2.0 * M_PI / kSegments);
    for (double& x : b.scale) x = U(1.0 - irregularity, 1.0 + irregularity);
  }

 private:
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> u_{0.0, 1.0};
};

Eigen::Vector3f v3(double x, double y, double z) {
  return {static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)};
}

// An irregular ellipsoid: rings of kSegments vertices at polar angles 45, 90, 135 degrees
// with per-vertex radial scale, closed by a top and a bottom vertex.
void add_canopy(TriangleMesh& m, const Eigen::Vector2d& c, const Blob& b, Material mat) {
  const double zc = b.bottom_m + 0.5 * b.height_m, rz = 0.5 * b.height_m;
  std::array<Eigen::Vector3f, kRings * kSegments> ring;
  for (int r = 0; r < kRings; ++r) {
    const double polar = M_PI * (r + 1) / (kRings + 1);
    for (int q = 0; q < kSegments; ++q) {
      const double a = b.phase + 2.0 * M_PI * q / kSegments, k = b.scale[r * kSegments + q];
      ring[r * kSegments + q] =
          v3(c.x() + k * b.radius_m * std::sin(polar) * std::cos(a),
             c.y() + k * b.radius_m * std::sin(polar) * std::sin(a), zc + k * rz * std::cos(polar));
    }
  }
  const Eigen::Vector3f top = v3(c.x(), c.y(), zc + rz * b.scale[kRings * kSegments]);
  const Eigen::Vector3f bottom = v3(c.x(), c.y(), zc - rz * b.scale[kRings * kSegments + 1]);
  for (int q = 0; q < kSegments; ++q) {
    const int q1 = (q + 1) % kSegments;
    m.add_triangle(ring[q], ring[q1], top, mat);
    for (int r = 0; r + 1 < kRings; ++r)
      m.add_quad(ring[(r + 1) * kSegments + q], ring[(r + 1) * kSegments + q1],
                 ring[r * kSegments + q1], ring[r * kSegments + q], mat);
    m.add_triangle(ring[(kRings - 1) * kSegments + q1], ring[(kRings - 1) * kSegments + q], bottom,
                   mat);
  }
}

// A candidate at arc length s, `d` beyond the centreline on side k: kept when clear of every
// barrier by `clearance` (plus its widest radius, 1.3 x: the shape's jitter is up to 0.3), and
// away from buildings, the pits and the overpass.
bool place(const Layout& L, const WorldConfig& cfg, int k, double s, double d, const Blob& b,
           double clearance, Eigen::Vector2d& c) {
  const Track& track = *L.track;
  c = track.point(s + b.along, side_sign(k) * (d + b.across));
  if (L.side[k][station_at(L, s)].pit) return false;
  if (near_structure(L, cfg, s, side_sign(k), b.radius_m + 5.0)) return false;
  return behind_barrier_m(L, cfg, c) >= clearance + 1.3 * b.radius_m;
}

}  // namespace

void add_trees(TriangleMesh& m, const Layout& L, const WorldConfig& cfg, ObjectLog& log) {
  const VegetationConfig& v = cfg.vegetation;
  const Track& track = *L.track;
  for (int k = 0; k < 2; ++k) {
    Draws draw(family_seed(cfg.seed, WorldFamily::kTrees, k));
    for (int row = 0; row < v.tree_rows; ++row) {
      for (double s = draw.U(0.0, v.tree_spacing_m); s < track.length_m();
           s += v.tree_spacing_m * draw.U(0.5, 1.5)) {
        // Park trees (oak, hornbeam, lime): 10-20 m tall, canopies 5-9 m across.
        Blob b;
        b.along = draw.U(-0.5, 0.5);
        b.across = draw.U(-0.3, 0.3) * v.row_gap_m;
        b.radius_m = draw.U(2.5, 4.5);
        b.bottom_m = draw.U(2.5, 6.0);
        b.height_m = draw.U(6.0, 13.0);
        b.trunk_r_m = draw.U(0.15, 0.35);
        draw.shape(b, 0.25);
        const SideLayout& S = L.side[k][station_at(L, s)];
        const double d = S.wall_m + cfg.wall_thickness_m + v.first_row_m + row * v.row_gap_m;
        Eigen::Vector2d c;
        // The canopy may overhang the wall, not come within 1 m of the barrier.
        if (!place(L, cfg, k, s, d, b, 1.0, c)) continue;
        log.begin();
        add_oriented_box(m, c, track.at(s).heading_rad, b.trunk_r_m, b.trunk_r_m, 0.0,
                         b.bottom_m + 0.3 * b.height_m, Material::kVegetation,
                         Material::kVegetation);
        add_canopy(m, c, b, Material::kVegetation);
        log.end(StaticClass::kTree, track.at(s).heading_rad);
      }
    }
  }
}

void add_bushes(TriangleMesh& m, const Layout& L, const WorldConfig& cfg, ObjectLog& log) {
  const VegetationConfig& v = cfg.vegetation;
  const Track& track = *L.track;
  for (int k = 0; k < 2; ++k) {
    Draws draw(family_seed(cfg.seed, WorldFamily::kBushes, k));
    for (double s = draw.U(0.0, v.bush_spacing_m); s < track.length_m();
         s += v.bush_spacing_m * draw.U(0.5, 1.5)) {
      Blob b;
      b.along = draw.U(-0.5, 0.5);
      b.radius_m = draw.U(0.6, 1.4);
      b.height_m = draw.U(0.6, 1.8);
      b.bottom_m = -0.1;                         // sits in the grass
      const bool edge = draw.U(0.0, 1.0) < 0.5;  // at the wood's edge, else before the wall
      const double where = draw.U(0.0, 1.0);
      draw.shape(b, 0.3);
      const size_t i = station_at(L, s);
      const SideLayout& S = L.side[k][i];
      const double back = S.barrier_m + cfg.barrier_thickness_m;
      // Before the wall: between 1 m behind the barrier and 0.5 m before the wall; only where
      // both stand (a sideways ray still meets the barrier or the wall first).
      double d =
          back + 1.0 + b.radius_m + where * std::max(0.0, cfg.wall_gap_m - 1.5 - 2 * b.radius_m);
      if (edge) d = S.wall_m + cfg.wall_thickness_m + 0.5 + b.radius_m + where * v.first_row_m;
      if (!edge && !(barrier_segment_built(L, cfg, k, i, false) &&
                     barrier_segment_built(L, cfg, k, i, true)))
        continue;
      Eigen::Vector2d c;
      if (!place(L, cfg, k, s, d, b, 1.0, c)) continue;
      log.begin();
      add_canopy(m, c, b, Material::kVegetation);
      log.end(StaticClass::kBush, track.at(s).heading_rad);
    }
  }
}

}  // namespace lb::world
