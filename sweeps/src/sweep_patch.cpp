// Dotted-path patches on a scenario's YAML tree. yaml-cpp nodes are references: `reset` moves
// a cursor, assignment would overwrite the node it points at; reads go through const nodes so
// that a lookup never adds a key.
#include <lb/core/read_file.hpp>
#include <lb/scenarios/yaml_fields.hpp>
#include <stdexcept>

#include "sweep_patch.hpp"

namespace lb {
namespace fs = std::filesystem;
namespace {

bool path_like(const std::string& s) {
  const fs::path p(s);
  return s.find('/') != std::string::npos || p.extension() == ".yaml" || p.extension() == ".yml";
}

// A relative path made absolute from `dir`; where only the working folder has it (a path
// written for the loader, which reads it from there), from the working folder.
std::string absolute_from(const std::string& s, const fs::path& dir) {
  const fs::path p(s);
  if (s.empty() || p.is_absolute()) return s;
  const fs::path from_dir = (dir / p).lexically_normal();
  std::error_code ec;
  if (!fs::exists(from_dir, ec) && fs::exists(p, ec)) return fs::absolute(p).lexically_normal();
  return from_dir.string();
}

void resolve_key(YAML::Node map, const char* key, const fs::path& dir, bool names_allowed) {
  const YAML::Node& c = map;
  if (!map.IsMap() || !c[key] || !c[key].IsScalar()) return;
  const std::string v = c[key].Scalar();
  if (names_allowed && !path_like(v)) return;  // a name (track "monza", lidar "vlp16")
  map[key] = absolute_from(v, dir);
}

// Every field the scenario loader reads as a file: track, sensors.lidar.model, and each
// detector's plugin, params.model and params.weights.
void resolve_paths(YAML::Node doc, const fs::path& dir) {
  const YAML::Node& c = doc;
  if (!doc.IsMap()) return;
  resolve_key(doc, "track", dir, true);
  if (c["sensors"].IsMap() && c["sensors"]["lidar"].IsMap())
    resolve_key(doc["sensors"]["lidar"], "model", dir, true);
  if (!c["detectors"].IsSequence()) return;
  for (std::size_t i = 0; i < c["detectors"].size(); ++i) {
    YAML::Node d = doc["detectors"][i];
    if (!d.IsMap()) continue;
    resolve_key(d, "plugin", dir, false);
    const YAML::Node& dc = d;
    if (!dc["params"].IsMap()) continue;
    for (const char* key : {"model", "weights"}) resolve_key(d["params"], key, dir, false);
  }
}

// The item of a list named `name` (a scalar item equal to it becomes {name: NAME}).
YAML::Node list_item(YAML::Node list, const std::string& name, const std::string& where) {
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node item = list[i];
    if (item.IsScalar() && item.Scalar() == name) {
      YAML::Node m(YAML::NodeType::Map);
      m["name"] = name;
      list[i] = m;
      return list[i];
    }
    const YAML::Node& ci = item;
    if (item.IsMap() && ci["name"].IsScalar() && ci["name"].Scalar() == name) return list[i];
  }
  throw std::invalid_argument("no item named '" + name + "' in the base's '" + where + "'");
}

void set_path(YAML::Node root, const std::string& path, const YAML::Node& value) {
  const std::vector<std::string> segs = split_scenario_path(path);
  YAML::Node cur;
  cur.reset(root);
  std::string where;
  for (std::size_t i = 0; i + 1 < segs.size(); ++i) {
    where += (i ? "." : "") + segs[i];
    const YAML::Node& cc = cur;
    YAML::Node next;
    if (cur.IsSequence()) {
      next.reset(list_item(cur, segs[i], where.substr(0, where.rfind('.'))));
    } else if (cur.IsMap() || cur.IsNull()) {
      if (!cc[segs[i]] || cc[segs[i]].IsNull()) cur[segs[i]] = YAML::Node(YAML::NodeType::Map);
      next.reset(cur[segs[i]]);
    } else {
      throw std::invalid_argument("'" + where.substr(0, where.rfind('.')) +
                                  "' is a value, not a mapping");
    }
    cur.reset(next);
  }
  if (cur.IsSequence())
    throw std::invalid_argument("'" + where + "' is a list: name an item (" + where + ".NAME." +
                                segs.back() + ")");
  if (!cur.IsMap() && !cur.IsNull())
    throw std::invalid_argument("'" + where + "' is a value, not a mapping");
  cur[segs.back()] = value;
}

}  // namespace

std::vector<std::string> split_scenario_path(const std::string& path) {
  std::vector<std::string> segs;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = path.find('.', start);
    segs.push_back(path.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (segs.back().empty()) throw std::invalid_argument("'" + path + "' is not a dotted path");
    if (dot == std::string::npos) return segs;
    start = dot + 1;
  }
}

PatchInput patch_input(const Study& s) {
  PatchInput in;
  // The loaders' checks and messages (size, UTF-8, syntax), then a tree of sweeps' own to patch
  // (the adapter's nodes are read-only).
  if (!load_yaml_file(s.base).is_map())
    throw ConfigError(s.base, 1, "(top level)", "expected a mapping");
  in.base = YAML::Load(read_file(s.base));
  resolve_paths(in.base, fs::path(s.base).parent_path());
  in.study_dir = fs::absolute(fs::path(s.file)).parent_path();
  for (const StudyOverride& o : s.overrides) in.overrides.emplace_back(o.path, YAML::Load(o.yaml));
  return in;
}

std::string patched_scenario_yaml(const PatchInput& in, const std::vector<std::string>& paths,
                                  const std::vector<std::string>& values) {
  YAML::Node doc = YAML::Clone(in.base);
  doc.remove("assertions");
  for (const auto& [path, value] : in.overrides) set_path(doc, path, YAML::Clone(value));
  for (std::size_t i = 0; i < paths.size() && i < values.size(); ++i)
    set_path(doc, paths[i], YAML::Node(values[i]));
  if (!in.name.empty()) doc["name"] = in.name;
  resolve_paths(doc, in.study_dir);
  YAML::Emitter e;
  if (!in.comment.empty()) e << YAML::Comment(in.comment);
  e << doc;
  return std::string(e.c_str()) + "\n";
}

}  // namespace lb
