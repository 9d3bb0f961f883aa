// Marshal posts behind the barrier (a hut with its retroreflective number board facing the
// traffic), alternating sides around the lap, and service vehicles (medical car, marshals'
// van, recovery truck) parked beside some of them: static objects a detector may see.
#include <cmath>
#include <lb/core/pose.hpp>
#include <lb/sim/track.hpp>
#include <lb/sim/vehicle_mesh.hpp>

#include "world_internal.hpp"

namespace lb::world {
namespace {

constexpr double kHutHalfLen_m = 1.0, kHutHalfWid_m = 0.8, kHutHeight_m = 2.4;
constexpr double kBehind_m = 1.0;        // hut's road side behind the barrier's back [m]
constexpr double kVehicleAhead_m = 7.0;  // a parked vehicle's centre past its post [m]

struct Site {
  double s_m = 0.0;
  int k = 0;  // side index
};

// Where there is room between a built barrier and wall, away from buildings and the pits.
bool room_at(const Layout& L, const WorldConfig& cfg, int k, double s) {
  const size_t i = station_at(L, s);
  return !L.side[k][i].pit && !near_structure(L, cfg, s, side_sign(k), 10.0) &&
         barrier_segment_built(L, cfg, k, i, false) && barrier_segment_built(L, cfg, k, i, true);
}

// Every post's place: every spacing_m from half a spacing, sides alternating.
std::vector<Site> post_sites(const Layout& L, const WorldConfig& cfg) {
  std::vector<Site> out;
  const double lap = L.track->length_m(), step = cfg.marshals.spacing_m;
  int n = 0;
  for (double s = 0.5 * step; s < lap; s += step, ++n) {
    const Site site{s, n % 2};
    if (room_at(L, cfg, site.k, s)) out.push_back(site);
  }
  return out;
}

// The footprint (half sizes) at d beyond the centreline clears every barrier by `margin`.
bool footprint_clear(const Layout& L, const WorldConfig& cfg, int k, double s, double d,
                     double half_len, double half_wid, double margin) {
  for (double ds : {-half_len, half_len})
    for (double dd : {-half_wid, half_wid})
      if (behind_barrier_m(L, cfg, L.track->point(s + ds, side_sign(k) * (d + dd))) < margin)
        return false;
  return true;
}

double gap_centre_m(const Layout& L, const WorldConfig& cfg, int k, double s) {
  const SideLayout& S = L.side[k][station_at(L, s)];
  return S.barrier_m + cfg.barrier_thickness_m + 0.5 * cfg.wall_gap_m;
}

}  // namespace

void add_marshal_posts(TriangleMesh& m, const Layout& L, const WorldConfig& cfg, ObjectLog& log) {
  const Track& track = *L.track;
  for (const Site& p : post_sites(L, cfg)) {
    const SideLayout& S = L.side[p.k][station_at(L, p.s_m)];
    const double d = S.barrier_m + cfg.barrier_thickness_m + kBehind_m + kHutHalfWid_m;
    if (!footprint_clear(L, cfg, p.k, p.s_m, d, kHutHalfLen_m, kHutHalfWid_m, 0.5)) continue;
    const double heading = track.at(p.s_m).heading_rad;
    const Eigen::Vector2d c = track.point(p.s_m, side_sign(p.k) * d);
    const Eigen::Vector2d t(std::cos(heading), std::sin(heading));
    log.begin();
    add_oriented_box(m, c, heading, kHutHalfLen_m, kHutHalfWid_m, 0.0, kHutHeight_m,
                     Material::kBuilding, Material::kBuilding);
    // The number board on the hut's roof at its upstream end, facing the traffic.
    add_oriented_box(m, c - (kHutHalfLen_m - 0.05) * t, heading, 0.03, 0.45, kHutHeight_m,
                     kHutHeight_m + 0.7, Material::kMetal, Material::kSign);
    log.end(StaticClass::kMarshalPost, heading);
  }
}

void add_parked_vehicles(TriangleMesh& m, const Layout& L, const WorldConfig& cfg, ObjectLog& log) {
  const int count = cfg.marshals.parked_vehicles;
  const std::vector<Site> posts = post_sites(L, cfg);
  if (count <= 0 || posts.empty()) return;
  const char* kinds[] = {"car", "van", "truck"};
  const Track& track = *L.track;
  for (int j = 0; j < count && j < static_cast<int>(posts.size()); ++j) {
    // Spread over the posts (every post when there are more vehicles than posts).
    const Site& p = posts[static_cast<size_t>(j) * posts.size() / static_cast<size_t>(count)];
    const std::string kind = kinds[j % 3];
    const VehicleDims dims = default_dims(kind);
    const double s = p.s_m + kVehicleAhead_m, d = gap_centre_m(L, cfg, p.k, s);
    if (!room_at(L, cfg, p.k, s) ||
        !footprint_clear(L, cfg, p.k, s, d, 0.5 * dims.length_m, 0.5 * dims.width_m, 0.5))
      continue;
    const Eigen::Vector2d c = track.point(s, side_sign(p.k) * d);
    const double heading = track.at(s).heading_rad;
    const Eigen::Affine3f T = planar_pose(c.x(), c.y(), 0.0, heading).cast<float>();
    TriangleMesh v = make_vehicle_mesh(kind, dims);
    for (auto& x : v.vertices) x = T * x;
    log.begin();
    m.append(v);
    log.end(StaticClass::kParkedVehicle, heading);
  }
}

}  // namespace lb::world
