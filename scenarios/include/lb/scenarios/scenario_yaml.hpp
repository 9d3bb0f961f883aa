#pragma once
// The scenario file loader: every field validated, every error one line naming file:line and
// the field (ConfigError, exit 2), nothing written before the whole file has been accepted.
#include <lb/scenarios/scenario.hpp>
#include <string>

namespace lb {

ScenarioConfig load_scenario_file(const std::string& path);

// The default paper scenario (scenarios/monza_serraglio_parabolica.yaml in the source tree).
std::string default_scenario_path();

}  // namespace lb
