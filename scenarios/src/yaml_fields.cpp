#include <cctype>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <lb/core/read_file.hpp>
#include <lb/scenarios/yaml_fields.hpp>

namespace lb {

int yaml_line(const YAML::Node& n) { return n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }

std::string yaml_names_in(const std::string& dir) {
  std::set<std::string> names;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec))
    if (e.path().extension() == ".yaml") names.insert(e.path().stem().string());
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  return list;
}

int first_invalid_utf8_line(const std::string& bytes) {
  int line = 1;
  for (std::size_t i = 0; i < bytes.size();) {
    const auto c = static_cast<unsigned char>(bytes[i]);
    if (c == '\n') ++line;
    // Continuation bytes after the lead byte; overlong forms and surrogates are invalid.
    std::size_t n = c < 0x80           ? 0
                    : (c >> 5) == 0x6  ? 1
                    : (c >> 4) == 0xE  ? 2
                    : (c >> 3) == 0x1E ? 3
                                       : 9;
    if (c == 0 || n == 9 || (n == 1 && c < 0xC2) || (n > 0 && i + n >= bytes.size())) return line;
    std::uint32_t cp = n == 0 ? c : n == 1 ? (c & 0x1F) : n == 2 ? (c & 0x0F) : (c & 0x07);
    for (std::size_t k = 1; k <= n; ++k) {
      const auto b = static_cast<unsigned char>(bytes[i + k]);
      if ((b >> 6) != 0x2) return line;
      cp = (cp << 6) | (b & 0x3F);
    }
    if ((n == 2 && (cp < 0x800 || (cp >= 0xD800 && cp <= 0xDFFF))) ||
        (n == 3 && (cp < 0x10000 || cp > 0x10FFFF)))
      return line;
    i += n + 1;
  }
  return 0;
}

YAML::Node load_yaml_file(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw ConfigError(path, 0, "", "no such file");
  if (std::filesystem::file_size(path) > kMaxYamlBytes)
    throw ConfigError(
        path, 0, "",
        "larger than " + std::to_string(kMaxYamlBytes >> 20) + " MiB (the limit of a YAML file)");
  const std::string text = read_file(path);
  // A raw nlohmann::json exception (exit 1, after the simulation) was the symptom of both.
  if (text.size() >= 2 &&
      ((text[0] == '\xFF' && text[1] == '\xFE') || (text[0] == '\xFE' && text[1] == '\xFF')))
    throw ConfigError(path, 1, "", "UTF-16 text; save the file as UTF-8");
  if (const int bad = first_invalid_utf8_line(text))
    throw ConfigError(path, bad, "", "not valid UTF-8 text");
  try {
    return YAML::Load(text);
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

void Fields::ask(const std::string& key) const {
  used_.insert(key);
  log(key);
}

void Fields::log(const std::string& key) const {
  if (!log_) return;
  // "vehicles[1].behaviours[0]" -> "vehicles[].behaviours[]": one name per list field.
  const std::string full = field(key);
  std::string name;
  for (std::size_t i = 0; i < full.size(); ++i) {
    name += full[i];
    if (full[i] != '[') continue;
    while (i + 1 < full.size() && std::isdigit(static_cast<unsigned char>(full[i + 1]))) ++i;
  }
  log_->insert(name);
}

bool Fields::has(const std::string& key) const {
  // Not used_: asking whether a key is there does not read it; but it is a key this block
  // knows, for the list an unknown-key error gives.
  asked_.insert(key);
  log(key);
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
  ask(key);
  const YAML::Node n = node_[key];
  if (!n || n.IsNull()) fail(key, "missing");
  if (!n.IsMap()) fail(key, "expected a mapping");
  Fields c(n, file_, field(key));
  c.log_to(log_);
  return c;
}

Fields Fields::element(const std::string& key, std::size_t i) const {
  ask(key);
  Fields e(node_[key][i], file_, field(key) + "[" + std::to_string(i) + "]");
  e.log_to(log_);
  return e;
}

YAML::Node Fields::node(const std::string& key) const {
  ask(key);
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
    if (used_.count(key)) continue;
    std::set<std::string> known = used_;
    known.insert(asked_.begin(), asked_.end());
    std::string list;
    for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
    throw ConfigError(file_, yaml_line(it->first), field(key),
                      "unknown key (known: " + (list.empty() ? "none" : list) + ")");
  }
}

}  // namespace lb
