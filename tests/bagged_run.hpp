#pragma once
// A one-second run of scenarios/ci/following.yaml with its frames as PCD and its ROS 2 bag
// (run.mcap), geometric without tracking: the run the MCAP export and the bag evaluation tests
// read (mcap_export_test.cpp, offline_eval_objects_test.cpp, e2e/workflow_cli_test.cpp).
#include <gtest/gtest.h>
#include <unistd.h>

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

// One folder per process: ctest runs each case as its own process, in parallel.
inline const std::filesystem::path kBagDir =
    std::filesystem::temp_directory_path() / ("lb_bagged_run_" + std::to_string(::getpid()));
inline const std::filesystem::path kBagRun = kBagDir / "run";

// A test suite on the bagged run in kBagRun, made once per process and removed after.
class BaggedRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    std::filesystem::remove_all(kBagDir);
    run_bagged_following(kBagRun);
  }
  static void TearDownTestSuite() { std::filesystem::remove_all(kBagDir); }
};

}  // namespace lb_test
