#pragma once
// The scenario file loader: every field validated, every error one line naming file:line and
// the field (ConfigError, exit 2), nothing written before the whole file has been accepted.
#include <lb/scenarios/scenario.hpp>
#include <lb/scenarios/yaml_fields.hpp>
#include <string>

namespace lb {

// `log`, when given, receives every field name the loader asked for (the format reference's
// test: docs/scenarios.md lists exactly these).
ScenarioConfig load_scenario_file(const std::string& path, FieldLog* log = nullptr);

// The scenario's track: the one its loader kept, else loaded from `track` (ConfigError when
// there is none).
std::shared_ptr<const Track> scenario_track(const ScenarioConfig& cfg);

// The default paper scenario (scenarios/monza_serraglio_parabolica.yaml in the source tree).
std::string default_scenario_path();

}  // namespace lb
