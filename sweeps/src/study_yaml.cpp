// The study loader (docs/sweeps.md): axes of values for dotted scenario paths, checked by
// patching the base scenario and running the normal scenario loader on every point.
#include <unistd.h>

#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <lb/runner/run_folder.hpp>
#include <lb/scenarios/scenario_yaml.hpp>
#include <lb/scenarios/yaml_fields.hpp>
#include <lb/sweeps/study.hpp>
#include <set>
#include <stdexcept>

#include "sweep_patch.hpp"

namespace lb {
namespace fs = std::filesystem;
namespace {

constexpr std::size_t kMaxAxisValues = kMaxStudyPoints;

std::string fmt_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

// `{from, to, step}`: from, from + step, ... up to `to` (inclusive, with a tolerance of
// 1e-9 steps so that 1.6 .. 1.9 step 0.3 has both ends).
std::vector<std::string> read_range(const Fields& r) {
  double from = 0, to = 0, step = 0;
  r.req("from", from).req("to", to).req("step", step);
  r.finish();
  if (!std::isfinite(from)) r.fail("from", "must be a finite number");
  if (!std::isfinite(to)) r.fail("to", "must be a finite number");
  if (!(step > 0) || !std::isfinite(step)) r.fail("step", "must be positive");
  if (to < from) r.fail("to", "must not be below from");
  const double n = std::floor((to - from) / step + 1e-9) + 1.0;
  if (!(n <= static_cast<double>(kMaxAxisValues)))
    r.fail("step", "more than " + std::to_string(kMaxAxisValues) + " values");
  std::vector<std::string> out;
  for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i)
    out.push_back(fmt_number(from + static_cast<double>(i) * step));
  return out;
}

StudyAxis read_axis(const Fields& axes, const std::string& key) {
  StudyAxis a;
  a.path = key;
  a.line = axes.line_of(key);
  try {
    split_scenario_path(key);
  } catch (const std::invalid_argument& e) {
    axes.fail(key, e.what());
  }
  if (key == "name") axes.fail(key, "the sweep sets each point's name");
  const YamlNode n = axes.node(key);
  if (n.is_map()) {
    a.values = read_range(axes.child(key));
  } else if (n.is_sequence()) {
    for (std::size_t i = 0; i < n.size(); ++i) {
      if (!n[i].is_scalar())
        axes.fail(key, "values must be scalars (item " + std::to_string(i) + ")");
      a.values.push_back(n[i].scalar());
    }
    if (a.values.empty()) axes.fail(key, "empty list of values");
    if (std::set<std::string>(a.values.begin(), a.values.end()).size() != a.values.size())
      axes.fail(key, "repeated value");
  } else {
    axes.fail(key, "expected a list of values or {from, to, step}");
  }
  return a;
}

std::vector<std::string> read_metrics(const Fields& f) {
  std::vector<std::string> m;
  if (!f.has("metrics")) return default_study_metrics();
  f.req("metrics", m);
  if (m.empty()) f.fail("metrics", "empty list");
  std::set<std::string> seen;
  for (const std::string& name : m) {
    bool ok = !name.empty() && name.front() != '.' && name.back() != '.' &&
              name.find("..") == std::string::npos;
    for (char c : name)
      ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-');
    if (!ok) f.fail("metrics", "'" + name + "' is not a dotted results.json path");
    if (name == "wall_s")
      f.fail("metrics",
             "'wall_s' is a wall-clock figure: it is in costs.csv (docs/sweeps.md), "
             "so that sweep.csv is the same however the points ran");
    if (!seen.insert(name).second) f.fail("metrics", "'" + name + "' twice");
  }
  return m;
}

// A patched scenario written to a private temp file and loaded like any scenario; the loader's
// message (minus the temp file's name) explains a failure.
struct Checker {
  fs::path file;
  Checker() {
    static std::atomic<int> counter{0};
    file = fs::temp_directory_path() / ("lb_study_check_" + std::to_string(::getpid()) + "_" +
                                        std::to_string(counter++) + ".yaml");
  }
  ~Checker() {
    std::error_code ec;
    fs::remove(file, ec);
  }
  // "" when the scenario loads, else why not.
  std::string check(const std::string& yaml) const {
    {
      std::FILE* out = std::fopen(file.c_str(), "w");
      if (!out) return "cannot write " + file.string();
      std::fwrite(yaml.data(), 1, yaml.size(), out);
      std::fclose(out);
    }
    try {
      load_scenario_file(file.string());
      return "";
    } catch (const ConfigError& e) {
      std::string why = e.what();
      const std::string prefix = file.string();
      if (why.compare(0, prefix.size(), prefix) == 0) {
        const auto colon = why.find(": ", prefix.size());
        why = "scenario " + (colon == std::string::npos ? why : why.substr(colon + 2));
      }
      return why;
    }
  }
};

std::string point_label(const Study& s, std::size_t index) {
  const std::vector<std::string> v = study_point_values(s, index);
  std::string out = "point " + std::to_string(index) + " (";
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + s.axes[i].path + "=" + v[i];
  return out + ")";
}

// A point's scenario text checked by the loader; a patch that cannot apply says why.
std::string try_point(const Checker& c, const PatchInput& in, const std::vector<std::string>& paths,
                      const std::vector<std::string>& values) {
  try {
    return c.check(patched_scenario_yaml(in, paths, values));
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
}

// Base and overrides first, then each axis value alone (errors on its own line), then every
// point (axis values that only fail together).
void validate_points(const Study& s, const Fields& f) {
  const Checker c;
  const PatchInput in = patch_input(s);
  std::string why = try_point(c, in, {}, {});
  if (!why.empty()) f.fail(s.overrides.empty() ? "base" : "overrides", why);
  if (s.axes.empty()) return;
  const Fields axes = f.child("axes");
  for (const StudyAxis& a : s.axes)
    for (const std::string& v : a.values) {
      why = try_point(c, in, {a.path}, {v});
      if (!why.empty()) axes.fail(a.path, "value " + v + ": " + why);
    }
  if (s.axes.size() < 2) return;
  std::vector<std::string> paths;
  for (const StudyAxis& a : s.axes) paths.push_back(a.path);
  for (std::size_t i = 0; i < s.point_count(); ++i) {
    why = try_point(c, in, paths, study_point_values(s, i));
    if (!why.empty()) f.fail("axes", point_label(s, i) + ": " + why);
  }
}

Study read_study(const YamlNode& root, const std::string& file, StudyChecks checks) {
  const Fields f(root, file);
  Study s;
  s.file = file;
  std::string base;
  f.req("base", base).opt("name", s.name);
  if (const std::string why = folder_name_problem(s.name); !why.empty()) f.fail("name", why);
  const fs::path study_dir = fs::absolute(fs::path(file)).parent_path();
  s.base = fs::path(base).is_absolute() ? base : (study_dir / base).lexically_normal().string();
  if (!fs::is_regular_file(s.base)) f.fail("base", "no such file: " + s.base);
  if (fs::equivalent(s.base, file)) f.fail("base", "names the study itself, not a scenario");
  const YamlNode axes = f.node("axes");
  if (axes && !axes.is_null()) {
    const Fields af = f.child("axes");
    std::size_t n = 1;
    for (const auto& item : axes.items()) {
      if (!item.first.is_scalar()) af.fail("", "axis names must be dotted paths");
      s.axes.push_back(read_axis(af, item.first.scalar()));
      n *= s.axes.back().values.size();
      if (n > kMaxStudyPoints)
        af.fail(s.axes.back().path, "more than " + std::to_string(kMaxStudyPoints) + " points");
    }
  }
  const YamlNode ov = f.node("overrides");
  if (ov && !ov.is_null()) {
    const Fields of = f.child("overrides");
    for (const auto& item : ov.items()) {
      const std::string& key = item.first.scalar();  // "" for a complex key: not a path
      try {
        split_scenario_path(key);
      } catch (const std::invalid_argument& e) {
        of.fail(key, e.what());
      }
      if (key == "name") of.fail(key, "the sweep sets each point's name");
      s.overrides.push_back({key, of.node(key).text(), of.line_of(key)});
    }
  }
  s.metrics = read_metrics(f);
  f.finish();
  if (checks == StudyChecks::kEveryPoint) validate_points(s, f);
  return s;
}

// Anything else yaml-cpp or the file system throws on odd input is bad input too.
Study read_study_safely(const YamlNode& root, const std::string& file,
                        StudyChecks checks = StudyChecks::kEveryPoint) {
  try {
    return read_study(root, file, checks);
  } catch (const ConfigError&) {
    throw;
  } catch (const YAML::Exception& e) {
    throw ConfigError(file, e.mark.line >= 0 ? e.mark.line + 1 : 0, "", e.msg);
  } catch (const std::exception& e) {
    throw ConfigError(file, 0, "", e.what());
  }
}

}  // namespace

std::size_t Study::point_count() const {
  std::size_t n = 1;
  for (const StudyAxis& a : axes) n *= a.values.size();
  return n;
}

std::vector<std::string> study_point_values(const Study& s, std::size_t index) {
  if (index >= s.point_count())
    throw std::out_of_range("point " + std::to_string(index) + " of " +
                            std::to_string(s.point_count()));
  std::vector<std::string> v(s.axes.size());
  for (std::size_t i = s.axes.size(); i-- > 0;) {
    const std::size_t n = s.axes[i].values.size();
    v[i] = s.axes[i].values[index % n];
    index /= n;
  }
  return v;
}

std::string study_point_scenario(const Study& s, std::size_t index) {
  std::vector<std::string> paths;
  for (const StudyAxis& a : s.axes) paths.push_back(a.path);
  char name[32];
  std::snprintf(name, sizeof name, "-%04zu", index);
  PatchInput in = patch_input(s);
  in.name = s.name + name;
  in.comment = point_label(s, index) + " of study " + s.name;
  return patched_scenario_yaml(in, paths, study_point_values(s, index));
}

std::vector<std::string> default_study_metrics() {
  return {"exact.availability",
          "exact.pr.centre_1m.recall",
          "exact.pr.centre_1m.precision",
          "exact.x_loc.mean_offset_m",
          "exact.y_loc.mean_offset_m",
          "points_on_target",
          "frames"};
}

Study load_study_file(const std::filesystem::path& path, StudyChecks checks) {
  const std::string file = fs::absolute(path).lexically_normal().string();
  return read_study_safely(load_yaml_file(file), file, checks);
}

Study load_study_text(const std::string& text, const std::string& file_label) {
  return read_study_safely(load_yaml_text(text, file_label), file_label);
}

}  // namespace lb
