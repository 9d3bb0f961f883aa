// The per-frame evaluation context of a finished simulated run, rebuilt from its files
// (docs/offline_eval.md): lidar_frames.json (frames, times, phase), gt.csv (exact boxes) and
// gnss.csv (RTK epochs -> the target in the ego frame by eq. 1, as GnssStage does in-process).
#include <cmath>
#include <fstream>
#include <lb/core/error.hpp>
#include <lb/eval/ego_frame.hpp>
#include <lb/eval/ground_truth.hpp>
#include <lb/eval/results.hpp>
#include <lb/formats/kitti_classes.hpp>
#include <lb/runner/run_frames.hpp>
#include <map>
#include <sstream>

#include "csv_table.hpp"

namespace lb {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using detail::Csv;
using detail::read_csv;

const json& member(const json& j, const char* key, const std::string& file) {
  if (!j.is_object() || !j.contains(key)) throw ConfigError(file, 0, key, "missing");
  return j[key];
}

template <class T>
T get(const json& j, const char* key, const std::string& file) {
  try {
    return member(j, key, file).get<T>();
  } catch (const json::exception&) {
    throw ConfigError(file, 0, key, "wrong type");
  }
}

// A 4x4 matrix stored row-major as 16 numbers.
Eigen::Matrix4d matrix_of(const json& j, const std::string& file) {
  if (!j.is_array() || j.size() != 16) throw ConfigError(file, 0, "pose", "16 numbers expected");
  Eigen::Matrix4d M;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) {
      const json& v = j[std::size_t(r * 4 + c)];
      if (!v.is_number()) throw ConfigError(file, 0, "pose", "not a number");
      M(r, c) = v.get<double>();
    }
  return M;
}

RunFrames frames_from_index(const fs::path& file) {
  if (!fs::exists(file))
    throw ConfigError(
        file.string(), 0, "",
        "missing: not a simulated run with a LiDAR (or made before lidar_frames.json)");
  const std::string f = file.string();
  const json j = eval::read_json_file(file);
  RunFrames rf;
  rf.ego = get<std::string>(j, "ego", f);
  rf.target = get<std::string>(j, "target", f);
  rf.frames_format = get<std::string>(j, "frames_format", f);
  const json& mount = member(j, "mount", f);
  rf.mount.height_above_ground_m = get<double>(mount, "height_above_ground_m", f);
  const auto T = get<std::vector<double>>(mount, "T_vehicle_sensor", f);
  if (T.size() != 16) throw ConfigError(f, 0, "T_vehicle_sensor", "16 numbers expected");
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c)
      rf.mount.T_vehicle_sensor.matrix()(r, c) = T[std::size_t(r * 4 + c)];
  if (j.contains("evaluation")) {
    const json& e = member(j, "evaluation", f);
    rf.warmup_s = get<double>(e, "warmup_s", f);
    rf.roi_track = get<std::string>(e, "roi", f) == "track";
    rf.roi_margin_m = get<double>(e, "roi_margin_m", f);
    rf.track = get<std::string>(e, "track", f);
  }
  const json& frames = member(j, "frames", f);
  if (!frames.is_array()) throw ConfigError(f, 0, "frames", "not an array");
  for (const json& e : frames) {
    eval::EvalFrame ef;
    ef.frame = get<std::uint64_t>(e, "frame", f);
    ef.t_s = get<double>(e, "t_end_s", f);
    ef.phase = get<std::string>(e, "phase", f);
    if (!rf.frames.empty() && ef.frame <= rf.frames.back().frame)
      throw ConfigError(f, 0, "frames", "frame indices not increasing");
    RunFrames::Sweep sw{get<double>(e, "t_start_s", f), ef.t_s, Pose::Identity()};
    sw.T_world_sensor_end.matrix() = matrix_of(member(e, "T_world_sensor_end", f), f);
    rf.frames.push_back(std::move(ef));
    rf.sweeps.push_back(sw);
  }
  return rf;
}

void add_ground_truth(const fs::path& file, RunFrames& rf) {
  if (!fs::exists(file))
    throw ConfigError(file.string(), 0, "", "missing: run with outputs.gt: true");
  const Csv csv = read_csv(file);
  std::map<std::uint64_t, std::size_t> slot;
  for (std::size_t i = 0; i < rf.frames.size(); ++i) slot[rf.frames[i].frame] = i;
  const std::size_t c_frame = csv.index("frame"), c_id = csv.index("actor_id"),
                    c_name = csv.index("name"), c_cls = csv.index("class"),
                    c_x = csv.index("sensor_x_m"), c_y = csv.index("sensor_y_m"),
                    c_z = csv.index("sensor_z_m"), c_yaw = csv.index("sensor_yaw_rad"),
                    c_l = csv.index("length_m"), c_w = csv.index("width_m"),
                    c_h = csv.index("height_m"), c_n = csv.index("n_points");
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    const auto it = slot.find(csv.count(r, c_frame, "frame", 9007199254740992.0));
    if (it == slot.end())
      throw ConfigError(csv.file, csv.lines[r], "frame", "not a frame of lidar_frames.json");
    eval::GtObject g;
    g.actor_id = static_cast<std::uint32_t>(csv.count(r, c_id, "actor_id"));
    const std::optional<ObjectClass> cls = object_class_from_string(csv.rows[r][c_cls]);
    if (!cls) throw ConfigError(csv.file, csv.lines[r], "class", "unknown class");
    g.cls = *cls;
    g.box_sensor.centre = {csv.num(r, c_x, "sensor_x_m"), csv.num(r, c_y, "sensor_y_m"),
                           csv.num(r, c_z, "sensor_z_m")};
    g.box_sensor.yaw_rad = csv.num(r, c_yaw, "sensor_yaw_rad");
    g.box_sensor.length_m = csv.num(r, c_l, "length_m");
    g.box_sensor.width_m = csv.num(r, c_w, "width_m");
    g.box_sensor.height_m = csv.num(r, c_h, "height_m");
    g.n_points = static_cast<std::size_t>(csv.count(r, c_n, "n_points"));
    g.is_target = csv.rows[r][c_name] == rf.target;
    rf.frames[it->second].gt.push_back(g);
  }
}

void add_rtk(const fs::path& file, RunFrames& rf) {
  if (!fs::exists(file) || rf.ego == rf.target) return;  // the runner had no RTK either
  const Csv csv = read_csv(file);
  const std::size_t c_v = csv.index("vehicle"), c_t = csv.index("epoch_s"),
                    c_e = csv.index("easting_m"), c_n = csv.index("northing_m"),
                    c_h = csv.index("height_m"), c_psi = csv.index("heading_rad");
  std::vector<GnssSample> ego, target;
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    const std::string& v = csv.rows[r][c_v];
    if (v != rf.ego && v != rf.target) continue;
    GnssSample s;
    s.t_s = csv.num(r, c_t, "epoch_s");
    s.position_m = {csv.num(r, c_e, "easting_m"), csv.num(r, c_n, "northing_m")};
    s.up_m = csv.num(r, c_h, "height_m");
    if (!csv.rows[r][c_psi].empty()) s.heading_rad = csv.num(r, c_psi, "heading_rad");
    std::vector<GnssSample>& dst = v == rf.ego ? ego : target;
    if (!dst.empty() && s.t_s < dst.back().t_s)
      throw ConfigError(csv.file, csv.lines[r], "epoch_s", "epochs of " + v + " not in order");
    dst.push_back(s);
  }
  for (eval::EvalFrame& ef : rf.frames) {
    ef.rtk_target_xy = target_in_ego_frame(ego, target, ef.t_s);
    // gnss.csv prints epoch times to 0.1 ms: a frame ending on the first or last epoch
    // (2.9000000000000004 s against "2.9000") falls just outside the list unless its time is
    // rounded the same way.
    if (!ef.rtk_target_xy)
      ef.rtk_target_xy = target_in_ego_frame(ego, target, std::round(ef.t_s * 1e4) / 1e4);
  }
}

// gt_static.csv (the boxes, world frame) and gt_static_frames.csv (per frame the visible ones)
// into each frame's static ground truth in the sensor frame, as the run gave it. A run made
// before them, or with outputs.gt false, has none.
void add_static_gt(const fs::path& run_dir, RunFrames& rf) {
  const fs::path boxes_file = run_dir / "gt_static.csv",
                 frames_file = run_dir / "gt_static_frames.csv";
  if (!fs::exists(boxes_file) || !fs::exists(frames_file)) return;
  const Csv boxes = read_csv(boxes_file);
  std::map<std::uint32_t, std::pair<std::string, Box3>> by_id;
  const std::size_t c_id = boxes.index("object_id"), c_cls = boxes.index("class"),
                    c_x = boxes.index("x_m"), c_y = boxes.index("y_m"), c_z = boxes.index("z_m"),
                    c_l = boxes.index("length_m"), c_w = boxes.index("width_m"),
                    c_h = boxes.index("height_m"), c_yaw = boxes.index("yaw_rad");
  for (std::size_t r = 0; r < boxes.rows.size(); ++r) {
    Box3 b;
    b.centre = {boxes.num(r, c_x, "x_m"), boxes.num(r, c_y, "y_m"), boxes.num(r, c_z, "z_m")};
    b.length_m = boxes.num(r, c_l, "length_m");
    b.width_m = boxes.num(r, c_w, "width_m");
    b.height_m = boxes.num(r, c_h, "height_m");
    b.yaw_rad = boxes.num(r, c_yaw, "yaw_rad");
    by_id[static_cast<std::uint32_t>(boxes.count(r, c_id, "object_id"))] = {boxes.rows[r][c_cls],
                                                                            b};
  }
  std::map<std::uint64_t, std::size_t> slot;
  for (std::size_t i = 0; i < rf.frames.size(); ++i) slot[rf.frames[i].frame] = i;
  const Csv vis = read_csv(frames_file);
  const std::size_t v_frame = vis.index("frame"), v_id = vis.index("object_id"),
                    v_n = vis.index("n_points");
  for (std::size_t r = 0; r < vis.rows.size(); ++r) {
    const auto it = slot.find(vis.count(r, v_frame, "frame", 9007199254740992.0));
    if (it == slot.end())
      throw ConfigError(vis.file, vis.lines[r], "frame", "not a frame of lidar_frames.json");
    const auto id = static_cast<std::uint32_t>(vis.count(r, v_id, "object_id"));
    const auto box = by_id.find(id);
    if (box == by_id.end())
      throw ConfigError(vis.file, vis.lines[r], "object_id", "not an object of gt_static.csv");
    const Pose T_sensor_world = rf.sweeps[it->second].T_world_sensor_end.inverse();
    rf.frames[it->second].static_gt.push_back(
        {id, box->second.first, transform_box(T_sensor_world, box->second.second),
         static_cast<std::size_t>(vis.count(r, v_n, "n_points"))});
  }
}

}  // namespace

RunFrames load_run_frames(const fs::path& run_dir) {
  if (!fs::is_directory(run_dir))
    throw ConfigError(run_dir.string(), 0, "RUN_DIR", "no such folder");
  RunFrames rf = frames_from_index(run_dir / "lidar_frames.json");
  add_ground_truth(run_dir / "gt.csv", rf);
  add_rtk(run_dir / "gnss.csv", rf);
  add_static_gt(run_dir, rf);
  return rf;
}

}  // namespace lb
