#pragma once
// One point of a study written as the scenario file `sweep` writes and loaded back, as a test of
// a sweep axis needs it (the study text is read as if it were studies/test.yaml).
#include <unistd.h>

#include <cstddef>
#include <filesystem>
#include <fstream>
#include <lb/scenarios/scenario_yaml.hpp>
#include <lb/sweeps/study.hpp>
#include <string>

namespace lb_test {

inline lb::ScenarioConfig study_point_config(const std::string& study_yaml, std::size_t point) {
  const lb::Study s =
      lb::load_study_text(study_yaml, std::string(LB_SOURCE_DIR) + "/studies/test.yaml");
  const std::filesystem::path file = std::filesystem::temp_directory_path() /
                                     ("lb_study_point_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(file) << lb::study_point_scenario(s, point);
  lb::ScenarioConfig cfg = lb::load_scenario_file(file.string());
  std::filesystem::remove(file);
  return cfg;
}

}  // namespace lb_test
