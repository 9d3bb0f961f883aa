#pragma once
// Georeference of the local world frame (x east, y north, z up; metres) through the UTM grid
// of the track's GeoOrigin: local (x, y) = UTM (E, N) - origin (E, N), z = height - origin
// height. Conversions via GeographicLib (UTMUPS, WGS84).
#include <Eigen/Core>
#include <lb/sim/track.hpp>

namespace lb {

struct GeoPoint {
  double lat_deg = 0.0;   // WGS84 latitude, + north
  double lon_deg = 0.0;   // WGS84 longitude, + east
  double height_m = 0.0;  // ellipsoidal height
};

// Local (x, y) [m] -> UTM (easting, northing) [m] in the origin's zone and back.
Eigen::Vector2d local_to_utm(const GeoOrigin& origin, const Eigen::Vector2d& p_local);
Eigen::Vector2d utm_to_local(const GeoOrigin& origin, const Eigen::Vector2d& en_m);

// Local (x, y, z) [m] <-> geodetic. geo_to_local projects into the origin's zone even when the
// point lies in a neighbouring one (so the local frame stays one continuous grid).
GeoPoint local_to_geo(const GeoOrigin& origin, const Eigen::Vector3d& p_local);
Eigen::Vector3d geo_to_local(const GeoOrigin& origin, const GeoPoint& g);

// Grid convergence [rad] at a local point: the angle from true north to grid north, positive
// when grid north lies east of true north (GeographicLib's gamma). A bearing (clockwise from
// true north, as GNSS reports it) converts to a grid bearing as  grid = true - convergence.
double grid_convergence_rad(const GeoOrigin& origin, const Eigen::Vector2d& p_local);

}  // namespace lb
