#pragma once
// The detector block, as a scenario's `detectors:` list and `detect --config` write it: one
// reader for both (docs/scenarios.md, docs/replay.md).
#include <lb/scenarios/scenario.hpp>
#include <lb/scenarios/yaml_fields.hpp>
#include <string>

namespace lb {

// {name, plugin (optional), params: {key: scalar}} from the block `block`: model and weights
// paths relative to the file's folder, so a run works from any folder. ConfigError naming the
// file, line and field for a malformed block.
DetectorSpec read_detector_block(const Fields& block);

// Every detector must exist and accept its parameters before anything runs: ConfigError on
// `field` of `f` otherwise (an unknown name lists the built-in ones). A built-in detector is
// checked by its registry validator, not built; a plugin is loaded and built.
void check_detector(const Fields& f, const std::string& field, const DetectorSpec& d);

}  // namespace lb
