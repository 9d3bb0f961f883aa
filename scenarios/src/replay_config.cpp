// The --config YAML of `lidarbench detect` (docs/replay.md).
#include <lb/scenarios/replay.hpp>
#include <lb/scenarios/yaml_fields.hpp>

namespace lb {

void read_replay_config(const std::string& file, ReplayOptions& out) {
  const YAML::Node root = load_yaml_file(file);
  const Fields f(root, file);
  out.config_file = file;
  if (f.has("detector")) {
    const Fields d = f.child("detector");
    d.req("name", out.detector);
    if (!detector_registry().has(out.detector)) d.fail("name", "unknown detector");
    if (d.has("params")) {
      const YAML::Node p = d.node("params");
      if (!p.IsMap()) d.fail("params", "must be a map of key: value");
      const Fields pf(p, file, d.field("params"));
      for (const auto& kv : p) {
        // A complex key ({a: 1}: x) has no string form: a config error, not a YAML exception.
        if (!kv.first.IsScalar()) pf.fail("", "keys must be plain names");
        const std::string key = kv.first.Scalar();
        if (!kv.second.IsScalar()) pf.fail(key, "must be a scalar");
        out.params[key] = kv.second.Scalar();
      }
    }
    d.finish();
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
