// Catch (debris) fences: a wire-mesh panel on metal posts on top of the barrier or pit wall,
// where a car leaving the track would reach people or the pits. The mesh is Material::kFence,
// which the Embree scene makes partially transmissive (RaySceneOptions).
#include <cmath>
#include <lb/sim/track.hpp>

#include "world_internal.hpp"

namespace lb::world {
namespace {

constexpr double kPostHalf_m = 0.04;  // square posts, 8 cm

// Whether a fence panel stands on the barrier of side k at station i: the outside of corners
// (where there is run-off), in front of grandstands and buildings, and on the pit wall.
bool fenced(const Layout& L, const WorldConfig& cfg, int k, size_t i) {
  const SideLayout& S = L.side[k][i];
  return S.pit || S.runoff_m > 0.05 || near_building(L, cfg, L.stations[i].s_m, side_sign(k), 20.0);
}

}  // namespace

void add_catch_fences(TriangleMesh& m, const Layout& L, const WorldConfig& cfg, ObjectLog& log) {
  const CatchFenceConfig& f = cfg.catch_fences;
  for (int k = 0; k < 2; ++k) {
    const auto& S = L.side[k];
    for (size_t i = 0; i < L.stations.size(); ++i) {
      if (!fenced(L, cfg, k, i) || !barrier_segment_built(L, cfg, k, i, false)) continue;
      const size_t j = L.next(i);
      const double base = S[i].pit ? cfg.pit.wall_height_m : cfg.barrier_height_m;
      const double top = base + f.height_m;
      const double di = S[i].barrier_m + 0.5 * cfg.barrier_thickness_m;
      const double dj = S[j].barrier_m + 0.5 * cfg.barrier_thickness_m;
      log.begin();  // one panel per segment with the posts that stand on it
      m.add_quad(at(L, i, k, di, base), at(L, j, k, dj, base), at(L, j, k, dj, top),
                 at(L, i, k, di, top), Material::kFence);
      const double s0 = L.stations[i].s_m, s1 = j == 0 ? L.track->length_m() : L.stations[j].s_m;
      for (double s = std::ceil(s0 / f.post_spacing_m) * f.post_spacing_m; s < s1;
           s += f.post_spacing_m) {
        const double w = (s - s0) / (s1 - s0);
        const Eigen::Vector3f a = at(L, i, k, di, 0.0), b = at(L, j, k, dj, 0.0);
        const Eigen::Vector2d c = ((1.0 - w) * a + w * b).head<2>().cast<double>();
        const double heading = std::atan2(b.y() - a.y(), b.x() - a.x());
        add_oriented_box(m, c, heading, kPostHalf_m, kPostHalf_m, base, top, Material::kMetal,
                         Material::kMetal);
      }
      const Eigen::Vector3f a = at(L, i, k, di, 0.0), b = at(L, j, k, dj, 0.0);
      log.end(StaticClass::kCatchFence, std::atan2(b.y() - a.y(), b.x() - a.x()));
    }
  }
}

}  // namespace lb::world
