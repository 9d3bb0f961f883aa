// Local frame <-> UTM <-> WGS84 through GeographicLib::UTMUPS.
#include <GeographicLib/UTMUPS.hpp>
#include <cmath>
#include <lb/core/error.hpp>
#include <lb/sim/geo.hpp>

namespace lb {

Eigen::Vector2d local_to_utm(const GeoOrigin& origin, const Eigen::Vector2d& p_local) {
  return p_local + Eigen::Vector2d(origin.easting_m, origin.northing_m);
}

Eigen::Vector2d utm_to_local(const GeoOrigin& origin, const Eigen::Vector2d& en_m) {
  return en_m - Eigen::Vector2d(origin.easting_m, origin.northing_m);
}

GeoPoint local_to_geo(const GeoOrigin& origin, const Eigen::Vector3d& p_local) {
  const Eigen::Vector2d en = local_to_utm(origin, p_local.head<2>());
  GeoPoint g;
  try {
    GeographicLib::UTMUPS::Reverse(origin.utm_zone, origin.northern, en.x(), en.y(), g.lat_deg,
                                   g.lon_deg);
  } catch (const GeographicLib::GeographicErr& e) {
    throw RuntimeError(std::string("UTM to geodetic: ") + e.what());
  }
  g.height_m = p_local.z() + origin.height_m;
  return g;
}

Eigen::Vector3d geo_to_local(const GeoOrigin& origin, const GeoPoint& g) {
  int zone = 0;
  bool northp = false;
  double e = 0.0, n = 0.0;
  try {
    GeographicLib::UTMUPS::Forward(g.lat_deg, g.lon_deg, zone, northp, e, n, origin.utm_zone);
  } catch (const GeographicLib::GeographicErr& err) {
    throw RuntimeError(std::string("geodetic to UTM: ") + err.what());
  }
  // UTMUPS picks the hemisphere from the latitude; the local grid uses the origin's.
  if (northp != origin.northern) n += origin.northern ? -10000000.0 : 10000000.0;
  const Eigen::Vector2d p = utm_to_local(origin, {e, n});
  return {p.x(), p.y(), g.height_m - origin.height_m};
}

double grid_convergence_rad(const GeoOrigin& origin, const Eigen::Vector2d& p_local) {
  const GeoPoint g = local_to_geo(origin, {p_local.x(), p_local.y(), 0.0});
  int zone = 0;
  bool northp = false;
  double e = 0.0, n = 0.0, gamma_deg = 0.0, k = 0.0;
  GeographicLib::UTMUPS::Forward(g.lat_deg, g.lon_deg, zone, northp, e, n, gamma_deg, k,
                                 origin.utm_zone);
  return gamma_deg * M_PI / 180.0;
}

}  // namespace lb
