// The adapter: the only translation unit of scenarios/ that sees yaml-cpp's types.
#include <yaml-cpp/yaml.h>

#include <cctype>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <lb/core/read_file.hpp>
#include <lb/scenarios/yaml_fields.hpp>

namespace lb {

struct YamlNode::Impl {
  YAML::Node node;
};

namespace {

int yaml_line(const YAML::Node& n) { return n.Mark().line >= 0 ? n.Mark().line + 1 : 0; }

// yaml-cpp's lookup of an absent key is an invalid node whose every query throws: an undefined
// handle instead.
YamlNode wrap(const YAML::Node& n) {
  if (!n.IsDefined()) return YamlNode();
  return YamlNode(std::make_shared<const YamlNode::Impl>(YamlNode::Impl{n}));
}

// Every number a loader reads must be finite: yaml-cpp accepts .nan and .inf, and no field of
// any file has a meaning for them (they reached Embree's ray asserts and SUMO; issue 26).
bool finite_value(double v) { return std::isfinite(v); }
bool finite_value(const std::vector<double>& v) {
  for (double x : v)
    if (!std::isfinite(x)) return false;
  return true;
}
template <class T>
bool finite_value(const T&) {
  return true;
}

}  // namespace

YamlNode::YamlNode() = default;
YamlNode::YamlNode(std::shared_ptr<const Impl> impl) : impl_(std::move(impl)) {}
YamlNode::operator bool() const { return impl_ != nullptr; }
bool YamlNode::is_null() const { return impl_ && impl_->node.IsNull(); }
bool YamlNode::is_map() const { return impl_ && impl_->node.IsMap(); }
bool YamlNode::is_sequence() const { return impl_ && impl_->node.IsSequence(); }
bool YamlNode::is_scalar() const { return impl_ && impl_->node.IsScalar(); }
int YamlNode::line() const { return impl_ ? yaml_line(impl_->node) : 0; }

std::size_t YamlNode::size() const { return is_map() || is_sequence() ? impl_->node.size() : 0; }

// Through const nodes: yaml-cpp's non-const operator[] adds the key it looks up.
YamlNode YamlNode::operator[](std::size_t i) const {
  if (!is_sequence()) return YamlNode();
  const YAML::Node& n = impl_->node;
  return wrap(n[i]);
}

YamlNode YamlNode::get(const std::string& key) const {
  if (!is_map()) return YamlNode();
  const YAML::Node& n = impl_->node;
  return wrap(n[key]);
}

std::vector<std::pair<YamlNode, YamlNode>> YamlNode::items() const {
  std::vector<std::pair<YamlNode, YamlNode>> out;
  if (!is_map()) return out;
  for (auto it = impl_->node.begin(); it != impl_->node.end(); ++it)
    out.emplace_back(wrap(it->first), wrap(it->second));
  return out;
}

const std::string& YamlNode::scalar() const {
  static const std::string none;
  return is_scalar() ? impl_->node.Scalar() : none;
}

std::optional<double> YamlNode::number() const {
  if (!is_scalar()) return std::nullopt;
  try {
    return impl_->node.as<double>();
  } catch (const YAML::Exception&) {
    return std::nullopt;
  }
}

std::string YamlNode::text() const {
  if (!impl_) return "";
  YAML::Emitter e;
  e << impl_->node;
  return e.c_str();
}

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

YamlNode load_yaml_file(const std::string& path) {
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
  return load_yaml_text(text, path);
}

YamlNode load_yaml_text(const std::string& text, const std::string& label) {
  try {
    return wrap(YAML::Load(text));
  } catch (const YAML::Exception& e) {
    throw ConfigError(label, e.mark.line >= 0 ? e.mark.line + 1 : 0, "",
                      "YAML syntax error: " + e.msg);
  }
}

Fields::Fields(const YamlNode& node, std::string file, std::string path)
    : node_(node), file_(std::move(file)), path_(std::move(path)) {
  if (!node_.is_map())
    throw ConfigError(file_, node_.line(), path_.empty() ? "(top level)" : path_,
                      "expected a mapping");
}

template <class T>
T Fields::convert(const std::string& key, const YamlNode& n) const {
  T v{};
  try {
    v = n.impl()->node.as<T>();
  } catch (const YAML::Exception&) {
    fail(key, "wrong type");
  }
  if (!finite_value(v)) fail(key, "must be a finite number");
  return v;
}

template <class T>
const Fields& Fields::opt(const std::string& key, T& out) const {
  ask(key);
  const YamlNode n = node_.get(key);
  if (n && !n.is_null()) out = convert<T>(key, n);
  return *this;
}

template <class T>
const Fields& Fields::req(const std::string& key, T& out) const {
  ask(key);
  const YamlNode n = node_.get(key);
  if (!n || n.is_null()) fail(key, "missing");
  out = convert<T>(key, n);
  return *this;
}

// The types the loaders read (the header lists them).
#define LB_FIELDS_TYPE(T)                                              \
  template const Fields& Fields::opt<T>(const std::string&, T&) const; \
  template const Fields& Fields::req<T>(const std::string&, T&) const;
LB_FIELDS_TYPE(bool)
LB_FIELDS_TYPE(int)
LB_FIELDS_TYPE(unsigned)
LB_FIELDS_TYPE(std::uint64_t)
LB_FIELDS_TYPE(double)
LB_FIELDS_TYPE(std::string)
LB_FIELDS_TYPE(std::vector<int>)
LB_FIELDS_TYPE(std::vector<double>)
LB_FIELDS_TYPE(std::vector<std::string>)
#undef LB_FIELDS_TYPE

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
  const YamlNode n = node_.get(key);
  return n && !n.is_null();
}

int Fields::line_of(const std::string& key) const {
  for (const auto& item : node_.items())
    if (item.first.is_scalar() && item.first.scalar() == key) return item.first.line();
  return node_.line();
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
  const YamlNode n = node_.get(key);
  if (!n || n.is_null()) fail(key, "missing");
  if (!n.is_map()) fail(key, "expected a mapping");
  Fields c(n, file_, field(key));
  c.log_to(log_);
  return c;
}

Fields Fields::element(const std::string& key, std::size_t i) const {
  ask(key);
  Fields e(node_.get(key)[i], file_, field(key) + "[" + std::to_string(i) + "]");
  e.log_to(log_);
  return e;
}

YamlNode Fields::node(const std::string& key) const {
  ask(key);
  return node_.get(key);
}

void Fields::finish() const {
  for (const auto& item : node_.items()) {
    const YamlNode& k = item.first;
    // A complex key (`? [a, b]: 1`) is no field name; as<std::string>() would throw
    // YAML::BadConversion past every loader (exit 1; docs/reliability.md).
    if (!k.is_scalar())
      throw ConfigError(file_, k.line(), path_.empty() ? "(top level)" : path_,
                        "keys must be plain names");
    const std::string& key = k.scalar();
    if (used_.count(key)) continue;
    std::set<std::string> known = used_;
    known.insert(asked_.begin(), asked_.end());
    std::string list;
    for (const std::string& name : known) list += (list.empty() ? "" : ", ") + name;
    throw ConfigError(file_, k.line(), field(key),
                      "unknown key (known: " + (list.empty() ? "none" : list) + ")");
  }
}

}  // namespace lb
