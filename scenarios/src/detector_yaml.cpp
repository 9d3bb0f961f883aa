#include <filesystem>
#include <lb/detectors/detector.hpp>
#include <lb/detectors/plugin.hpp>
#include <lb/scenarios/detector_yaml.hpp>
#include <stdexcept>

namespace lb {

DetectorSpec read_detector_block(const Fields& block) {
  DetectorSpec d;
  block.req("name", d.name).opt("plugin", d.plugin);
  const YAML::Node params = block.node("params");
  if (params && !params.IsMap()) block.fail("params", "expected a mapping");
  for (auto it = params.begin(); params && it != params.end(); ++it) {
    // A complex key (`? [a, b]`) would escape as YAML::BadConversion (exit 1).
    // Its line is the mapping's (a flow map's, or a block map's first key), not `params:`'s.
    if (!it->first.IsScalar())
      Fields(params, block.file(), block.field("params")).fail("", "keys must be plain names");
    if (!it->second.IsScalar())
      block.fail("params." + it->first.as<std::string>(), "expected a scalar");
    d.params[it->first.as<std::string>()] = it->second.as<std::string>();
  }
  // Model files are named relative to the file, so a run works from any folder (once, after
  // all params: resolving inside the loop re-prefixed a relative path per key).
  for (const char* key : {"model", "weights"}) {
    const auto p = d.params.find(key);
    if (p != d.params.end() && std::filesystem::path(p->second).is_relative())
      p->second = (std::filesystem::path(block.file()).parent_path() / p->second)
                      .lexically_normal()
                      .string();
  }
  block.finish();
  return d;
}

void check_detector(const Fields& f, const std::string& field, const DetectorSpec& d) {
  if (!d.plugin.empty()) {
    try {
      check_detector_plugin(d.plugin);
      load_detector_plugin(d.plugin, d.name, d.params);
    } catch (const std::exception& e) {
      f.fail(field, e.what());
    }
    return;
  }
  if (!detector_registry().has(d.name)) {
    std::string names;
    for (const std::string& n : detector_registry().names())
      names += (names.empty() ? "" : ", ") + n;
    f.fail(field, "unknown detector '" + d.name + "' (built in: " + names + "; or plugin: FILE)");
  }
  try {
    detector_registry().create(d.name, d.params);
  } catch (const std::invalid_argument& e) {
    f.fail(field, e.what());
  } catch (const std::exception& e) {
    f.fail(field, std::string("detector '") + d.name + "': " + e.what());
  }
}

}  // namespace lb
