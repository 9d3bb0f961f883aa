// `lidarbench track info` and `lidarbench track export`.
#include <cstdio>
#include <iostream>
#include <lb/core/atomic_file.hpp>
#include <lb/scenarios/track_yaml.hpp>
#include <lb/sim/geo.hpp>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.hpp"

namespace lb::app {
namespace {

struct TrackOptions {
  std::string track = "monza";  // a name under sim/tracks/ or a path
  bool json = false;
  std::string csv;
  double step_m = 5.0;  // export spacing [m]
};

nlohmann::json track_info_json(const Track& t) {
  const TrackDescription& d = t.description();
  const GeoPoint g = local_to_geo(d.origin, {0.0, 0.0, 0.0});
  nlohmann::json j;
  j["name"] = d.name;
  j["lap_length_m"] = t.length_m();
  j["direction"] = t.orientation() < 0 ? "clockwise" : "counter-clockwise";
  j["lane_count"] = d.lane_count;
  j["lane_width_m"] = d.lane_width_m;
  j["road_width_m"] = t.road_width_m();
  j["control_points"] = d.polyline.size();
  j["sections"] = nlohmann::json::array();
  for (const TrackSection& s : d.sections)
    j["sections"].push_back({{"name", s.name}, {"s_from_m", s.s_from_m}, {"s_to_m", s.s_to_m}});
  j["origin"] = {{"lat_deg", g.lat_deg},
                 {"lon_deg", g.lon_deg},
                 {"utm_zone", d.origin.utm_zone},
                 {"northern", d.origin.northern},
                 {"easting_m", d.origin.easting_m},
                 {"northing_m", d.origin.northing_m}};
  return j;
}

void print_info(const Track& t, bool json) {
  const nlohmann::json j = track_info_json(t);
  if (json) {
    std::cout << j.dump(2) << "\n";
    return;
  }
  const nlohmann::json& o = j["origin"];
  std::printf("track      %s\nlap        %.1f m, %s\nlanes      %d x %.2f m (road %.2f m)\n",
              j["name"].get<std::string>().c_str(), t.length_m(),
              j["direction"].get<std::string>().c_str(), j["lane_count"].get<int>(),
              j["lane_width_m"].get<double>(), t.road_width_m());
  std::printf("origin     %.6f N %.6f E = UTM %d%s E %.3f N %.3f\n", o["lat_deg"].get<double>(),
              o["lon_deg"].get<double>(), o["utm_zone"].get<int>(),
              o["northern"].get<bool>() ? "N" : "S", o["easting_m"].get<double>(),
              o["northing_m"].get<double>());
  std::printf("sections   %-22s %9s %9s\n", "name", "s_from_m", "s_to_m");
  for (const auto& s : j["sections"])
    std::printf("           %-22s %9.1f %9.1f\n", s["name"].get<std::string>().c_str(),
                s["s_from_m"].get<double>(), s["s_to_m"].get<double>());
}

void export_csv(const Track& t, const std::string& path, double step_m) {
  AtomicOfstream out(path);
  out.stream() << "x_m,y_m\n";
  char line[64];
  for (const TrackSample& c : t.sample(step_m)) {
    std::snprintf(line, sizeof line, "%.3f,%.3f\n", c.position.x(), c.position.y());
    out.stream() << line;
  }
  out.commit();
}

}  // namespace

void add_track_commands(CLI::App& root) {
  auto opt = std::make_shared<TrackOptions>();
  CLI::App* track = root.add_subcommand("track", "Track model: information and export");
  track->require_subcommand(1);

  CLI::App* info = track->add_subcommand("info", "Lap length, direction, sections, georeference");
  info->add_option("--track", opt->track, "Track name (under sim/tracks/) or YAML path")
      ->capture_default_str();
  info->add_flag("--json", opt->json, "Print JSON instead of a table");
  info->callback([opt] { print_info(load_track(opt->track), opt->json); });

  CLI::App* exp = track->add_subcommand("export", "Write the centreline as x_m,y_m CSV rows");
  exp->add_option("--track", opt->track, "Track name (under sim/tracks/) or YAML path")
      ->capture_default_str();
  exp->add_option("--csv", opt->csv, "Output CSV file (written atomically)")->required();
  exp->add_option("--step", opt->step_m, "Spacing of the rows along the centreline [m]")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 5.0));
  exp->callback([opt] { export_csv(load_track(opt->track), opt->csv, opt->step_m); });
}

}  // namespace lb::app
