// The road surface (asphalt at z = 0), its paint (edge lines, dashed lane dividers), kerbs,
// and the ground either side: grass verge, run-off at corners, grass out past the wall.
#include <cmath>
#include <functional>
#include <lb/sim/track.hpp>

#include "world_internal.hpp"

namespace lb::world {
namespace {

using OffsetFn = std::function<double(size_t)>;      // station -> offset on that side [m]
using MaterialFn = std::function<Material(size_t)>;  // segment (from its first station)

// A strip on side k between two offset curves, at heights z_in (inner) and z_out (outer).
void add_strip(TriangleMesh& m, const Layout& L, int k, const OffsetFn& d_in, const OffsetFn& d_out,
               double z_in, double z_out, const MaterialFn& mat,
               const std::function<bool(size_t)>& keep = nullptr) {
  for (size_t i = 0; i < L.stations.size(); ++i) {
    if (keep && !keep(i)) continue;
    const size_t j = L.next(i);
    const auto a = at(L, i, k, d_in(i), z_in), b = at(L, j, k, d_in(j), z_in);
    const auto c = at(L, j, k, d_out(j), z_out), d = at(L, i, k, d_out(i), z_out);
    m.add_quad(a, b, c, d, mat(i));
  }
}

Material fixed(Material m, size_t) { return m; }

// One dash of a lane divider at signed lateral offset `lat_m`, in pieces of at most 1 m.
void add_dash(TriangleMesh& m, const Track& track, double s0_m, double len_m, double lat_m,
              const WorldConfig& cfg) {
  const int pieces = std::max(1, static_cast<int>(std::ceil(len_m)));
  const float z = static_cast<float>(cfg.marking_height_m);
  auto p = [&](double s, double lat) {
    const Eigen::Vector2d q = track.point(s, lat);
    return Eigen::Vector3f(static_cast<float>(q.x()), static_cast<float>(q.y()), z);
  };
  const double hw = 0.5 * cfg.marking_width_m;
  for (int i = 0; i < pieces; ++i) {
    const double sa = s0_m + len_m * i / pieces, sb = s0_m + len_m * (i + 1) / pieces;
    m.add_quad(p(sa, lat_m - hw), p(sb, lat_m - hw), p(sb, lat_m + hw), p(sa, lat_m + hw),
               Material::kPaint);
  }
}

}  // namespace

void add_road(TriangleMesh& m, const Layout& L, const WorldConfig& cfg, ObjectLog&) {
  const double hw = L.half_width_m;
  for (size_t i = 0; i < L.stations.size(); ++i) {
    const size_t j = L.next(i);
    m.add_quad(at(L, i, 0, hw, 0.0), at(L, j, 0, hw, 0.0), at(L, j, 1, hw, 0.0),
               at(L, i, 1, hw, 0.0), Material::kAsphalt);
  }
  const double z_paint = cfg.marking_height_m;
  const OffsetFn line_out = [&](size_t) { return hw - cfg.edge_line_inset_m; };
  const OffsetFn line_in = [&](size_t) { return hw - cfg.edge_line_inset_m - cfg.marking_width_m; };
  const MaterialFn paint = [](size_t i) { return fixed(Material::kPaint, i); };
  for (int k = 0; k < 2; ++k) add_strip(m, L, k, line_in, line_out, z_paint, z_paint, paint);

  const Track& track = *L.track;
  const TrackDescription& d = track.description();
  const double period = cfg.dash_length_m + cfg.dash_gap_m;
  for (int lane = 1; lane < d.lane_count; ++lane) {
    const double lat = -hw + lane * d.lane_width_m;
    for (double s = 0.0; s + period <= track.length_m() + 1e-6; s += period)
      add_dash(m, track, s, cfg.dash_length_m, lat, cfg);
  }

  // Kerbs: a strip sloping up from the road edge, in stripes alternating red and white.
  const OffsetFn kerb_in = [&](size_t) { return hw; };
  const OffsetFn kerb_out = [&](size_t) { return hw + cfg.kerb_width_m; };
  const MaterialFn stripe = [&](size_t i) {
    const long n = std::lround(std::floor(L.stations[i].s_m / cfg.kerb_stripe_m));
    return n % 2 == 0 ? Material::kKerb : Material::kPaint;
  };
  for (int k = 0; k < 2; ++k) {
    const auto keep = [&, k](size_t i) { return L.side[k][i].kerb && L.side[k][L.next(i)].kerb; };
    add_strip(m, L, k, kerb_in, kerb_out, z_paint, cfg.kerb_height_m, stripe, keep);
  }
}

void add_ground(TriangleMesh& m, const Layout& L, const WorldConfig& cfg, ObjectLog&) {
  const double z = cfg.ground_z_m, hw = L.half_width_m;
  for (int k = 0; k < 2; ++k) {
    const auto& S = L.side[k];
    const OffsetFn edge = [&](size_t) { return hw; };
    const OffsetFn verge = [&](size_t) { return hw + L.verge_m[k]; };
    // Run-off: asphalt in chicanes; else a grass band and the gravel trap beyond it (or grass
    // all the way without gravel traps).
    const double band = cfg.gravel_runoff ? cfg.runoff_grass_band_m : 1e9;
    const OffsetFn trap = [&](size_t i) {
      return hw + L.verge_m[k] + (S[i].runoff_asphalt ? 0.0 : std::min(band, S[i].runoff_m));
    };
    const OffsetFn runoff = [&](size_t i) { return hw + L.verge_m[k] + S[i].runoff_m; };
    const OffsetFn barrier = [&](size_t i) { return S[i].barrier_m; };
    const OffsetFn wall = [&](size_t i) { return S[i].wall_m; };
    const OffsetFn wall_back = [&](size_t i) { return S[i].wall_m + cfg.wall_thickness_m; };
    const OffsetFn outer = [&](size_t i) { return S[i].wall_m + cfg.outer_ground_m; };
    const MaterialFn grass = [](size_t i) { return fixed(Material::kGrass, i); };
    const MaterialFn trap_mat = [&](size_t i) {
      return S[i].runoff_asphalt ? Material::kAsphalt : Material::kGravel;
    };
    // Beside the pits the ground behind the pit wall is the pit lane's asphalt.
    const MaterialFn behind = [&](size_t i) {
      return S[i].pit ? Material::kAsphalt : Material::kGrass;
    };
    const auto wider = [&](size_t i, const OffsetFn& a, const OffsetFn& b) {
      return b(i) - a(i) > 0.05 || b(L.next(i)) - a(L.next(i)) > 0.05;
    };
    add_strip(m, L, k, edge, verge, z, z, grass);
    add_strip(m, L, k, verge, trap, z, z, grass, [&](size_t i) { return wider(i, verge, trap); });
    add_strip(m, L, k, trap, runoff, z, z, trap_mat,
              [&](size_t i) { return wider(i, trap, runoff); });
    add_strip(m, L, k, runoff, barrier, z, z, grass);
    add_strip(m, L, k, barrier, wall, z, z, behind);
    add_strip(m, L, k, wall, wall_back, z, z, behind,
              [&](size_t i) { return S[i].pit || S[L.next(i)].pit; });  // no wall there
    add_strip(m, L, k, wall_back, outer, z, z, behind);
  }
}

}  // namespace lb::world
