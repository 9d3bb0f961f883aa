// lidarbench world export: writes the generated world (optionally with one of each vehicle
// mesh on the main straight) as OBJ or PLY for a mesh viewer.
#include <spdlog/spdlog.h>

#include <cmath>
#include <filesystem>
#include <lb/core/pose.hpp>
#include <lb/scenarios/scenario_yaml.hpp>
#include <lb/scenarios/track_yaml.hpp>
#include <lb/sim/mesh_io.hpp>
#include <lb/sim/vehicle_mesh.hpp>
#include <lb/sim/world.hpp>
#include <memory>
#include <optional>

#include "commands.hpp"

namespace lb::app {
namespace {

struct WorldExportOptions {
  std::string track = "monza";  // name under sim/tracks/ or a path
  std::string scenario;         // "": the default world; else the scenario's track and world
  std::string out;              // .obj or .ply
  bool with_vehicles = false;
  std::optional<std::uint64_t> seed;  // the world's seed (default: WorldConfig's, the scenario's)
};

// Each vehicle kind parked in a lane, 12 m apart from s = 40 m, in world coordinates.
TriangleMesh vehicles_on_track(const Track& track) {
  TriangleMesh out;
  const char* kinds[] = {"van", "quadricycle", "car", "truck", "motorbike", "pedestrian"};
  double s = 40.0;
  int lane = 0;
  for (const char* kind : kinds) {
    const TrackSample c = track.at(s);
    const Eigen::Vector2d p = track.point(s, track.lane_offset_m(lane));
    const Eigen::Affine3f T = planar_pose(p.x(), p.y(), 0.0, c.heading_rad).cast<float>();
    TriangleMesh m = make_vehicle_mesh(kind, default_dims(kind));
    for (auto& v : m.vertices) v = T * v;
    out.append(m);
    s += 12.0;
    lane = (lane + 1) % std::max(1, track.description().lane_count);
  }
  return out;
}

void run_world_export(const WorldExportOptions& o) {
  WorldConfig cfg;
  std::string track_name = o.track;
  if (!o.scenario.empty()) {
    const ScenarioConfig sc = load_scenario_file(o.scenario);
    cfg = sc.world;
    track_name = sc.track;
  }
  if (o.seed) cfg.seed = *o.seed;
  const Track track = load_track(track_name);
  World world = build_world(track, cfg);
  TriangleMesh& mesh = world.mesh;
  std::vector<MeshGroup> groups;  // one `o`/`g` per family, so a 3D tool can pick them
  for (const FamilyRange& f : world.families)
    groups.push_back({to_string(f.family), f.first_triangle, f.end_triangle});
  if (o.with_vehicles) {
    const auto first = static_cast<std::uint32_t>(mesh.triangles.size());
    mesh.append(vehicles_on_track(track));
    groups.push_back({"vehicles", first, static_cast<std::uint32_t>(mesh.triangles.size())});
  }
  const std::filesystem::path parent = std::filesystem::path(o.out).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  write_mesh(mesh, o.out, groups);
  spdlog::info("wrote {} ({} vertices, {} triangles)", o.out, mesh.vertices.size(),
               mesh.triangles.size());
}

}  // namespace

void add_world_commands(CLI::App& root) {
  CLI::App* world = root.add_subcommand("world", "The generated 3D world around a track");
  world->require_subcommand(1);
  auto opts = std::make_shared<WorldExportOptions>();
  CLI::App* exp = world->add_subcommand(
      "export",
      "Write the world mesh (road, barriers, park, buildings, ...) as OBJ (+.mtl; an `o`/`g` "
      "per family) or PLY");
  exp->add_option("--track", opts->track, "Track name under sim/tracks/ or a track YAML path")
      ->capture_default_str();
  exp->add_option("--out", opts->out, "Output file; the format follows the extension (.obj, .ply)")
      ->required();
  exp->add_flag("--with-vehicles", opts->with_vehicles,
                "Add one of each vehicle mesh on the main straight (from s = 40 m)");
  exp->add_option("--scenario", opts->scenario,
                  "Take the track and the `world` block (and seed) of this scenario");
  exp->add_option("--seed", opts->seed,
                  "Seed of the world's random placement (default " +
                      std::to_string(WorldConfig{}.seed) + ", or the scenario's)");
  exp->callback([opts] { run_world_export(*opts); });
}

}  // namespace lb::app
