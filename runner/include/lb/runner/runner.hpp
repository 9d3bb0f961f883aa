#pragma once
// The runner: steps the world and calls every attached stage per tick in a fixed order
// (SUMO step -> world poses -> sensors -> detectors -> evaluation hooks), writing the run
// folder (docs/architecture.md).
#include <filesystem>
#include <functional>
#include <lb/scenarios/scenario.hpp>
#include <map>
#include <string>

namespace lb {

struct RunOptions {
  std::filesystem::path out_dir;  // default: out/<scenario name>/
  bool progress = true;           // a progress line on a terminal (never in CI)
  // Polled every tick: true stops the run cleanly (SIGINT/SIGTERM); what is complete is kept
  // and run.json stays "incomplete" with "interrupted": true.
  std::function<bool()> should_stop;
  // Threads of every pool the run uses (OpenCV's, for the FCNN); 0 = the libraries' defaults.
  // Embree scenes are single-threaded by design. Outputs do not depend on it.
  int threads = 0;
  // Continue the stopped run in out_dir (docs/reliability.md): traffic and GNSS are
  // re-simulated from t = 0; the checkpointed frames are not detected again (stateful
  // detectors are replayed on them). ConfigError unless out_dir holds an incomplete run of
  // the same scenario.
  bool resume = false;
  std::size_t checkpoint_frames = 20;  // frames per checkpoint chunk [count]; 0 = none
  // Each detector on a thread of its own: a frame's detectors side by side, and beside the
  // next ticks' traffic, LiDAR and the previous frame's evaluation; false: one after the other
  // on the calling thread. Outputs do not depend on it (docs/performance.md).
  bool parallel_detectors = true;
  // Called after every tick with the simulation time [s] (tests, soak sampling).
  std::function<void(double)> on_tick;
};

// Where a run's wall time went [s] (run.json "stage_wall_s", `lidarbench bench`'s split; a
// wall-clock figure, so it is not part of the deterministic outputs).
struct RunStageWall {
  double setup_s = 0.0;                       // track, SUMO network, world scene, detectors
  double traffic_s = 0.0;                     // SUMO steps, trajectories, phases, pose history
  double lidar_s = 0.0;                       // the LiDAR sweeps (ray casting, frame files)
  double gnss_s = 0.0;                        // the RTK receivers
  std::map<std::string, double> detectors_s;  // each detector's detect() calls (side by side
                                              // with parallel_detectors: they overlap)
  double detection_s = 0.0;   // the run's thread in the detectors (serial) or waiting for them
  double evaluation_s = 0.0;  // ground truth, association, metrics per frame
  double writing_s = 0.0;     // results, report and bag after the last tick
};

struct RunSummary {
  std::filesystem::path out_dir;
  double sim_time_s = 0.0;
  int ticks = 0;
  int lidar_frames = 0;
  int order_swaps = 0;    // ego/target order changes along the track
  size_t collisions = 0;  // SUMO-reported collisions
  double wall_s = 0.0;
  bool interrupted = false;
  int resumed_frames = 0;  // frames whose detections came from the checkpoint
  RunStageWall stage_wall;
};

// Throws RuntimeError (a library, the disk, SUMO) after marking run.json "failed" with the
// cause, when run.json was written; ConfigError for a refused --resume (nothing written).
RunSummary run_scenario(const ScenarioConfig& cfg, const RunOptions& options);

}  // namespace lb
