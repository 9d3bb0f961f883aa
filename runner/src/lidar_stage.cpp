#include "lidar_stage.hpp"

#include <cmath>
#include <cstdio>
#include <lb/core/atomic_file.hpp>
#include <lb/core/error.hpp>
#include <lb/core/pose.hpp>
#include <lb/formats/cloud_io.hpp>
#include <lb/scenarios/phases.hpp>
#include <lb/sim/vehicle_mesh.hpp>
#include <lb/sim/world.hpp>

namespace lb {

LidarStage::LidarStage(const ScenarioConfig& cfg, const Track& track,
                       const std::filesystem::path& run_dir)
    : cfg_(cfg),
      track_(track),
      run_dir_(run_dir),
      device_(std::make_shared<RayDevice>()),
      scanner_(cfg.lidar) {
  // 1. The static world, committed once.
  const WorldConfig& world = cfg.world;
  World w = build_world(track, world);
  RaySceneOptions scene_options;
  scene_options.fence_pass_probability = world.catch_fences.pass_probability;
  scene_options.fence_seed = world.seed;
  scene_ = std::make_unique<RayScene>(device_, w.mesh, scene_options);
  scene_->set_world_objects(w.triangle_objects());  // LidarPoint::object_id of each return
  static_objects_ = std::move(w.objects);
  // 2. Every vehicle but the ego as an instance (the roof sensor does not see its own car).
  for (size_t i = 0; i < cfg.vehicles.size(); ++i) {
    const VehicleType& t = cfg.vehicles[i].type;
    if (cfg.vehicles[i].name == cfg.target) target_index_ = i;
    if (cfg.vehicles[i].name == cfg.ego) {
      ego_index_ = i;
      continue;
    }
    scene_->add_actor(static_cast<std::uint32_t>(i + 1),
                      make_vehicle_mesh(t.name, {t.length_m, t.width_m, t.height_m}));
  }
  scene_->commit();
  // The drivable area goes with each frame only when a detector filters by it.
  for (const DetectorSpec& d : cfg.detectors) {
    const auto roi = d.params.find("roi");
    if (roi != d.params.end() && roi->second == "track" && !drivable_)
      drivable_.emplace(track, world.kerb_width_m, cfg.roi.margin_m);
  }
  // 3. Frame outputs.
  if (cfg.outputs.frames != FrameFormat::kNone) {
    frames_dir_ = run_dir / "frames";
    std::filesystem::create_directories(frames_dir_);
  }
  if (cfg.outputs.frames == FrameFormat::kPcap)
    pcap_ = std::make_unique<Vlp16PcapWriter>(frames_dir_ / "capture.pcap", cfg.lidar);
  if (cfg.outputs.kitti_tracking) {
    std::vector<SceneActor> actors;
    for (size_t i = 0; i < cfg.vehicles.size(); ++i) {
      SceneActor a;
      a.kind = cfg.vehicles[i].type.name;
      a.state.actor_id = static_cast<std::uint32_t>(i + 1);
      actors.push_back(a);
    }
    tracking_ = std::make_unique<KittiTrackingWriter>(run_dir / "kitti_tracking", cfg.lidar.mount,
                                                      std::move(actors),
                                                      static_cast<std::uint32_t>(ego_index_ + 1));
  }
  // 4. lidar_frames.json: the document up to its "frames" array now, the entries as they come,
  // the rest at the end: the same bytes as dumping the whole document once.
  const std::string doc = index_document();
  const std::string key = "\"frames\":[],\"frames_format\"";
  const size_t at = doc.find(key);
  if (at == std::string::npos) throw RuntimeError("lidar_frames.json: unexpected layout");
  const size_t open = at + std::string("\"frames\":[").size();
  index_ = std::make_unique<AtomicOfstream>(run_dir / "lidar_frames.json");
  index_->stream() << doc.substr(0, open);
  index_tail_ = doc.substr(open);
}

std::vector<LidarFrame> LidarStage::poll(double t_now_s, const PoseHistory& history) {
  const double T = scanner_.sweep_period_s();
  // Sweeps tile the time axis from t = 0 (k/f .. (k+1)/f); the first one starts once the
  // history covers its start.
  if (next_sweep_ < 0) next_sweep_ = static_cast<long>(std::ceil(history.earliest_s() / T - 1e-9));
  std::vector<LidarFrame> out;
  while ((next_sweep_ + 1) * T <= t_now_s + 1e-9) {
    out.push_back(cast(next_sweep_ * T, history));
    write(out.back());
    if (tracking_) tracking_->add(out.back(), history.at(out.back().t_end_s), *scene_);
    index(out.back(), history);
    point_stats_.add(out.back());
    ++next_sweep_;
  }
  return out;
}

LidarFrame LidarStage::cast(double t0_s, const PoseHistory& history) {
  const double t1_s = t0_s + scanner_.sweep_period_s();
  const std::vector<ActorState> s0 = history.at(t0_s), s1 = history.at(t1_s);
  // Every vehicle moves during the sweep: its instance has the poses at the sweep's ends.
  for (size_t i = 0; i < s0.size(); ++i)
    if (i != ego_index_)
      scene_->set_actor_motion(s0[i].actor_id, s0[i].T_world_vehicle, s1[i].T_world_vehicle);
  scene_->commit();
  const Pose& T_vs = cfg_.lidar.mount.T_vehicle_sensor;
  // On a wet road with spray every vehicle, the ego too, drags its spray volume along.
  std::vector<SprayEmitter> spray;
  const Weather& w = cfg_.lidar.weather;
  if (w.wet_road && w.spray.enabled)
    for (size_t i = 0; i < s0.size() && i < cfg_.vehicles.size(); ++i) {
      const VehicleType& t = cfg_.vehicles[i].type;
      spray.push_back({s0[i].T_world_vehicle, s1[i].T_world_vehicle, t.length_m, t.width_m,
                       t.height_m, 0.5 * (s0[i].speed_mps + s1[i].speed_mps)});
    }
  LidarFrame frame = scanner_.scan(*scene_, s0[ego_index_].T_world_vehicle * T_vs,
                                   s1[ego_index_].T_world_vehicle * T_vs, t0_s, frames_++, spray);
  // The "map" for detectors with `roi: track`: reaching past the corners of a 70 m grid.
  constexpr double kReach_m = 110.0;
  if (drivable_)
    frame.drivable_area = drivable_->polygon_sensor(frame.T_world_sensor_end, kReach_m);
  return frame;
}

void LidarStage::write(const LidarFrame& frame) {
  char name[32];
  switch (cfg_.outputs.frames) {
    case FrameFormat::kPcd:
      std::snprintf(name, sizeof name, "%06llu.pcd", static_cast<unsigned long long>(frame.index));
      write_pcd(frame, frames_dir_ / name);
      break;
    case FrameFormat::kBin:
      std::snprintf(name, sizeof name, "%06llu.bin", static_cast<unsigned long long>(frame.index));
      write_kitti_bin(frame, frames_dir_ / name);
      break;
    case FrameFormat::kPcap:
      pcap_->write_frame(frame);
      break;
    case FrameFormat::kNone:
      break;
  }
}

namespace {

const char* format_name(FrameFormat f) {
  switch (f) {
    case FrameFormat::kPcd:
      return "pcd";
    case FrameFormat::kBin:
      return "bin";
    case FrameFormat::kPcap:
      return "pcap";
    default:
      return "none";
  }
}

// A pose as its 4x4 matrix, row-major.
nlohmann::json matrix_json(const Pose& T) {
  nlohmann::json j = nlohmann::json::array();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) j.push_back(T.matrix()(r, c));
  return j;
}

}  // namespace

void LidarStage::index(const LidarFrame& frame, const PoseHistory& history) {
  // The phase as the runner classifies it for the evaluation: exact states at the sweep end
  // (the history already brackets t_end_s, so later ticks do not change the interpolation).
  std::string phase = "none";
  if (ego_index_ != target_index_) {
    const std::vector<ActorState> a = history.at(frame.t_end_s);
    phase = to_string(classify_phase(track_, a[ego_index_], a[target_index_]));
  }
  const nlohmann::json entry = {
      {"frame", frame.index},     {"t_start_s", frame.t_start_s},
      {"t_end_s", frame.t_end_s}, {"n_points", frame.points.size()},
      {"phase", phase},           {"T_world_sensor_end", matrix_json(frame.T_world_sensor_end)}};
  index_->stream() << (frame.index > 0 ? "," : "") << entry.dump();
}

std::string LidarStage::index_document() const {
  const SensorMount& m = cfg_.lidar.mount;
  const nlohmann::json doc = {
      {"ego", cfg_.ego},
      {"target", cfg_.target},
      {"sweep_period_s", scanner_.sweep_period_s()},
      {"frames_format", format_name(cfg_.outputs.frames)},
      {"mount",
       {{"height_above_ground_m", m.height_above_ground_m},
        {"T_vehicle_sensor", matrix_json(m.T_vehicle_sensor)}}},
      {"frames", nlohmann::json::array()},
      // How the run scored (the offline evaluation scores the same).
      {"evaluation",
       {{"warmup_s", cfg_.evaluation.warmup_s},
        {"roi", cfg_.roi.kind == RoiConfig::Kind::kTrack ? "track" : "none"},
        {"roi_margin_m", cfg_.roi.margin_m},
        {"track", cfg_.track}}}};
  return doc.dump();
}

void LidarStage::finish() {
  if (pcap_) pcap_->close();
  if (tracking_) tracking_->commit();
  index_->stream() << index_tail_ << "\n";
  index_->commit();
  eval::write_point_stats(run_dir_ / eval::kPointStatsJson, point_stats_);
}

}  // namespace lb
