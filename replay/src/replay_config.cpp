// The --config YAML of `lidarbench detect` (docs/replay.md).
#include <lb/replay/replay.hpp>
#include <lb/scenarios/detector_yaml.hpp>
#include <lb/scenarios/yaml_fields.hpp>

namespace lb {

void read_replay_config(const std::string& file, ReplayOptions& out) {
  const Fields f(load_yaml_file(file), file);
  out.config_file = file;
  if (f.has("detector")) {
    const Fields block = f.child("detector");
    const DetectorSpec d = read_detector_block(block);
    // detect runs the built-in detectors (a scenario's detectors: list also loads plugins).
    if (!d.plugin.empty()) block.fail("plugin", "detect runs built-in detectors only");
    check_detector(block, "name", d);
    out.detector = d.name;
    out.params = d.params;
  }
  f.opt("sensor", out.sensor);
  double h = 0.0;
  if (f.has("mount_height_m")) {
    f.req("mount_height_m", h);
    f.check_range("mount_height_m", h, 0.0, 10.0);
    out.mount_height_m = h;
  }
  f.finish();
}

}  // namespace lb
