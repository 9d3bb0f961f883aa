#include <cmath>
#include <lb/core/error.hpp>
#include <lb/runner/lidar_frame.hpp>
#include <lb/scenarios/scenario_yaml.hpp>
#include <lb/sim/sumo_net.hpp>

#include "lidar_stage.hpp"
#include "pose_history.hpp"

namespace lb {

LidarFrame capture_lidar_frame(const ScenarioConfig& cfg, double t_s,
                               const std::filesystem::path& work_dir) {
  if (!(t_s >= 0.0 && t_s <= cfg.duration_s))
    throw ConfigError(cfg.file, 0, "--time", "outside the scenario's [0, duration_s]");
  const std::shared_ptr<const Track> loaded = scenario_track(cfg);
  const Track& track = *loaded;
  const SumoNet net = build_sumo_net(track, (work_dir / "sumo").string());
  Traffic traffic(track, {net.net_file, net.edge_ids, net.edge_start_s_m}, cfg.traffic,
                  cfg.vehicles);
  ScenarioConfig quiet = cfg;
  quiet.outputs.frames = FrameFormat::kNone;
  LidarStage lidar(quiet, track, work_dir);
  PoseHistory history;
  history.push(traffic.time_s(), traffic.states());
  // Simulate until the sweep containing t has ended, then keep the first frame at or after t.
  const double T = lidar.period_s();
  const double sweep_end = (std::floor(t_s / T) + 1.0) * T;
  while (traffic.time_s() + 1e-9 < sweep_end) {
    traffic.step();
    history.push(traffic.time_s(), traffic.states());
    for (LidarFrame& f : lidar.poll(traffic.time_s(), history))
      if (f.t_end_s + 1e-9 >= sweep_end) return std::move(f);
  }
  throw RuntimeError("no LiDAR sweep ends at t = " + std::to_string(t_s) + " s");
}

}  // namespace lb
