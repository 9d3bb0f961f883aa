#pragma once
// The one way YAML files are read: every loader (track, sensor, scenario, study) walks its
// nodes through Fields, which reports a bad value as "file:line: field 'a.b': why" (exit 2)
// and rejects keys it was not asked for. yaml-cpp stays behind this adapter: its types appear
// only in yaml_fields.cpp (and in sweeps' private patcher), never in a public header, so a
// loader's users do not compile against yaml-cpp.
#include <cstddef>
#include <lb/core/error.hpp>
#include <lb/core/limits.hpp>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace lb {

// A read-only handle on one node of a loaded document (the document stays alive while a handle
// on any of its nodes does). A handle of a key that is absent is "undefined": false, of no
// kind, size 0. Lookups never add keys.
class YamlNode {
 public:
  struct Impl;  // yaml_fields.cpp: the yaml-cpp node
  YamlNode();   // undefined
  explicit YamlNode(std::shared_ptr<const Impl> impl);

  explicit operator bool() const;  // present (a null value counts as present)
  bool is_null() const;
  bool is_map() const;
  bool is_sequence() const;
  bool is_scalar() const;
  std::size_t size() const;                                  // of a sequence or map, else 0
  YamlNode operator[](std::size_t i) const;                  // item i of a sequence
  YamlNode get(const std::string& key) const;                // the value of a map's key
  std::vector<std::pair<YamlNode, YamlNode>> items() const;  // a map's (key, value) pairs
  const std::string& scalar() const;                         // a scalar's text ("" for any other)
  std::optional<double> number() const;                      // a scalar read as a number
  int line() const;                                          // 1-based, 0 when unknown
  std::string text() const;                                  // the node written as YAML

  const Impl* impl() const { return impl_.get(); }  // nullptr when undefined

 private:
  std::shared_ptr<const Impl> impl_;
};

// Loads a YAML file; a missing file, a file over kMaxYamlBytes, one that is not UTF-8 (a
// UTF-16 byte-order mark, invalid bytes) or a syntax error becomes a ConfigError with its line.
YamlNode load_yaml_file(const std::string& path);
// Parses YAML text; a syntax error is a ConfigError naming `label` and the line.
YamlNode load_yaml_text(const std::string& text, const std::string& label);
// The line (1-based) of the first byte that is not valid UTF-8 (or a NUL: UTF-16 without a
// byte-order mark), 0 when all of it is.
int first_invalid_utf8_line(const std::string& bytes);

// Every dotted field name a loader asks for (opt, req, has, child, node), list indices written
// "[]": "vehicles[].behaviours[].at.t_s". Filled when a root Fields is given one (log_to); the
// tests compare the scenario loader's set with docs/scenarios.md. A pointer handed down by
// child() and element() rather than a global, so only the file it was set on is logged (not the
// track or LiDAR model files that file names) and loads on other threads are unaffected.
using FieldLog = std::set<std::string>;

class Fields {
 public:
  // `node` must be a map (else ConfigError); `path` is the dotted name of the node ("" at root).
  Fields(const YamlNode& node, std::string file, std::string path = "");

  // Logs every field asked for from here on, here and in the blocks below (nullptr: none).
  void log_to(FieldLog* log) { log_ = log; }

  bool has(const std::string& key) const;
  // Reads key into out when present (else leaves the default); a wrong type is a ConfigError,
  // as is a number that is not finite (.nan, .inf). Instantiated in yaml_fields.cpp for bool,
  // int, unsigned, std::uint64_t, double, std::string and vectors of int, double and string.
  template <class T>
  const Fields& opt(const std::string& key, T& out) const;
  template <class T>
  const Fields& req(const std::string& key, T& out) const;
  // Checks a number read earlier: lo <= v <= hi (inclusive), else ConfigError on `key`.
  void check_range(const std::string& key, double v, double lo, double hi) const;
  void check_positive(const std::string& key, double v) const;

  Fields child(const std::string& key) const;  // the map under key (must exist)
  // The map at list[i] of the list under key, named "key[i]" (a non-map is a ConfigError).
  Fields element(const std::string& key, std::size_t i) const;
  // The value under key (undefined when absent), marked as known like opt().
  YamlNode node(const std::string& key) const;
  // Throws for any key that no opt/req/child/node call asked for, listing the known ones (those
  // and the keys has() asked about).
  void finish() const;

  [[noreturn]] void fail(const std::string& key, const std::string& why) const;
  int line_of(const std::string& key) const;  // 1-based, 0 when unknown
  std::string field(const std::string& key) const {
    if (key.empty()) return path_;
    return path_.empty() ? key : path_ + "." + key;
  }
  const std::string& file() const { return file_; }

 private:
  template <class T>
  T convert(const std::string& key, const YamlNode& n) const;
  void ask(const std::string& key) const;  // marks key as known (used_) and logs it
  void log(const std::string& key) const;
  YamlNode node_;
  std::string file_;
  std::string path_;
  mutable std::set<std::string> used_;   // read: finish() accepts them
  mutable std::set<std::string> asked_;  // asked about by has(): listed as known too
  FieldLog* log_ = nullptr;
};

// "a, b, c": the names (stems) of the *.yaml files in dir, sorted so that an error message
// listing the shipped tracks or LiDAR models reads the same on every machine.
std::string yaml_names_in(const std::string& dir);

}  // namespace lb
