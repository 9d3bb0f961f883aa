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
};

RunSummary run_scenario(const ScenarioConfig& cfg, const RunOptions& options);

}  // namespace lb
