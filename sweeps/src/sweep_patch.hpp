#pragma once
// Patching a base scenario's YAML at dotted paths (study axes and overrides). Private to
// sweeps/src (the study loader and the sweep runner share it), the one place outside scenarios'
// adapter that handles yaml-cpp trees: lb_sweeps links yaml-cpp privately.
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <lb/sweeps/study.hpp>
#include <string>
#include <utility>
#include <vector>

namespace lb {

// "a.b.c" -> {"a", "b", "c"}; std::invalid_argument for an empty path or segment.
std::vector<std::string> split_scenario_path(const std::string& path);

struct PatchInput {
  YAML::Node base;  // the base scenario, its relative paths already made absolute
  std::vector<std::pair<std::string, YAML::Node>> overrides;  // path -> value
  std::filesystem::path study_dir;  // where the study's own relative paths start
  std::string name;                 // the point scenario's `name` ("" keeps the base's)
  std::string comment;              // a first comment line ("" for none)
};

// Loads the base (ConfigError for a bad file) and parses the overrides.
PatchInput patch_input(const Study& s);

// The base with the overrides, then paths[i] = values[i] (YAML scalars), without the base's
// `assertions` (a what-if point is measured, not judged), paths made absolute.
// std::invalid_argument when a path runs into a scalar or names no list item.
std::string patched_scenario_yaml(const PatchInput& in, const std::vector<std::string>& paths,
                                  const std::vector<std::string>& values);

}  // namespace lb
