// Track description loader: YAML -> TrackDescription, every field checked through Fields.
#include <filesystem>
#include <lb/scenarios/track_yaml.hpp>
#include <lb/scenarios/yaml_fields.hpp>

namespace lb {
namespace {

constexpr double kMaxLap_m = 100000.0;  // longest closed centreline accepted [m]

std::vector<Eigen::Vector2d> read_polyline(const Fields& f) {
  const YamlNode n = f.node("polyline");
  if (!n || n.is_null()) f.fail("polyline", "missing");
  if (!n.is_sequence()) f.fail("polyline", "expected a list of [x_m, y_m] points");
  if (n.size() < 4) f.fail("polyline", "needs at least 4 points, has " + std::to_string(n.size()));
  std::vector<Eigen::Vector2d> pts;
  for (size_t i = 0; i < n.size(); ++i) {
    const YamlNode p = n[i];
    const std::string field = f.field("polyline") + "[" + std::to_string(i) + "]";
    if (!p.is_sequence() || p.size() != 2)
      throw ConfigError(f.file(), p.line(), field, "expected [x_m, y_m]");
    const std::optional<double> x = p[0].number(), y = p[1].number();
    if (!x || !y) throw ConfigError(f.file(), p.line(), field, "wrong type (expected two numbers)");
    pts.emplace_back(*x, *y);
    if (!pts.back().allFinite()) throw ConfigError(f.file(), p.line(), field, "not finite");
    if (i > 0 && (pts[i] - pts[i - 1]).norm() < 1e-6)
      throw ConfigError(f.file(), p.line(), field, "duplicate of the previous point");
  }
  // The closed polygon's perimeter bounds the lap: the Track tables its spline every 0.5 m, so
  // a point at 1e300 m was a std::length_error (exit 1) and an out-of-range cast to int.
  double perimeter_m = 0.0;
  for (size_t i = 0; i < pts.size(); ++i)
    perimeter_m += (pts[(i + 1) % pts.size()] - pts[i]).norm();
  if (!(perimeter_m <= kMaxLap_m))
    f.fail("polyline", "the closed polyline is " + std::to_string(perimeter_m / 1000.0) +
                           " km long, more than 100 km (points are metres from the origin)");
  if ((pts.back() - pts.front()).norm() < 1e-6)
    throw ConfigError(f.file(), n[n.size() - 1].line(),
                      f.field("polyline") + "[" + std::to_string(n.size() - 1) + "]",
                      "repeats the first point (the loop closes implicitly)");
  return pts;
}

GeoOrigin read_origin(const Fields& parent) {
  Fields f = parent.child("origin");
  GeoOrigin o;
  f.req("utm_zone", o.utm_zone).opt("northern", o.northern);
  f.req("easting_m", o.easting_m).req("northing_m", o.northing_m).opt("height_m", o.height_m);
  f.check_range("utm_zone", o.utm_zone, 1, 60);
  f.finish();
  return o;
}

// Checked after everything else (the tests' error files have other faults and origin 0, 0).
void check_utm_range(const Fields& parent, const GeoOrigin& o) {
  const Fields f = parent.child("origin");
  // Inside GeographicLib's UTM limits (easting 0..1000 km; northing -9100..9600 km north,
  // 1100..19600 km south) with room for a 100 km lap around the origin; outside them the
  // conversion threw a RuntimeError (exit 1) at run time.
  f.check_range("easting_m", o.easting_m, 100000.0, 900000.0);
  if (o.northern)
    f.check_range("northing_m", o.northing_m, 0.0, 9500000.0);
  else
    f.check_range("northing_m", o.northing_m, 1200000.0, 10000000.0);
}

std::vector<TrackSection> read_sections(const Fields& f, double length_m) {
  std::vector<TrackSection> out;
  const YamlNode n = f.node("sections");
  if (!n || n.is_null()) return out;
  if (!n.is_sequence()) f.fail("sections", "expected a list of {name, s_from_m, s_to_m}");
  for (size_t i = 0; i < n.size(); ++i) {
    const Fields sf = f.element("sections", i);
    TrackSection sec;
    sf.req("name", sec.name).req("s_from_m", sec.s_from_m).req("s_to_m", sec.s_to_m);
    sf.check_range("s_from_m", sec.s_from_m, 0.0, length_m);
    sf.check_range("s_to_m", sec.s_to_m, 0.0, length_m);
    if (!(sec.s_from_m < sec.s_to_m)) sf.fail("s_to_m", "must be greater than s_from_m");
    sf.finish();
    out.push_back(sec);
  }
  return out;
}

// Twice the signed area of the polygon (> 0 counter-clockwise).
double signed_area2(const std::vector<Eigen::Vector2d>& p) {
  double a = 0.0;
  for (size_t i = 0; i < p.size(); ++i) {
    const Eigen::Vector2d& q = p[(i + 1) % p.size()];
    a += p[i].x() * q.y() - p[i].y() * q.x();
  }
  return a;
}

}  // namespace

TrackDescription load_track_file(const std::string& path) {
  const YamlNode root = load_yaml_file(path);
  if (!root || root.is_null()) throw ConfigError(path, 1, "(top level)", "empty file");
  Fields f(root, path);
  TrackDescription d;
  d.name = std::filesystem::path(path).stem().string();
  std::string direction;
  f.opt("name", d.name).opt("direction", direction);
  f.opt("lane_count", d.lane_count).opt("lane_width_m", d.lane_width_m);
  f.opt("verge_left_m", d.verge_left_m).opt("verge_right_m", d.verge_right_m);
  f.opt("runoff_left_m", d.runoff_left_m).opt("runoff_right_m", d.runoff_right_m);
  f.opt("barrier_offset_m", d.barrier_offset_m);
  if (d.lane_count < 1) f.fail("lane_count", "must be at least 1");
  f.check_positive("lane_width_m", d.lane_width_m);
  for (const char* k :
       {"verge_left_m", "verge_right_m", "runoff_left_m", "runoff_right_m", "barrier_offset_m"}) {
    double v = 0.0;
    f.opt(k, v);
    if (!(v >= 0.0)) f.fail(k, "must not be negative");
  }
  d.polyline = read_polyline(f);
  if (!direction.empty()) {
    if (direction != "clockwise" && direction != "counter-clockwise")
      f.fail("direction", "must be \"clockwise\" or \"counter-clockwise\"");
    if ((signed_area2(d.polyline) < 0.0) != (direction == "clockwise"))
      f.fail("direction", "the polyline runs the other way");
  }
  d.origin = read_origin(f);
  d.sections = read_sections(f, Track(d).length_m());
  f.finish();
  check_utm_range(f, d.origin);
  return d;
}

std::string default_track_path(const std::string& name_or_path) {
  const std::filesystem::path p(name_or_path);
  if (name_or_path.find('/') != std::string::npos || p.extension() == ".yaml" ||
      p.extension() == ".yml")
    return name_or_path;
  return std::string(LB_SOURCE_DIR) + "/sim/tracks/" + name_or_path + ".yaml";
}

Track load_track(const std::string& name_or_path) {
  const std::string path = default_track_path(name_or_path);
  // A name that is no shipped track: say which there are (as an unknown LiDAR model does).
  if (path != name_or_path && !std::filesystem::is_regular_file(path))
    throw ConfigError(path, 0, "",
                      "no such track (tracks: " +
                          yaml_names_in(std::filesystem::path(path).parent_path().string()) +
                          "; or a track file path)");
  return Track(load_track_file(path));
}

}  // namespace lb
