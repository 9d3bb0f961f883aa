#pragma once
// Detector parameters declared once and parsed by one set of rules: each built-in detector lists
// its parameters as ParamSpec rows (name, type by its target field, range; the unit is the
// name's suffix, _m, _deg, _mps2 as everywhere in the bench; the default is the field's value
// before parsing) and apply_params fills its config from the flat string map
// (DetectorParams) scenarios, replay and `detect` hand over. docs/detectors.md, "Parameters".
//
// The rules, the same for every detector: a number is the whole text, finite (strtod), within
// [min, max]; an integer also has no fraction, its range checked before any cast; a seed
// (uint64) is digits only; a boolean is true/false (also True/False, yes/no, on/off, 1/0, as
// YAML 1.1 writes them); a choice is one of its names; a string is taken as it is. Every error
// is std::invalid_argument("key: why").
#include <cstdint>
#include <functional>
#include <lb/detectors/detector.hpp>
#include <limits>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace lb {

// One of a fixed set of words; `set` stores the index of the one given.
struct ParamChoice {
  std::vector<std::string> names;
  std::function<void(std::size_t)> set;
};

struct ParamSpec {
  std::string key;
  std::variant<double*, int*, bool*, std::uint64_t*, std::string*, ParamChoice> target;
  double min = -std::numeric_limits<double>::infinity();  // inclusive bounds of a number
  double max = std::numeric_limits<double>::infinity();
};

// A choice parameter of enum type E: `options` pairs each word with its value.
template <class E>
ParamSpec param_choice(std::string key, E* field, std::vector<std::pair<std::string, E>> options) {
  ParamChoice c;
  for (const auto& o : options) c.names.push_back(o.first);
  c.set = [field, values = std::move(options)](std::size_t i) { *field = values[i].second; };
  return {std::move(key), std::move(c)};
}

// Parses every entry of `params` into its row's field. A key no row has: "key: " + unknown.
void apply_params(const std::vector<ParamSpec>& table, const DetectorParams& params,
                  const std::string& unknown = "unknown parameter");

// The keys of a table, in its order.
std::vector<std::string> param_keys(const std::vector<ParamSpec>& table);

}  // namespace lb
