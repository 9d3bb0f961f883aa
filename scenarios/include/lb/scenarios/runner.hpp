#pragma once
// The runner: steps the world and calls every attached stage per tick in a fixed order
// (SUMO step -> world poses -> sensors -> detectors -> evaluation hooks), writing the run
// folder (docs/architecture.md).
#include <filesystem>
#include <functional>
#include <lb/scenarios/scenario.hpp>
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
  // Called after every tick with the simulation time [s] (tests, soak sampling).
  std::function<void(double)> on_tick;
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
};

// Throws RuntimeError (a library, the disk, SUMO) after marking run.json "failed" with the
// cause, when run.json was written; ConfigError for a refused --resume (nothing written).
RunSummary run_scenario(const ScenarioConfig& cfg, const RunOptions& options);

}  // namespace lb
