#pragma once
// Shared by the world_*.cpp generators: stations along s and the lateral layout of each side.
#include <Eigen/Core>
#include <algorithm>
#include <lb/sim/track.hpp>
#include <lb/sim/world.hpp>
#include <vector>

namespace lb::world {

// A cross-section of the track where the mesh has vertices.
struct Station {
  double s_m = 0.0;
  Eigen::Vector2d p = Eigen::Vector2d::Zero();      // centreline [m]
  Eigen::Vector2d t = Eigen::Vector2d::UnitX();     // unit tangent (driving direction)
  Eigen::Vector2d left = Eigen::Vector2d::UnitY();  // unit normal to the left
  double kappa_1pm = 0.0;                           // signed curvature here
};

// Lateral layout of one side (offsets from the centreline, positive, toward that side) [m].
struct SideLayout {
  double max_offset_m = 1e9;  // offsets are clamped here on the inside of tight corners
  double runoff_m = 0.0;      // run-off width beyond the verge (0 on straights)
  bool runoff_asphalt = false;
  double barrier_m = 0.0;  // barrier's road face
  double wall_m = 0.0;     // wall's road face
  bool kerb = false;       // a kerb on the segment from this station to the next
  bool pit = false;        // beside the pit building: pit wall and pit lane, no outer wall
};

struct Layout {
  const Track* track = nullptr;
  double half_width_m = 0.0;
  std::vector<Station> stations;    // closed loop: segment i joins i and (i + 1) % n
  std::vector<SideLayout> side[2];  // [0] right, [1] left
  double verge_m[2] = {0.0, 0.0};
  size_t next(size_t i) const { return (i + 1) % stations.size(); }
};

inline int side_index(int sign) { return sign > 0 ? 1 : 0; }
inline int side_sign(int index) { return index == 1 ? 1 : -1; }

Layout make_layout(const Track& track, const WorldConfig& cfg);

// The world point at station i, lateral offset d_m on side `k` (0 right, 1 left), height z.
inline Eigen::Vector3f at(const Layout& L, size_t i, int k, double d_m, double z_m) {
  const Station& st = L.stations[i];
  const double d = std::min(d_m, L.side[k][i].max_offset_m);
  const Eigen::Vector2d q = st.p + side_sign(k) * d * st.left;
  return Eigen::Vector3f(static_cast<float>(q.x()), static_cast<float>(q.y()),
                         static_cast<float>(z_m));
}

// The station at or just before s (wrapped into the lap).
size_t station_at(const Layout& L, double s_m);

// An s range [from, to) that may wrap past the lap end.
inline bool in_range(double s, double from, double to, double len) {
  const double span = wrap_s(to - from, len), off = wrap_s(s - from, len);
  return off < span;
}

// Whether s on `side` (+1 left) lies within `margin` of a building (of the overpass too).
bool near_building(const Layout& L, const WorldConfig& cfg, double s, int side, double margin);
bool near_structure(const Layout& L, const WorldConfig& cfg, double s, int side, double margin);

// Whether the barrier or pit wall (the wall: `wall` true) segment from station i on side k is
// built (world_roadside.cpp's rule: clear of every road edge, not folded back; no wall beside
// the pits).
bool barrier_segment_built(const Layout& L, const WorldConfig& cfg, int k, size_t i, bool wall);

// How far a ground point lies behind the barrier's back face of the part of the track it is
// nearest to [m] (negative in front of it).
double behind_barrier_m(const Layout& L, const WorldConfig& cfg, const Eigen::Vector2d& p);

// Distance [m] from a ground point to the nearest road edge (negative on the road).
double road_clearance_m(const Layout& L, const Eigen::Vector2d& p);

// A box with a vertical axis: centre (x, y), heading of its length axis, z range; the face
// toward -length (facing traffic that drives along `heading`) gets `front`.
void add_oriented_box(TriangleMesh& m, const Eigen::Vector2d& c, double heading_rad,
                      double half_len_m, double half_wid_m, double z0_m, double z1_m, Material mat,
                      Material front);

// Records the static objects as the generators add them: begin() before an object's triangles,
// end() after them (world_objects.cpp).
class ObjectLog {
 public:
  explicit ObjectLog(const TriangleMesh& m) : m_(m) {}
  void begin() { first_ = m_.triangles.size(); }
  // The triangles since begin() are one object; its box is aligned with `yaw_rad`.
  void end(StaticClass cls, double yaw_rad);
  std::vector<StaticObject> objects;

 private:
  const TriangleMesh& m_;
  std::size_t first_ = 0;
};

// A random stream of its own per family (and side), so that turning one family off or
// changing its density leaves every other family's draws as they were.
std::uint64_t family_seed(std::uint64_t seed, WorldFamily family, int side);

// Generators, by file. Each appends its family's triangles (and objects) to m.
using Generator = void (*)(TriangleMesh&, const Layout&, const WorldConfig&, ObjectLog&);
void add_road(TriangleMesh& m, const Layout& L, const WorldConfig& cfg, ObjectLog&);    // road
void add_ground(TriangleMesh& m, const Layout& L, const WorldConfig& cfg, ObjectLog&);  // road
void add_barriers(TriangleMesh& m, const Layout& L, const WorldConfig& cfg,
                  ObjectLog& log);  // world_roadside
void add_walls(TriangleMesh& m, const Layout& L, const WorldConfig& cfg,
               ObjectLog& log);  // world_roadside
void add_pit_wall(TriangleMesh& m, const Layout& L, const WorldConfig& cfg,
                  ObjectLog& log);  // world_roadside
void add_signs(TriangleMesh& m, const Layout& L, const WorldConfig& cfg,
               ObjectLog& log);  // world_roadside
void add_poles(TriangleMesh& m, const Layout& L, const WorldConfig& cfg,
               ObjectLog& log);  // world_roadside
void add_catch_fences(TriangleMesh& m, const Layout& L, const WorldConfig& cfg,
                      ObjectLog& log);  // world_fences
void add_trees(TriangleMesh& m, const Layout& L, const WorldConfig& cfg,
               ObjectLog& log);  // world_park
void add_bushes(TriangleMesh& m, const Layout& L, const WorldConfig& cfg,
                ObjectLog& log);  // world_park
void add_marshal_posts(TriangleMesh& m, const Layout& L, const WorldConfig& cfg,
                       ObjectLog& log);  // world_marshals
void add_parked_vehicles(TriangleMesh& m, const Layout& L, const WorldConfig& cfg,
                         ObjectLog& log);  // world_marshals
void add_buildings(TriangleMesh& m, const Layout& L, const WorldConfig& cfg,
                   ObjectLog& log);  // world_scenery
void add_overpass(TriangleMesh& m, const Layout& L, const WorldConfig& cfg,
                  ObjectLog& log);  // world_scenery

}  // namespace lb::world
