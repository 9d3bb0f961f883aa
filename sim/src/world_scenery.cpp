// Beyond the barriers: grandstands and buildings, and the overpass of the old banking across
// the Serraglio straight; and the assembly of the whole world, family by family.
#include <cmath>
#include <lb/sim/track.hpp>

#include "world_internal.hpp"

namespace lb {
namespace world {

bool near_building(const Layout& L, const WorldConfig& cfg, double s, int side, double margin) {
  if (!cfg.buildings_enabled) return false;
  const double len = L.track->length_m();
  for (const auto& b : cfg.buildings)
    if (b.side == side && in_range(s, b.s_from_m - margin, b.s_to_m + margin, len)) return true;
  return false;
}

bool near_structure(const Layout& L, const WorldConfig& cfg, double s, int side, double margin) {
  if (cfg.overpass && in_range(s, cfg.overpass_s_from_m - margin, cfg.overpass_s_to_m + margin,
                               L.track->length_m()))
    return true;
  return near_building(L, cfg, s, side, margin);
}

void add_buildings(TriangleMesh& m, const Layout& L, const WorldConfig& cfg, ObjectLog& log) {
  constexpr double kChunk_m = 10.0;  // buildings follow the track in straight pieces
  const Track& track = *L.track;
  for (const BuildingSpec& b : cfg.buildings) {
    const int k = side_index(b.side);
    const double span = wrap_s(b.s_to_m - b.s_from_m, track.length_m());
    const int tiers = b.grandstand ? 4 : 1;
    for (double off = 0.0; off < span; off += kChunk_m) {
      const double s = b.s_from_m + off + 0.5 * std::min(kChunk_m, span - off);
      const double half_len = 0.5 * std::min(kChunk_m, span - off) + 0.05;
      const SideLayout& S = L.side[k][station_at(L, s)];
      const double d0 = S.barrier_m + cfg.barrier_thickness_m + b.setback_m;
      // Every corner of the piece behind a barrier of whatever part of the track is nearest
      // (the paddock behind the pits reaches toward the Parabolica).
      bool clear = true;
      for (double ds : {-half_len, half_len})
        for (double d : {d0, d0 + b.depth_m})
          clear = clear && behind_barrier_m(L, cfg, track.point(s + ds, side_sign(k) * d)) >= 1.0;
      if (!clear) continue;
      log.begin();  // a piece with all its tiers
      for (int t = 0; t < tiers; ++t) {
        const double d_in = d0 + t * b.depth_m / tiers, d_out = d0 + b.depth_m;
        const Eigen::Vector2d c = track.point(s, side_sign(k) * 0.5 * (d_in + d_out));
        add_oriented_box(m, c, track.at(s).heading_rad, half_len, 0.5 * (d_out - d_in), 0.0,
                         b.height_m * (t + 1) / tiers, Material::kBuilding, Material::kBuilding);
      }
      log.end(StaticClass::kBuilding, track.at(s).heading_rad);
    }
  }
}

void add_overpass(TriangleMesh& m, const Layout& L, const WorldConfig& cfg, ObjectLog& log) {
  const Track& track = *L.track;
  const double s0 = cfg.overpass_s_from_m, s1 = cfg.overpass_s_to_m;
  double span[2] = {0.0, 0.0};
  for (double s = s0; s <= s1; s += 1.0)
    for (int k = 0; k < 2; ++k)
      span[k] = std::max(span[k], L.side[k][station_at(L, s)].wall_m + cfg.wall_thickness_m + 3.0);
  const double z0 = cfg.overpass_clearance_m, z1 = z0 + cfg.overpass_thickness_m;
  const auto v = [&](double s, double lat, double z) {
    const Eigen::Vector2d q = track.point(s, lat);
    return Eigen::Vector3f(static_cast<float>(q.x()), static_cast<float>(q.y()),
                           static_cast<float>(z));
  };
  const Material C = Material::kConcrete;
  const int pieces = std::max(1, static_cast<int>(std::ceil(s1 - s0)));
  for (int p = 0; p < pieces; ++p) {
    const double a = s0 + (s1 - s0) * p / pieces, b = s0 + (s1 - s0) * (p + 1) / pieces;
    m.add_quad(v(a, -span[0], z0), v(a, span[1], z0), v(b, span[1], z0), v(b, -span[0], z0), C);
    m.add_quad(v(a, -span[0], z1), v(b, -span[0], z1), v(b, span[1], z1), v(a, span[1], z1), C);
    m.add_quad(v(a, span[1], z0), v(a, span[1], z1), v(b, span[1], z1), v(b, span[1], z0), C);
    m.add_quad(v(a, -span[0], z0), v(b, -span[0], z0), v(b, -span[0], z1), v(a, -span[0], z1), C);
  }
  for (double s : {s0, s1})
    m.add_quad(v(s, -span[0], z0), v(s, -span[0], z1), v(s, span[1], z1), v(s, span[1], z0), C);
  // Supports between the barrier and the wall on both sides, near each end of the deck.
  for (int k = 0; k < 2; ++k)
    for (double s : {s0 + 3.0, s1 - 3.0}) {
      const SideLayout& S = L.side[k][station_at(L, s)];
      const double d = S.barrier_m + cfg.barrier_thickness_m + 0.5 * cfg.wall_gap_m;
      log.begin();
      add_oriented_box(m, track.point(s, side_sign(k) * d), track.at(s).heading_rad, 0.75, 0.6, 0.0,
                       z0, C, C);
      log.end(StaticClass::kOverpassSupport, track.at(s).heading_rad);
    }
}

}  // namespace world

std::vector<BuildingSpec> default_monza_buildings() {
  // Monza runs clockwise. The main straight (s 0..920 and the last metres of the lap) has the
  // pits and the paddock behind them on its right, grandstands along its left (the main
  // grandstand opposite the pits, lower stands before and after it, those of the Rettifilo on
  // the outside of the chicane's approach); the Parabolica grandstand stands on the outside
  // (left) of that right-hander. Sizes are the project's own.
  return {
      {40.0, 260.0, 1, 8.0, 20.0, 14.0, true, false},       // main grandstand
      {5700.0, 40.0, 1, 8.0, 12.0, 8.0, true, false},       // stands before it (wraps past 0)
      {260.0, 560.0, 1, 8.0, 12.0, 8.0, true, false},       // stands after it
      {780.0, 900.0, 1, 10.0, 14.0, 10.0, true, false},     // Rettifilo stands
      {5660.0, 180.0, -1, 12.0, 16.0, 9.0, false, true},    // pit building (wraps past s = 0)
      {5660.0, 180.0, -1, 34.0, 20.0, 12.0, false, false},  // paddock buildings behind it
      {5250.0, 5450.0, 1, 10.0, 18.0, 12.0, true, false},   // Parabolica grandstand
  };
}

const char* to_string(WorldFamily f) {
  static const char* const names[] = {
      "road",  "ground", "barriers", "walls",     "pit_wall",      "catch_fences",    "poles",
      "signs", "trees",  "bushes",   "buildings", "marshal_posts", "parked_vehicles", "overpass"};
  const auto i = static_cast<std::size_t>(f);
  return i < sizeof names / sizeof names[0] ? names[i] : "unknown";
}

World build_world(const Track& track, const WorldConfig& cfg) {
  const world::Layout L = world::make_layout(track, cfg);
  World w;
  TriangleMesh& m = w.mesh;
  world::ObjectLog log(m);
  struct Step {
    WorldFamily family;
    world::Generator add;
    bool on;
  };
  const Step steps[] = {
      {WorldFamily::kRoad, world::add_road, true},
      {WorldFamily::kGround, world::add_ground, true},
      {WorldFamily::kBarriers, world::add_barriers, true},
      {WorldFamily::kWalls, world::add_walls, true},
      {WorldFamily::kPitWall, world::add_pit_wall, true},  // where the layout has a pit
      {WorldFamily::kCatchFences, world::add_catch_fences, cfg.catch_fences.enabled},
      {WorldFamily::kSigns, world::add_signs, cfg.signs},
      {WorldFamily::kPoles, world::add_poles, cfg.poles},
      {WorldFamily::kTrees, world::add_trees, cfg.vegetation.trees},
      {WorldFamily::kBushes, world::add_bushes, cfg.vegetation.bushes},
      {WorldFamily::kBuildings, world::add_buildings, cfg.buildings_enabled},
      {WorldFamily::kMarshalPosts, world::add_marshal_posts, cfg.marshals.enabled},
      {WorldFamily::kParkedVehicles, world::add_parked_vehicles, cfg.marshals.enabled},
      {WorldFamily::kOverpass, world::add_overpass, cfg.overpass},
  };
  for (const Step& st : steps) {
    if (!st.on) continue;
    const auto first = static_cast<std::uint32_t>(m.triangles.size());
    st.add(m, L, cfg, log);
    const auto end = static_cast<std::uint32_t>(m.triangles.size());
    if (end > first) w.families.push_back({st.family, first, end});
  }
  w.objects = std::move(log.objects);
  return w;
}

TriangleMesh build_world_mesh(const Track& track, const WorldConfig& cfg) {
  return build_world(track, cfg).mesh;
}

}  // namespace lb
