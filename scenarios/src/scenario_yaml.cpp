#include <filesystem>
#include <lb/detectors/detector.hpp>
#include <lb/detectors/plugin.hpp>
#include <lb/eval/results.hpp>
#include <lb/scenarios/detector_yaml.hpp>
#include <lb/scenarios/evaluation_yaml.hpp>
#include <lb/scenarios/gnss_yaml.hpp>
#include <lb/scenarios/lidar_yaml.hpp>
#include <lb/scenarios/scenario_yaml.hpp>
#include <lb/scenarios/track_yaml.hpp>
#include <lb/scenarios/world_yaml.hpp>
#include <lb/scenarios/yaml_fields.hpp>
#include <set>
#include <stdexcept>

#include "scenario_checks.hpp"

namespace lb {
namespace {

BehaviourKind parse_kind(const Fields& f, const std::string& text) {
  static const std::map<std::string, BehaviourKind> kinds = {
      {"cruise", BehaviourKind::kCruise},           {"follow", BehaviourKind::kFollow},
      {"overtake", BehaviourKind::kOvertake},       {"let_overtake", BehaviourKind::kLetOvertake},
      {"side_by_side", BehaviourKind::kSideBySide}, {"change_lane", BehaviourKind::kChangeLane}};
  const auto it = kinds.find(text);
  if (it == kinds.end())
    f.fail("do", "unknown behaviour '" + text +
                     "' (cruise, follow, overtake, let_overtake, side_by_side, change_lane)");
  return it->second;
}

Trigger read_trigger(const Fields& at, double lap_m) {
  static const std::pair<const char*, Trigger::Kind> keys[] = {
      {"t_s", Trigger::Kind::kTime},
      {"s_m", Trigger::Kind::kArcLength},
      {"gap_below_m", Trigger::Kind::kGapBelow},
      {"gap_above_m", Trigger::Kind::kGapAbove}};
  Trigger t;
  int found = 0;
  for (const auto& [key, kind] : keys) {
    if (!at.has(key)) continue;
    at.opt(key, t.value);
    t.kind = kind;
    ++found;
  }
  at.finish();
  if (found != 1) at.fail("", "needs exactly one of t_s, s_m, gap_below_m, gap_above_m");
  check_trigger(at, t, lap_m);
  return t;
}

BehaviourStep read_step(const Fields& f, int lane_count, double lap_m) {
  BehaviourStep b;
  b.at = read_trigger(f.child("at"), lap_m);
  std::string kind, side = "left";
  f.req("do", kind).opt("target", b.target).opt("speed_mps", b.speed_mps);
  b.kind = parse_kind(f, kind);
  f.opt("time_gap_s", b.time_gap_s).opt("distance_gap_m", b.distance_gap_m).opt("side", side);
  f.opt("speed_delta_mps", b.speed_delta_mps).opt("clearance_m", b.clearance_m).opt("lane", b.lane);
  f.finish();
  if (side != "left" && side != "right") f.fail("side", "must be left or right");
  b.side = side == "left" ? +1 : -1;
  check_step_ranges(f, b, lane_count);
  const bool needs_target =
      b.kind == BehaviourKind::kFollow || b.kind == BehaviourKind::kOvertake ||
      b.kind == BehaviourKind::kSideBySide || b.kind == BehaviourKind::kLetOvertake;
  if (needs_target && b.target.empty()) f.fail("target", "missing (behaviour '" + kind + "')");
  return b;
}

// A vehicle's RTK-GNSS receiver: the paper's defaults (ego: antenna at the LiDAR with a heading
// solution; others: 1.2 m ahead of the back), then the vehicle's `gnss` block.
GnssConfig read_vehicle_gnss(const Fields& f, const VehicleSpec& v, bool is_ego) {
  GnssConfig g = is_ego ? ego_gnss_config() : van_gnss_config(v.type.length_m, v.type.height_m);
  if (f.has("gnss")) read_gnss_config(f.child("gnss"), g);
  return g;
}

VehicleSpec read_vehicle(const Fields& f, ScenarioConfig& cfg, const Track& track) {
  VehicleSpec v;
  std::string type = "van";
  f.req("name", v.name).opt("type", type);
  try {
    v.type = vehicle_type_preset(type);
  } catch (const std::invalid_argument& e) {
    f.fail("type", e.what());
  }
  f.opt("length_m", v.type.length_m)
      .opt("width_m", v.type.width_m)
      .opt("height_m", v.type.height_m);
  f.opt("max_speed_mps", v.type.max_speed_mps).opt("accel_mps2", v.type.accel_mps2);
  f.opt("decel_mps2", v.type.decel_mps2);
  check_vehicle_type(f, v.type);
  double offset_m = 0.0;
  if (f.has("start")) {
    const Fields s = f.child("start");
    s.opt("offset_m", offset_m).opt("lane", v.start_lane).opt("speed_mps", v.start_speed_mps);
    s.finish();
    if (v.start_lane < 0 || v.start_lane >= track.description().lane_count)
      s.fail("lane", "must be in [0, " + std::to_string(track.description().lane_count - 1) + "]");
    check_start(s, v.start_speed_mps, offset_m, track.length_m());
  }
  v.start_s_m = wrap_s(cfg.start_s_m + offset_m, track.length_m());
  const YamlNode steps = f.node("behaviours");
  if (steps && !steps.is_sequence()) f.fail("behaviours", "expected a list");
  double last_t_s = 0.0;  // of the latest time trigger: steps fire in order
  for (size_t i = 0; i < steps.size(); ++i) {
    const Fields sf = f.element("behaviours", i);
    v.timeline.push_back(read_step(sf, track.description().lane_count, track.length_m()));
    const Trigger& at = v.timeline.back().at;
    if (at.kind != Trigger::Kind::kTime) continue;
    if (at.value < last_t_s)
      sf.child("at").fail("t_s", "goes back in time (an earlier step starts at " +
                                     std::to_string(last_t_s) + " s; steps fire in order)");
    last_t_s = at.value;
    if (at.value >= cfg.duration_s)
      cfg.warnings.push_back(f.file() + ":" + std::to_string(sf.child("at").line_of("t_s")) +
                             ": field '" + sf.field("at.t_s") + "': " + std::to_string(at.value) +
                             " s is not before duration_s (" + std::to_string(cfg.duration_s) +
                             " s): the step never starts");
  }
  cfg.gnss.push_back(read_vehicle_gnss(f, v, v.name == cfg.ego));
  f.finish();
  return v;
}

void read_start(const Fields& f, ScenarioConfig& cfg, const Track& track) {
  if (!f.has("start")) return;
  const Fields s = f.child("start");
  std::string section;
  double offset_m = 0.0, s_m = 0.0;
  s.opt("section", section).opt("s_m", s_m).opt("offset_m", offset_m);
  s.finish();
  if (!section.empty()) {
    const TrackSection* sec = track.find_section(section);
    if (!sec) {
      std::string names;
      for (const TrackSection& t : track.description().sections)
        names += (names.empty() ? "" : ", ") + t.name;
      s.fail("section",
             "no section '" + section + "' on track '" + cfg.track + "' (sections: " + names + ")");
    }
    s_m = sec->s_from_m;
  }
  if (!(s_m >= 0 && s_m < track.length_m())) s.fail("s_m", "outside the lap [0, length)");
  check_start(s, 0.0, offset_m, track.length_m());
  cfg.start_s_m = wrap_s(s_m + offset_m, track.length_m());
}

// The track a scenario names; a missing track is an error of the scenario's `track` field.
Track load_scenario_track(const Fields& f, const std::string& name) {
  const std::string path = default_track_path(name);
  if (std::filesystem::is_regular_file(path)) return Track(load_track_file(path));
  if (path != name)  // a name, not a path: say which tracks there are
    f.fail("track", "no track '" + name + "' (tracks: " +
                        yaml_names_in(std::filesystem::path(path).parent_path().string()) +
                        "; or a track file path)");
  f.fail("track", "no track '" + name + "' (" + path + ": no such file)");
}

void read_detectors(const Fields& f, ScenarioConfig& cfg) {
  const YamlNode list = f.node("detectors");
  if (!list) return;
  if (!list.is_sequence()) f.fail("detectors", "expected a list");
  for (size_t i = 0; i < list.size(); ++i) {
    DetectorSpec d;
    if (list[i].is_scalar()) {
      d.name = list[i].scalar();
    } else {
      d = read_detector_block(f.element("detectors", i));
    }
    check_detector(f, "detectors", d);
    // Each detector writes detections/NAME.jsonl and a results.json entry under its name.
    for (const DetectorSpec& other : cfg.detectors)
      if (other.name == d.name)
        throw ConfigError(f.file(), list[i].line(), "detectors[" + std::to_string(i) + "]",
                          "duplicate detector name '" + d.name + "'");
    cfg.detectors.push_back(d);
  }
}

void read_outputs(const Fields& f, ScenarioConfig& cfg) {
  if (!f.has("outputs")) return;
  const Fields o = f.child("outputs");
  std::string frames = "none";
  o.opt("frames", frames).opt("gt", cfg.outputs.gt).opt("gnss", cfg.outputs.gnss);
  o.opt("report", cfg.outputs.report).opt("kitti_tracking", cfg.outputs.kitti_tracking);
  o.opt("mcap", cfg.outputs.mcap);
  o.finish();
  static const std::map<std::string, FrameFormat> formats = {{"none", FrameFormat::kNone},
                                                             {"pcd", FrameFormat::kPcd},
                                                             {"bin", FrameFormat::kBin},
                                                             {"pcap", FrameFormat::kPcap}};
  const auto it = formats.find(frames);
  if (it == formats.end()) o.fail("frames", "must be none, pcd, bin or pcap");
  cfg.outputs.frames = it->second;
  // The bag's clouds are read back from the exported frames, its boxes from gt.csv.
  if (cfg.outputs.mcap && cfg.outputs.frames != FrameFormat::kPcd &&
      cfg.outputs.frames != FrameFormat::kBin)
    o.fail("mcap", "needs outputs.frames: pcd or bin (the bag's clouds are read from them)");
  if (cfg.outputs.mcap && !cfg.outputs.gt) o.fail("mcap", "needs outputs.gt: true");
}

void read_sensors(const Fields& f, ScenarioConfig& cfg) {
  if (!f.has("sensors")) return;
  const Fields s = f.child("sensors");
  if (s.has("lidar")) {
    read_lidar_config(s.child("lidar"), cfg.lidar);
    cfg.lidar_enabled = true;
    // Every draw derives from the scenario seed unless the block sets its own.
    if (!s.child("lidar").has("seed")) cfg.lidar.seed = cfg.seed;
  }
  s.opt("gnss", cfg.gnss_enabled);
  s.finish();
}

void check_references(const Fields& f, const ScenarioConfig& cfg) {
  std::set<std::string> names;
  for (const auto& v : cfg.vehicles)
    if (!names.insert(v.name).second) f.fail("vehicles", "duplicate vehicle name '" + v.name + "'");
  for (const auto& v : cfg.vehicles)
    for (const auto& b : v.timeline)
      if (!b.target.empty() && (!names.count(b.target) || b.target == v.name))
        f.fail("vehicles", "vehicle '" + v.name + "': behaviour target '" + b.target +
                               "' is not another vehicle");
  if (!names.count(cfg.ego)) f.fail("ego", "no vehicle named '" + cfg.ego + "'");
  if (!names.count(cfg.target)) f.fail("target", "no vehicle named '" + cfg.target + "'");
}

}  // namespace

std::shared_ptr<const Track> scenario_track(const ScenarioConfig& cfg) {
  if (cfg.track_loaded) return cfg.track_loaded;
  return std::make_shared<const Track>(load_track(cfg.track));
}

ScenarioConfig load_scenario_file(const std::string& path, FieldLog* log) {
  Fields f(load_yaml_file(path), path);
  f.log_to(log);
  ScenarioConfig cfg;
  cfg.file = path;
  f.opt("name", cfg.name).opt("track", cfg.track).opt("duration_s", cfg.duration_s);
  f.opt("step_s", cfg.traffic.step_s).opt("seed", cfg.seed);
  f.opt("lane_change_duration_s", cfg.traffic.lane_change_duration_s);
  f.opt("lateral_accel_mps2", cfg.traffic.profile.lateral_accel_mps2);
  f.opt("ego", cfg.ego).opt("target", cfg.target);
  check_top_level(f, cfg);
  cfg.traffic.seed = cfg.seed;
  cfg.track_loaded = std::make_shared<const Track>(load_scenario_track(f, cfg.track));
  const Track& track = *cfg.track_loaded;
  read_start(f, cfg, track);
  const YamlNode vs = f.node("vehicles");
  if (!vs.is_sequence() || vs.size() == 0) f.fail("vehicles", "expected a non-empty list");
  for (size_t i = 0; i < vs.size(); ++i)
    cfg.vehicles.push_back(read_vehicle(f.element("vehicles", i), cfg, track));
  read_detectors(f, cfg);
  read_outputs(f, cfg);
  read_sensors(f, cfg);
  // The atmosphere is the scene's, not the sensor's; only the LiDAR model sees it so far.
  if (f.has("weather")) read_weather(f.child("weather"), cfg.lidar.weather);
  f.node("weather");
  cfg.world.seed = cfg.seed;  // the block's own seed, if any, replaces it
  if (f.has("world")) read_world(f.child("world"), cfg.world);
  f.node("world");
  if (cfg.outputs.kitti_tracking && !cfg.lidar_enabled)
    f.child("outputs").fail("kitti_tracking", "needs a sensors.lidar block");
  if (cfg.outputs.mcap && !cfg.lidar_enabled)
    f.child("outputs").fail("mcap", "needs sensors.lidar (a bag of a run is its LiDAR frames)");
  read_evaluation(f, cfg);
  cfg.assertions = read_assertions(f);
  // Checked once read (the detector check used to run on the still empty list), before any
  // frame runs: a typo in a metric must not wait for the end of the run.
  std::vector<std::string> names;
  for (const DetectorSpec& d : cfg.detectors) names.push_back(d.name);
  check_assertion_detectors(cfg.assertions, names);
  check_assertion_metrics(cfg.assertions, eval::metric_schema(cfg.evaluation));
  if (cfg.lidar_enabled && cfg.duration_s * cfg.lidar.rotation_hz < 1.0)
    cfg.warnings.push_back(path + ":" + std::to_string(f.line_of("duration_s")) +
                           ": field 'duration_s': shorter than one LiDAR revolution (" +
                           std::to_string(1.0 / cfg.lidar.rotation_hz) + " s): no frame");
  f.finish();
  check_references(f, cfg);
  return cfg;
}

std::string default_scenario_path() {
  return std::string(LB_SOURCE_DIR) + "/scenarios/monza_serraglio_parabolica.yaml";
}

}  // namespace lb
