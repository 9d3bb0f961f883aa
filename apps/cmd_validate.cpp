// `lidarbench validate SCENARIO|STUDY|SUITE...`: every check a run makes before it starts,
// without running (issue 26). A folder is a suite (as `ci` takes it), a YAML file with a
// top-level `base` a study, any other file a scenario. Exit 0 when all are valid; the first
// error is the usual one line (exit 2); what loads but cannot take effect is a warning.
#include <cstdio>
#include <filesystem>
#include <lb/ci/ci_suite.hpp>
#include <lb/core/error.hpp>
#include <lb/scenarios/scenario_yaml.hpp>
#include <lb/scenarios/yaml_fields.hpp>
#include <lb/sweeps/study.hpp>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"

namespace lb::app {
namespace {

namespace fs = std::filesystem;

// The scenario's warnings on stderr; a one-line summary on stdout.
void validate_scenario(const std::string& file) {
  const ScenarioConfig cfg = load_scenario_file(file);
  for (const std::string& w : cfg.warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  std::printf("%s: valid scenario '%s' (%zu vehicles, %zu detectors, %zu assertions)\n",
              file.c_str(), cfg.name.c_str(), cfg.vehicles.size(), cfg.detectors.size(),
              cfg.assertions.size());
}

void validate_path(const std::string& path) {
  if (fs::is_directory(path)) {
    // The suite's own checks (duplicate names, no scenarios), then each member's warnings.
    const std::vector<CiScenario> members = collect_ci_scenarios({path});
    for (const CiScenario& m : members) validate_scenario(m.file);
    std::printf("%s: valid suite (%zu scenarios)\n", path.c_str(), members.size());
    return;
  }
  if (load_yaml_file(path).get("base")) {
    const Study s = load_study_file(path);  // validates every point's scenario
    std::printf("%s: valid study '%s' (%zu points)\n", path.c_str(), s.name.c_str(),
                s.point_count());
    return;
  }
  validate_scenario(path);
}

}  // namespace

void add_validate_command(CLI::App& root) {
  auto paths = std::make_shared<std::vector<std::string>>();
  CLI::App* cmd = root.add_subcommand(
      "validate", "Check scenarios, studies and suites (folders) without running them");
  cmd->add_option("paths", *paths, "Scenario or study files, or suite folders")->required();
  cmd->callback([paths] {
    for (const std::string& p : *paths) validate_path(p);
  });
}

}  // namespace lb::app
