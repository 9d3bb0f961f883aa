#pragma once
// The static world around a track, as one triangle mesh in the local world frame (x east,
// y north, z up; the road surface is the plane z = 0). Generated from the Track alone:
// road, markings, kerbs, verges, run-off, barriers, walls, poles, trees, signs, buildings and
// the old banking's overpass. Deterministic: the only random draws (trees) use `seed`.
// docs/world.md lists what is where and the materials.
#include <cstdint>
#include <lb/core/types.hpp>
#include <lb/sim/mesh.hpp>
#include <lb/sim/track.hpp>
#include <vector>

namespace lb {

// A grandstand or building beside the track.
struct BuildingSpec {
  double s_from_m = 0.0;    // start along the track [m]
  double s_to_m = 100.0;    // end along the track [m] (may wrap past the lap end)
  int side = 1;             // +1 left of the driving direction, -1 right
  double setback_m = 6.0;   // gap from the barrier's outer face [m]
  double depth_m = 15.0;    // extent away from the track [m]
  double height_m = 10.0;   // [m]
  bool grandstand = false;  // stepped tiers rising away from the track, else a block
  bool pit = false;         // the pit building: pit wall and pit lane beside it (PitConfig)
};

// Monza's: grandstands along the main straight's left, pit building on its right,
// Parabolica grandstand.
std::vector<BuildingSpec> default_monza_buildings();

// The park's vegetation (docs/world.md, "The park"): tree lines beyond the walls and bushes
// between barrier and wall, wherever no building, pit lane or overpass stands.
struct VegetationConfig {
  bool trees = true;             // tree lines: trunks and irregular canopies
  double tree_spacing_m = 9.0;   // mean gap between trunks along a row [m] (x 0.5..1.5)
  int tree_rows = 3;             // rows behind the wall, 0..8
  double row_gap_m = 7.0;        // between rows [m]
  double first_row_m = 4.0;      // first row's trunks beyond the wall's back face [m]
  bool bushes = true;            // low shrubs between barrier and wall and at the wood's edge
  double bush_spacing_m = 12.0;  // mean gap between bushes along each side [m] (x 0.5..1.5)
};

// Debris (catch) fences: wire mesh on posts on top of the barriers where a car leaving the
// track would reach people: the outside of corners (where there is run-off) and in front of
// grandstands and the pits. A ray passes the mesh with `pass_probability` (drawn per ray and
// triangle, deterministic per seed), else returns from it (RaySceneOptions).
struct CatchFenceConfig {
  bool enabled = true;
  double height_m = 3.0;                                   // mesh above the barrier top [m]
  double post_spacing_m = 4.0;                             // metal posts [m]
  double pass_probability = kDefaultFencePassProbability;  // [0..1]
};

// The pit lane and pit wall beside the pit building (the `pit` entry of `buildings`, the
// first building on the right): the barrier becomes a concrete wall, the outer wall gives way
// to the pit lane's asphalt.
struct PitConfig {
  bool enabled = true;
  double wall_height_m = 1.2;  // pit wall [m]
};

// Marshal posts (a hut with its number board) behind the barrier, alternating sides; parked
// service vehicles (static objects) beside some of them.
struct MarshalConfig {
  bool enabled = true;
  double spacing_m = 290.0;  // along the lap (Monza has about 20 posts) [m]
  int parked_vehicles = 6;   // service vehicles spread over the posts, 0..50
};

struct WorldConfig {
  std::uint64_t seed = 7;  // every random draw of the world (trees, bushes)

  // Sampling along s.
  double ds_straight_m = 5.0;              // segment length on straights [m]
  double ds_curve_m = 1.5;                 // segment length on curves [m]
  double curve_curvature_1pm = 1.0 / 800;  // |curvature| from which ds_curve_m is used [1/m]

  // Road surface and paint.
  double marking_width_m = 0.12;    // edge lines and lane dividers [m]
  double marking_height_m = 0.005;  // paint above the asphalt, so it is hit first [m]
  double edge_line_inset_m = 0.15;  // edge line's outer side inside the road edge [m]
  double dash_length_m = 3.0;       // lane divider dash [m]
  double dash_gap_m = 9.0;          // gap between dashes [m]

  // Kerbs: red/white stripes on both sides where |curvature| is high.
  double kerb_curvature_1pm = 1.0 / 250;  // [1/m]
  double kerb_width_m = 1.0;              // beyond the road edge [m]
  double kerb_height_m = 0.05;            // outer edge above the road [m]
  double kerb_stripe_m = 1.5;             // length of one colour stripe [m]

  // Ground beyond the road (grass verge, run-off), slightly below the asphalt.
  double ground_z_m = -0.02;                       // [m]
  double corner_curvature_1pm = 1.0 / 400;         // full run-off from this |curvature| [1/m]
  double corner_taper_m = 60.0;                    // run-off and barriers widen over this [m]
  double asphalt_runoff_curvature_1pm = 1.0 / 40;  // tighter corners: asphalt run-off [1/m]
  bool gravel_runoff = true;         // gravel traps at corners; false: grass run-off [m]
  double runoff_grass_band_m = 2.0;  // grass between the verge and a gravel trap [m]
  double outer_ground_m = 40.0;      // grass beyond the wall [m]

  // Barriers (metal guardrail on a solid base) and concrete walls further out.
  double barrier_height_m = 1.0;         // [m]
  double barrier_thickness_m = 0.3;      // [m]
  double barrier_min_clearance_m = 1.5;  // from any road edge; closer segments are skipped [m]
  double wall_gap_m = 6.0;               // wall's road face beyond the barrier's outer face [m]
  double wall_height_m = 1.8;            // [m]
  double wall_thickness_m = 0.4;         // [m]

  // Roadside objects beyond the barriers.
  bool poles = true;                      // light poles
  double pole_spacing_m = 60.0;           // light poles along each side [m]
  double pole_height_m = 6.0;             // [m]
  bool signs = true;                      // braking boards
  double sign_curvature_1pm = 1.0 / 150;  // corners with braking boards [1/m]
  double sign_min_straight_m = 250.0;     // boards only after a straight this long [m]
  std::vector<double> sign_distances_m = {150.0, 100.0, 50.0};  // before the corner [m]

  VegetationConfig vegetation;
  CatchFenceConfig catch_fences;
  PitConfig pit;
  MarshalConfig marshals;

  // The old banking's overpass across the Serraglio straight (a deck over the road).
  bool overpass = true;
  double overpass_s_from_m = 3597.0;  // [m]
  double overpass_s_to_m = 3622.0;    // [m]
  double overpass_clearance_m = 6.0;  // deck underside above the road [m]
  double overpass_thickness_m = 1.0;  // [m]

  bool buildings_enabled = true;  // grandstands and buildings (and so the pit lane)
  std::vector<BuildingSpec> buildings = default_monza_buildings();
};

// What a detector may rightly report in the static world (docs/world.md, "Static objects").
enum class StaticClass : std::uint8_t {
  kBarrier,  // one guardrail segment between two stations
  kWall,     // one concrete wall segment
  kPole,
  kSign,  // a braking board on its post
  kTree,
  kBuilding,         // a 10 m piece of a grandstand or building
  kOverpassSupport,  // the old banking's deck supports (the deck itself is overhead)
  kBush,
  kCatchFence,     // one fence panel between two stations, with its posts
  kMarshalPost,    // a hut with its number board
  kParkedVehicle,  // a service vehicle parked off the track
  kPitWall,        // one pit wall segment
};
const char* to_string(StaticClass c);  // "barrier", "wall", ..., "pit_wall"

struct StaticObject {
  std::uint32_t id = 0;  // 1.. in build order: LidarPoint::object_id of its returns
  StaticClass cls = StaticClass::kBarrier;
  Box3 box_world;  // tight box of its triangles, yaw along the track (or the segment) [m, rad]
  std::uint32_t first_triangle = 0, end_triangle = 0;  // its triangles in the mesh, [first, end)
};

// What a run of triangles is, for export groups (`o`/`g` per family in OBJ).
enum class WorldFamily : std::uint8_t {
  kRoad,    // asphalt, paint, kerbs
  kGround,  // grass, run-off, pit lane
  kBarriers,
  kWalls,
  kPitWall,
  kCatchFences,
  kPoles,
  kSigns,
  kTrees,
  kBushes,
  kBuildings,
  kMarshalPosts,
  kParkedVehicles,
  kOverpass,
};
const char* to_string(WorldFamily f);  // "road", "ground", ..., "overpass"

struct FamilyRange {
  WorldFamily family = WorldFamily::kRoad;
  std::uint32_t first_triangle = 0, end_triangle = 0;  // [first, end)
};

struct World {
  TriangleMesh mesh;
  std::vector<StaticObject> objects;  // ascending id and triangle range
  std::vector<FamilyRange> families;  // in mesh order, covering every triangle once
  // Per triangle of `mesh`: the id of the object it belongs to, 0 for none (road, ground, deck).
  std::vector<std::uint32_t> triangle_objects() const;
};

World build_world(const Track& track, const WorldConfig& config = {});
TriangleMesh build_world_mesh(const Track& track, const WorldConfig& config = {});

}  // namespace lb
