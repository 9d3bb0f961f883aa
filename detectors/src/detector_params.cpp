#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <lb/detectors/detector_params.hpp>
#include <stdexcept>

namespace lb {
namespace {

// The bounds an integer gets when its row gives none: every value a cast to int keeps.
constexpr double kIntLimit = 1e9;

std::string number_text(double v) {
  std::string s = std::to_string(v);
  while (s.size() > 1 && s.back() == '0') s.pop_back();  // 0.500000 -> 0.5, 1000.000000 -> 1000.
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

double parse_number(const std::string& key, const std::string& text, double lo, double hi) {
  char* end = nullptr;
  const double v = text.empty() ? 0.0 : std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v) ||
      std::isspace(static_cast<unsigned char>(text.front())))
    throw std::invalid_argument(key + ": '" + text + "' is not a number");
  if (v < lo || v > hi)
    throw std::invalid_argument(key + ": " + text + " outside [" + number_text(lo) + ", " +
                                number_text(hi) + "]");
  return v;
}

bool parse_bool(const std::string& key, const std::string& text) {
  for (const char* t : {"true", "True", "yes", "on", "1"})
    if (text == t) return true;
  for (const char* f : {"false", "False", "no", "off", "0"})
    if (text == f) return false;
  throw std::invalid_argument(key + ": '" + text + "' is not true or false");
}

std::string choices_text(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i)
    s += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  return s;
}

void assign(const ParamSpec& s, const std::string& text) {
  const std::string& key = s.key;
  if (auto* d = std::get_if<double*>(&s.target)) {
    **d = parse_number(key, text, s.min, s.max);
  } else if (auto* i = std::get_if<int*>(&s.target)) {
    const double v =
        parse_number(key, text, std::max(s.min, -kIntLimit), std::min(s.max, kIntLimit));
    if (v != std::floor(v)) throw std::invalid_argument(key + ": '" + text + "' is not an integer");
    **i = static_cast<int>(v);
  } else if (auto* u = std::get_if<std::uint64_t*>(&s.target)) {
    if (text.empty() || text.size() > 20 ||
        text.find_first_not_of("0123456789") != std::string::npos)
      throw std::invalid_argument(key + ": '" + text + "' is not a non-negative integer");
    errno = 0;
    const unsigned long long v = std::strtoull(text.c_str(), nullptr, 10);
    if (errno == ERANGE) throw std::invalid_argument(key + ": '" + text + "' is too large");
    **u = v;
  } else if (auto* b = std::get_if<bool*>(&s.target)) {
    **b = parse_bool(key, text);
  } else if (auto* str = std::get_if<std::string*>(&s.target)) {
    **str = text;
  } else if (auto* c = std::get_if<ParamChoice>(&s.target)) {
    for (std::size_t k = 0; k < c->names.size(); ++k)
      if (text == c->names[k]) return c->set(k);
    throw std::invalid_argument(key + ": '" + text + "' is not " + choices_text(c->names));
  }
}

}  // namespace

void apply_params(const std::vector<ParamSpec>& table, const DetectorParams& params,
                  const std::string& unknown) {
  for (const auto& [key, text] : params) {
    const ParamSpec* spec = nullptr;
    for (const ParamSpec& s : table)
      if (s.key == key) spec = &s;
    if (!spec) throw std::invalid_argument(key + ": " + unknown);
    assign(*spec, text);
  }
}

std::vector<std::string> param_keys(const std::vector<ParamSpec>& table) {
  std::vector<std::string> keys;
  for (const ParamSpec& s : table) keys.push_back(s.key);
  return keys;
}

}  // namespace lb
