#include <filesystem>
#include <lb/scenarios/yaml_fields.hpp>

namespace lb {

int yaml_line(const YAML::Node& n) { return n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }

YAML::Node load_yaml_file(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw ConfigError(path, 0, "", "no such file");
  try {
    return YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw ConfigError(path, e.mark.line >= 0 ? e.mark.line + 1 : 0, "",
                      "YAML syntax error: " + e.msg);
  }
}

Fields::Fields(const YAML::Node& node, std::string file, std::string path)
    : node_(node), file_(std::move(file)), path_(std::move(path)) {
  if (!node_.IsMap())
    throw ConfigError(file_, yaml_line(node_), path_.empty() ? "(top level)" : path_,
                      "expected a mapping");
}

bool Fields::has(const std::string& key) const {
  const YAML::Node n = node_[key];
  return n && !n.IsNull();
}

int Fields::line_of(const std::string& key) const {
  for (auto it = node_.begin(); it != node_.end(); ++it)
    if (it->first.IsScalar() && it->first.Scalar() == key) return yaml_line(it->first);
  return yaml_line(node_);
}

void Fields::fail(const std::string& key, const std::string& why) const {
  throw ConfigError(file_, line_of(key), field(key), why);
}

void Fields::check_range(const std::string& key, double v, double lo, double hi) const {
  if (!(v >= lo && v <= hi))
    fail(key, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}

void Fields::check_positive(const std::string& key, double v) const {
  if (!(v > 0.0)) fail(key, "must be positive");
}

Fields Fields::child(const std::string& key) const {
  used_.insert(key);
  const YAML::Node n = node_[key];
  if (!n || n.IsNull()) fail(key, "missing");
  if (!n.IsMap()) fail(key, "expected a mapping");
  return Fields(n, file_, field(key));
}

YAML::Node Fields::node(const std::string& key) const {
  used_.insert(key);
  return node_[key];
}

void Fields::finish() const {
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    // A complex key (`? [a, b]: 1`) is no field name; as<std::string>() would throw
    // YAML::BadConversion past every loader (exit 1; docs/reliability.md).
    if (!it->first.IsScalar())
      throw ConfigError(file_, yaml_line(it->first), path_.empty() ? "(top level)" : path_,
                        "keys must be plain names");
    const std::string key = it->first.as<std::string>();
    if (!used_.count(key))
      throw ConfigError(file_, yaml_line(it->first), field(key), "unknown key");
  }
}

}  // namespace lb
