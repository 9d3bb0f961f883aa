// Scenario assertions: reading, evaluation against results.json, the table, the run check.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <lb/eval/results.hpp>
#include <lb/scenarios/assertions.hpp>
#include <lb/scenarios/junit.hpp>
#include <lb/scenarios/yaml_fields.hpp>

#include <lb/formats/json_path.hpp>

namespace lb {
namespace {

using nlohmann::json;

std::string num_text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

void opt_number(const Fields& f, const char* key, std::optional<double>& out) {
  if (!f.has(key)) {
    f.node(key);  // a null value counts as given (and absent)
    return;
  }
  double v = 0.0;
  f.opt(key, v);
  if (!std::isfinite(v)) f.fail(key, "must be a finite number");
  out = v;
}

Assertion read_one(const Fields& f, const std::string& file, int line) {
  Assertion a;
  a.file = file;
  a.line = line;
  f.req("detector", a.detector).req("metric", a.metric).opt("gt", a.gt);
  opt_number(f, "min", a.min);
  opt_number(f, "max", a.max);
  opt_number(f, "max_abs", a.max_abs);
  f.finish();
  if (a.detector.empty()) f.fail("detector", "must not be empty");
  if (a.metric.empty() || a.metric.front() == '.' || a.metric.back() == '.' ||
      a.metric.find("..") != std::string::npos)
    f.fail("metric", "expected a dotted path such as availability_by_phase.following");
  if (a.gt != "exact" && a.gt != "rtk") f.fail("gt", "must be exact or rtk");
  if (!a.min && !a.max && !a.max_abs) f.fail("", "needs at least one of min, max, max_abs");
  if (a.min && a.max && *a.min > *a.max) f.fail("max", "must not be below min");
  if (a.max_abs && !(*a.max_abs >= 0)) f.fail("max_abs", "must not be negative");
  return a;
}

std::string key_list(const json& obj) {
  std::string out;
  for (auto it = obj.begin(); it != obj.end(); ++it) out += (out.empty() ? "" : ", ") + it.key();
  return out.empty() ? "none" : out;
}

// An object's keys ("*" as "any name") or an array's index range, for error messages.
std::string child_names(const json& node) {
  if (node.is_array()) return node.empty() ? "none" : "0 to " + std::to_string(node.size() - 1);
  std::string out;
  for (auto it = node.begin(); it != node.end(); ++it)
    out += (out.empty() ? "" : ", ") + (it.key() == "*" ? std::string("any name") : it.key());
  return out.empty() ? "none" : out;
}

// "following" for "by_phase.following.x_loc.n" or "availability_by_phase.following"; "" when
// the path does not address a phase.
std::string phase_of(const std::string& metric) {
  for (const char* group : {"by_phase.", "availability_by_phase."}) {
    const std::string g = group;
    if (metric.compare(0, g.size(), g) != 0) continue;
    const std::string rest = metric.substr(g.size());
    for (const char* p : eval::kPhaseNames)
      if (rest == p || rest.compare(0, std::strlen(p) + 1, std::string(p) + ".") == 0) return p;
  }
  return "";
}

std::string group_error(const json& node, const std::string& here) {
  if (!node.is_object() && !node.is_array()) return "";
  return "'" + here + "' is a group, not a number (valid: " + child_names(node) + ")";
}

// Walks `path` through the schema; returns "" when it ends at a number (or null) leaf, else
// why not, with the valid names at the level where it went wrong. "*" matches any one key;
// as in find_json_path, a key may contain dots and the longest one that leads somewhere wins.
std::string schema_error(const json& node, const std::string& path, const std::string& at) {
  const std::string where = at.empty() ? "" : " under '" + at + "'";
  const std::string head = path.substr(0, path.find('.'));
  if (node.is_array()) {
    const bool index = !head.empty() && head.size() < 10 &&
                       head.find_first_not_of("0123456789") == std::string::npos;
    if (!index || std::stoul(head) >= node.size())
      return "no element '" + head + "'" + where + " (valid: " + child_names(node) + ")";
    const json& e = node[std::stoul(head)];
    const std::string here = at + "." + head;
    return head.size() == path.size() ? group_error(e, here)
                                      : schema_error(e, path.substr(head.size() + 1), here);
  }
  if (!node.is_object()) return "'" + at + "' is a number, it has no '" + path + "'";
  std::string first_error;
  for (std::size_t end = path.size(); end != std::string::npos && end > 0;
       end = path.rfind('.', end - 1)) {
    const std::string key = path.substr(0, end);
    auto it = node.find(key);
    if (it == node.end() && key.find('.') == std::string::npos) it = node.find("*");
    if (it == node.end()) continue;
    const std::string here = at.empty() ? key : at + "." + key;
    const std::string why =
        end == path.size() ? group_error(*it, here) : schema_error(*it, path.substr(end + 1), here);
    if (why.empty()) return "";
    if (first_error.empty()) first_error = why;
  }
  if (!first_error.empty()) return first_error;
  return "no '" + head + "'" + where + " (valid: " + child_names(node) + ")";
}

// The metric's node, or a failure message in `why`.
const json* locate(const json& results, const Assertion& a, std::string& why) {
  if (!results.is_object() || !results.contains("detectors") || !results["detectors"].is_object()) {
    why = "results have no 'detectors' block";
    return nullptr;
  }
  const json& dets = results["detectors"];
  if (!dets.contains(a.detector)) {
    why = "no detector '" + a.detector + "' in the results (detectors: " + key_list(dets) + ")";
    return nullptr;
  }
  const json& det = dets[a.detector];
  if (!det.is_object() || !det.contains(a.gt) || !det[a.gt].is_object()) {
    why = "detector '" + a.detector + "' has no '" + a.gt + "' results";
    return nullptr;
  }
  const json* m = find_json_path(det[a.gt], a.metric);
  if (m) return m;
  // The loader has checked the path, so a missing phase is one that had no frames in this run.
  const std::string phase = phase_of(a.metric);
  if (!phase.empty())
    why = "phase " + phase + " has no frames";
  else
    why = "no metric '" + a.metric + "' for detector '" + a.detector + "' (" + a.gt + ")";
  return nullptr;
}

AssertionResult evaluate_one(const json& results, const Assertion& a) {
  AssertionResult r{a, false, std::nullopt, ""};
  const json* m = locate(results, a, r.message);
  if (!m) return r;
  if (m->is_null()) {
    r.message = "metric is null (no data)";
    return r;
  }
  if (!m->is_number()) {
    r.message = std::string("metric is a ") + m->type_name() + ", not a number";
    return r;
  }
  const double v = m->get<double>();
  r.value = v;
  std::string broken;
  if (a.min && !(v >= *a.min)) broken = num_text(v) + " < min " + num_text(*a.min);
  if (a.max && !(v <= *a.max)) broken = num_text(v) + " > max " + num_text(*a.max);
  if (a.max_abs && !(std::abs(v) <= *a.max_abs))
    broken = "|" + num_text(v) + "| > max_abs " + num_text(*a.max_abs);
  r.passed = broken.empty();
  r.message = r.passed ? num_text(v) + " within " + bounds_text(a) : broken;
  return r;
}

}  // namespace

std::vector<Assertion> read_assertions(const Fields& scenario) {
  std::vector<Assertion> out;
  const YamlNode list = scenario.node("assertions");
  if (!list || list.is_null()) return out;
  if (!list.is_sequence())  // the value's line, as the elements' lines below
    throw ConfigError(scenario.file(), list.line(), scenario.field("assertions"),
                      "expected a list");
  for (std::size_t i = 0; i < list.size(); ++i)
    out.push_back(read_one(scenario.element("assertions", i), scenario.file(), list[i].line()));
  return out;
}

void check_assertion_detectors(const std::vector<Assertion>& assertions,
                               const std::vector<std::string>& detector_names) {
  for (std::size_t i = 0; i < assertions.size(); ++i) {
    const Assertion& a = assertions[i];
    if (std::find(detector_names.begin(), detector_names.end(), a.detector) != detector_names.end())
      continue;
    std::string known;
    for (const std::string& n : detector_names) known += (known.empty() ? "" : ", ") + n;
    throw ConfigError(a.file, a.line, "assertions[" + std::to_string(i) + "].detector",
                      "no detector '" + a.detector + "' in this scenario (detectors: " +
                          (known.empty() ? "none" : known) + ")");
  }
}

void check_assertion_metrics(const std::vector<Assertion>& assertions, const json& schema) {
  for (std::size_t i = 0; i < assertions.size(); ++i) {
    const Assertion& a = assertions[i];
    const std::string why = schema_error(schema, a.metric, "");
    if (!why.empty())
      throw ConfigError(a.file, a.line, "assertions[" + std::to_string(i) + "].metric",
                        "no metric '" + a.metric + "': " + why);
  }
}

std::vector<AssertionResult> evaluate_assertions(const json& results,
                                                 const std::vector<Assertion>& assertions) {
  std::vector<AssertionResult> out;
  for (const Assertion& a : assertions) out.push_back(evaluate_one(results, a));
  return out;
}

std::string bounds_text(const Assertion& a) {
  std::string out;
  const auto add = [&out](const std::string& s) { out += (out.empty() ? "" : ", ") + s; };
  if (a.min) add(">= " + num_text(*a.min));
  if (a.max) add("<= " + num_text(*a.max));
  if (a.max_abs) add("|x| <= " + num_text(*a.max_abs));
  return out;
}

std::string assertion_label(const Assertion& a) {
  return a.detector + "/" + a.gt + " " + a.metric + " " + bounds_text(a);
}

std::string assertion_table(const std::vector<AssertionResult>& results) {
  std::string out;
  char row[512];
  std::snprintf(row, sizeof row, "%-4s  %-20s %-5s %-36s %-12s %s\n", "", "detector", "gt",
                "metric", "value", "bounds / why");
  out += row;
  int failed = 0;
  for (const AssertionResult& r : results) {
    failed += r.passed ? 0 : 1;
    const std::string value = r.value ? num_text(*r.value) : "-";
    const std::string why = r.passed ? bounds_text(r.a) : r.message;
    std::snprintf(row, sizeof row, "%-4s  %-20s %-5s %-36s %-12s %s\n", r.passed ? "ok" : "FAIL",
                  r.a.detector.c_str(), r.a.gt.c_str(), r.a.metric.c_str(), value.c_str(),
                  why.c_str());
    out += row;
  }
  out += std::to_string(results.size() - failed) + " of " + std::to_string(results.size()) +
         " assertions passed\n";
  return out;
}

int check_run_assertions(const std::filesystem::path& run_dir,
                         const std::vector<Assertion>& assertions, const std::string& suite_name) {
  json results;
  std::string unreadable;
  try {
    results = eval::read_run_results(run_dir);
  } catch (const std::exception& e) {
    unreadable = e.what();
  }
  std::vector<AssertionResult> rs = evaluate_assertions(results, assertions);
  if (!unreadable.empty())
    for (AssertionResult& r : rs) r.message = "no results: " + unreadable;
  if (!rs.empty()) std::fputs(assertion_table(rs).c_str(), stdout);
  write_junit_xml(run_dir / "junit.xml", suite_name, rs);
  for (const AssertionResult& r : rs)
    if (!r.passed) return 1;
  return 0;
}

}  // namespace lb
