#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <fstream>
#include <lb/core/atomic_file.hpp>
#include <lb/core/error.hpp>
#include <lb/core/pose.hpp>
#include <lb/core/progress.hpp>
#include <lb/core/read_file.hpp>
#include <lb/detectors/fcnn_model.hpp>
#include <lb/runner/mcap_export.hpp>
#include <lb/runner/run_folder.hpp>
#include <lb/runner/runner.hpp>
#include <lb/scenarios/phases.hpp>
#include <lb/scenarios/scenario_yaml.hpp>
#include <lb/sim/sumo_net.hpp>
#include <lb/sim/traffic.hpp>
#include <memory>
#include <sstream>

#include "checkpoint.hpp"
#include "detection_stage.hpp"
#include "gnss_stage.hpp"
#include "lidar_stage.hpp"
#include "pose_history.hpp"

namespace lb {
namespace {

constexpr double kSwapHysteresis_m = 1.0;  // a gap sign must hold beyond this to count [m]

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Runs f() and adds its wall time to `acc_s` [s].
template <class F>
void timed(double& acc_s, F&& f) {
  const Clock::time_point t0 = Clock::now();
  f();
  acc_s += seconds_since(t0);
}

std::string scenario_text(const ScenarioConfig& cfg) {
  return read_file_if_present(cfg.file).value_or("");
}

// The scenario's identity for --resume: its file and what the loader resolved into it.
std::string run_hash(const ScenarioConfig& cfg) {
  return scenario_hash(cfg.name + "\n" + std::to_string(cfg.seed) + "\n" + scenario_text(cfg));
}

// Marks an existing run.json failed; a second failure (the disk) leaves it as it was.
void mark_failed(const std::filesystem::path& dir, const std::string& why) {
  try {
    nlohmann::json info = read_run_info(dir);
    if (!info.is_object()) return;
    info["status"] = "failed";
    info["error"] = why;
    write_file_atomic(dir / "run.json", info.dump(2) + "\n");
  } catch (const std::exception&) {
  }
}

// Fixed-precision CSV rows, so the same run gives byte-identical files.
class CsvFile {
 public:
  CsvFile(const std::filesystem::path& path, const char* header) : out_(path) {
    out_.stream() << header << '\n';
  }
  template <class... A>
  void row(const char* fmt, A... args) {
    char buf[512];
    const int n = std::snprintf(buf, sizeof buf, fmt, args...);
    out_.stream().write(buf, n);
  }
  void commit() { out_.commit(); }

 private:
  AtomicOfstream out_;
};

class Run {
 public:
  Run(const ScenarioConfig& cfg, const RunOptions& opt, const std::string& hash,
      RestoredCheckpoint restored)
      : cfg_(cfg),
        should_stop_(opt.should_stop),
        on_tick_(opt.on_tick),
        track_ptr_(scenario_track(cfg)),
        track_(*track_ptr_),
        folder_(opt.out_dir, {{"scenario", cfg.name},
                              {"seed", cfg.seed},
                              {"version", "0.1.0"},
                              {"scenario_hash", hash},
                              {"threads", opt.threads},
                              {"parallel_detectors", opt.parallel_detectors},
                              {"resumed", opt.resume}}),
        trajectories_(folder_.path("trajectories.csv"),
                      "t_s,vehicle,x_m,y_m,z_m,yaw_rad,speed_mps,lane,s_m"),
        phases_(folder_.path("phases.csv"), "t_s,phase"),
        progress_(cfg.name, cfg.duration_s, "sim s", opt.progress),
        progress_on_(opt.progress) {
    const SumoNet net = build_sumo_net(track_, (opt.out_dir / "sumo").string());
    traffic_ = std::make_unique<Traffic>(track_,
                                         NetworkRef{net.net_file, net.edge_ids, net.edge_start_s_m},
                                         cfg.traffic, cfg.vehicles);
    for (size_t i = 0; i < cfg.vehicles.size(); ++i) {
      if (cfg.vehicles[i].name == cfg.ego) ego_ = i;
      if (cfg.vehicles[i].name == cfg.target) target_ = i;
    }
    if (cfg.gnss_enabled && cfg.outputs.gnss)
      gnss_ = std::make_unique<GnssStage>(cfg, track_.description().origin, folder_.dir());
    for (const GnssConfig& g : cfg.gnss)
      rtk_lag_s_ = std::max(rtk_lag_s_, g.latency_s + 2.0 / g.rate_hz);
    if (cfg.lidar_enabled) {
      lidar_ = std::make_unique<LidarStage>(cfg, track_, folder_.dir());
      detection_ = std::make_unique<DetectionStage>(cfg, track_, folder_.dir(), std::move(restored),
                                                    opt.checkpoint_frames, opt.parallel_detectors);
      detection_->set_static_objects(lidar_->static_objects());
    }
  }

  // `setup_s`: the wall time of building the run (track, SUMO network, world, detectors) [s].
  RunSummary run(double setup_s) {
    const Clock::time_point wall0 = Clock::now();
    record();  // the state after insertion
    history_.push(traffic_->time_s(), traffic_->states());
    if (gnss_) gnss_->update(traffic_->time_s(), traffic_->states());
    bool interrupted = false;
    while (traffic_->time_s() + 1e-9 < cfg_.duration_s) {
      if (should_stop_ && should_stop_()) {
        interrupted = true;
        break;
      }
      tick();
      if (on_tick_) on_tick_(traffic_->time_s());
      progress_.update(traffic_->time_s());
    }
    while (!pending_.empty()) evaluate_next();
    if (detection_) timed(detect_and_evaluate_s_, [&] { detection_->drain(); });
    const Clock::time_point writing0 = Clock::now();
    if (detection_) detection_->flush_checkpoint();
    progress_.finish();
    trajectories_.commit();
    phases_.commit();
    if (gnss_) gnss_->commit();
    if (lidar_) lidar_->finish();
    if (detection_) detection_->finish(config_text());
    // The bag last: it reads the frames, gt.csv, detections and per_frame.csv just committed.
    if (cfg_.outputs.mcap && lidar_ && !interrupted)
      export_mcap(
          {folder_.dir(), folder_.path("run.mcap"), 1 << 20, McapCompression::kZstd, progress_on_});
    RunSummary s;
    s.out_dir = folder_.dir();
    s.sim_time_s = traffic_->time_s();
    s.ticks = ticks_;
    s.order_swaps = order_swaps_;
    s.collisions = traffic_->collisions().size();
    s.lidar_frames = frames_;
    s.interrupted = interrupted;
    s.resumed_frames = detection_ ? static_cast<int>(detection_->restored_frames()) : 0;
    s.wall_s = seconds_since(wall0);
    s.stage_wall = stage_wall(setup_s, seconds_since(writing0));
    folder_.update_info({{"sim_time_s", s.sim_time_s},
                         {"ticks", s.ticks},
                         {"order_swaps", s.order_swaps},
                         {"collisions", s.collisions},
                         {"lidar_frames", s.lidar_frames},
                         {"failed_detector_frames", detection_ ? detection_->failed_frames() : 0},
                         {"wall_s", s.wall_s},
                         {"stage_wall_s", stage_wall_json(s.stage_wall)},
                         {"fcnn_precision", detection_ ? detection_->fcnn_precisions()
                                                       : std::map<std::string, std::string>{}},
                         {"interrupted", interrupted},
                         {"resumed_frames", s.resumed_frames}});
    if (!interrupted) {
      clear_checkpoint(folder_.dir());  // a complete run needs none
      folder_.mark_complete();
    }
    return s;
  }

 private:
  void tick() {
    timed(wall_.traffic_s, [&] {
      // 1. SUMO step: every actor's exact state at the new time.
      traffic_->step();
      ++ticks_;
      record();
      // 2. World poses: the history the sensors interpolate from.
      history_.push(traffic_->time_s(), traffic_->states());
    });
    // 3. Sensors: GNSS every tick; LiDAR sweeps whose end has been simulated.
    if (gnss_) timed(wall_.gnss_s, [&] { gnss_->update(traffic_->time_s(), traffic_->states()); });
    if (!lidar_) return;
    timed(wall_.lidar_s, [&] {
      for (LidarFrame& frame : lidar_->poll(traffic_->time_s(), history_))
        pending_.push_back(std::move(frame));
    });
    // 4-5. Detectors and evaluation, once the RTK epochs around the frame's end have arrived.
    while (!pending_.empty() && pending_.front().t_end_s + rtk_lag_s_ <= traffic_->time_s() + 1e-9)
      evaluate_next();
  }

  void evaluate_next() {
    timed(detect_and_evaluate_s_, [&] { detect_and_evaluate(); });
  }

  void detect_and_evaluate() {
    LidarFrame& frame = pending_.front();
    const std::vector<ActorState> actors = history_.at(frame.t_end_s);
    const std::string phase =
        ego_ == target_ ? "none" : to_string(classify_phase(track_, actors[ego_], actors[target_]));
    std::optional<Eigen::Vector2d> rtk;
    if (gnss_) rtk = gnss_->target_in_ego(frame.t_end_s);
    detection_->process(std::move(frame), actors, phase, rtk);
    ++frames_;
    pending_.pop_front();
  }

  std::string config_text() const { return scenario_text(cfg_); }

  // The split of the run's wall time; evaluation is the detection stage less the time this
  // thread spent in (serial) or waiting for (parallel) the detectors.
  RunStageWall stage_wall(double setup_s, double writing_s) const {
    RunStageWall w = wall_;
    w.setup_s = setup_s;
    w.writing_s = writing_s;
    w.evaluation_s = detect_and_evaluate_s_;
    if (detection_) {
      w.detectors_s = detection_->detector_wall_s();
      w.detection_s = detection_->detection_wall_s();
      w.evaluation_s -= w.detection_s;
    }
    return w;
  }

  static nlohmann::json stage_wall_json(const RunStageWall& w) {
    return {{"setup", w.setup_s},           {"traffic", w.traffic_s},
            {"lidar", w.lidar_s},           {"gnss", w.gnss_s},
            {"detectors", w.detectors_s},   {"detection", w.detection_s},
            {"evaluation", w.evaluation_s}, {"writing", w.writing_s}};
  }

  void record() {
    const double t = traffic_->time_s();
    for (const ActorState& a : traffic_->states()) {
      const Eigen::Vector3d p = a.T_world_vehicle.translation();
      trajectories_.row("%.3f,%s,%.4f,%.4f,%.4f,%.6f,%.4f,%d,%.3f\n", t, a.name.c_str(), p.x(),
                        p.y(), p.z(), yaw_of(a.T_world_vehicle), a.speed_mps, a.lane, a.s_m);
    }
    if (ego_ == target_) return;
    const ActorState& ego = traffic_->states()[ego_];
    const ActorState& target = traffic_->states()[target_];
    phases_.row("%.3f,%s\n", t, to_string(classify_phase(track_, ego, target)));
    // Counted as the run goes (a long soak must not keep every tick's gap).
    const double gap_m = along_track_gap_m(track_, ego, target);
    order_swaps_ += count_order_swaps({last_gap_m_, gap_m}, kSwapHysteresis_m);
    if (std::abs(gap_m) >= kSwapHysteresis_m) last_gap_m_ = gap_m;
  }

  const ScenarioConfig& cfg_;
  std::function<bool()> should_stop_;
  std::function<void(double)> on_tick_;
  std::shared_ptr<const Track> track_ptr_;  // loaded once, by the scenario's loader
  const Track& track_;
  RunFolder folder_;
  CsvFile trajectories_;
  CsvFile phases_;
  Progress progress_;
  bool progress_on_;  // progress lines allowed (the bag's export has its own)
  std::unique_ptr<Traffic> traffic_;
  PoseHistory history_;
  std::unique_ptr<GnssStage> gnss_;
  std::unique_ptr<LidarStage> lidar_;
  std::unique_ptr<DetectionStage> detection_;
  int frames_ = 0;
  std::deque<LidarFrame> pending_;  // cast, waiting for the RTK epochs after their end
  double rtk_lag_s_ = 0.0;
  size_t ego_ = 0, target_ = 0;
  int ticks_ = 0;
  double last_gap_m_ = 0.0;  // the last gap beyond the hysteresis (0: none yet)
  int order_swaps_ = 0;
  RunStageWall wall_;                   // traffic, LiDAR and GNSS as the ticks go
  double detect_and_evaluate_s_ = 0.0;  // the detection stage, detectors included [s]
};

}  // namespace

RunSummary run_scenario(const ScenarioConfig& cfg, const RunOptions& options) {
  RunOptions opt = options;
  if (opt.out_dir.empty()) opt.out_dir = std::filesystem::path("out") / cfg.name;
  const std::string hash = run_hash(cfg);
  RestoredCheckpoint restored;
  if (opt.resume) {
    check_resumable(opt.out_dir, hash);  // refuses before anything is written
    restored = read_checkpoint(opt.out_dir);
  } else {
    clear_checkpoint(opt.out_dir);  // a fresh run never mixes with an earlier attempt's
  }
  remove_stale_temporaries(opt.out_dir);  // what a killed or crashed attempt left open
  if (opt.threads > 0) set_fcnn_threads(opt.threads);
  try {
    const Clock::time_point setup0 = Clock::now();
    Run run(cfg, opt, hash, std::move(restored));
    return run.run(seconds_since(setup0));
  } catch (const ConfigError&) {
    throw;
  } catch (const InterruptedError&) {
    throw;  // run.json stays "incomplete": a stopped run, not a failed one
  } catch (const std::exception& e) {
    // run.json says why; a folder this run did not get to write into is left alone.
    mark_failed(opt.out_dir, e.what());
    throw RuntimeError(e.what());
  }
}

}  // namespace lb
