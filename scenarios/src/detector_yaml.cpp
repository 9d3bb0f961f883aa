#include <filesystem>
#include <lb/detectors/detector.hpp>
#include <lb/detectors/plugin.hpp>
#include <lb/scenarios/detector_yaml.hpp>
#include <stdexcept>

namespace lb {

DetectorSpec read_detector_block(const Fields& block) {
  DetectorSpec d;
  block.req("name", d.name).opt("plugin", d.plugin);
  const YamlNode params = block.node("params");
  if (params && !params.is_map()) block.fail("params", "expected a mapping");
  for (const auto& [key, value] : params.items()) {
    // A complex key (`? [a, b]`) is no parameter name.
    // Its line is the mapping's (a flow map's, or a block map's first key), not `params:`'s.
    if (!key.is_scalar())
      Fields(params, block.file(), block.field("params")).fail("", "keys must be plain names");
    if (!value.is_scalar()) block.fail("params." + key.scalar(), "expected a scalar");
    d.params[key.scalar()] = value.scalar();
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
  // Without building it: the fcnn detector would load its network here and again to run.
  try {
    detector_registry().validate(d.name, d.params);
  } catch (const std::invalid_argument& e) {
    f.fail(field, e.what());
  } catch (const std::exception& e) {
    f.fail(field, std::string("detector '") + d.name + "': " + e.what());
  }
}

}  // namespace lb
