#pragma once
// One LiDAR revolution of a scenario at a given time (for `lidarbench lidar frame`): the
// traffic is simulated up to the sweep, then the sweep containing `t_s` is cast.
#include <filesystem>
#include <lb/core/types.hpp>
#include <lb/scenarios/scenario.hpp>

namespace lb {

// `work_dir` receives the SUMO network. Throws ConfigError when t_s is outside the scenario.
LidarFrame capture_lidar_frame(const ScenarioConfig& cfg, double t_s,
                               const std::filesystem::path& work_dir);

}  // namespace lb
