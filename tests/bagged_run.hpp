#pragma once
// A one-second run of scenarios/ci/following.yaml with its frames as PCD and its ROS 2 bag
// (run.mcap), geometric without tracking: the run the MCAP export and the bag evaluation tests
// read (mcap_export_test.cpp, offline_eval_objects_test.cpp).
#include <filesystem>
#include <lb/runner/runner.hpp>
#include <lb/scenarios/scenario_yaml.hpp>
#include <string>

namespace lb_test {

inline void run_bagged_following(const std::filesystem::path& out_dir) {
  lb::ScenarioConfig cfg =
      lb::load_scenario_file(std::string(LB_SOURCE_DIR) + "/scenarios/ci/following.yaml");
  cfg.duration_s = 1.0;
  cfg.outputs.frames = lb::FrameFormat::kPcd;
  cfg.outputs.mcap = true;
  cfg.assertions.clear();
  cfg.detectors = {{"geometric", "", {{"tracking", "false"}}}};
  lb::RunOptions opt;
  opt.out_dir = out_dir;
  opt.progress = false;
  lb::run_scenario(cfg, opt);
}

}  // namespace lb_test
