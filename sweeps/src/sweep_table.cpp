// The sweep folder's manifest and its combined table, built from the point folders alone, so
// the local run, `--point`/`--shard` runs and `sweep merge` produce the same bytes.
#include <cstdio>
#include <fstream>
#include <lb/core/atomic_file.hpp>
#include <lb/core/error.hpp>
#include <lb/eval/results.hpp>
#include <lb/formats/csv.hpp>
#include <lb/sweeps/sweep.hpp>
#include <sstream>

#include <lb/formats/json_path.hpp>
#include "sweep_manifest.hpp"

namespace lb {
namespace fs = std::filesystem;
using nlohmann::json;
namespace {

// Mean LiDAR returns on the target per frame (gt.csv n_points of the target's rows).
std::optional<double> points_on_target(const fs::path& folder, const std::string& target) {
  std::ifstream in(folder / "gt.csv");
  std::string line;
  if (!std::getline(in, line)) return std::nullopt;
  const std::vector<std::string> head = split_csv_line(line);
  std::size_t name_col = head.size(), n_col = head.size();
  for (std::size_t i = 0; i < head.size(); ++i) {
    if (head[i] == "name") name_col = i;
    if (head[i] == "n_points") n_col = i;
  }
  if (name_col == head.size() || n_col == head.size()) return std::nullopt;
  double sum = 0;
  std::size_t n = 0;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = split_csv_line(line);
    if (f.size() <= std::max(name_col, n_col) || f[name_col] != target) continue;
    try {
      sum += std::stod(f[n_col]);
      ++n;
    } catch (const std::exception&) {
      return std::nullopt;  // a malformed gt.csv: no value rather than a wrong one
    }
  }
  if (n == 0) return std::nullopt;
  return sum / static_cast<double>(n);
}

// A metric's value: the number at its dotted path (json_path.hpp: keys may hold dots, list
// elements are addressed by index), or none.
std::optional<double> at_path(const json& j, const std::string& dotted) {
  const json* v = find_json_path(j, dotted);
  if (!v || !v->is_number()) return std::nullopt;
  return v->get<double>();
}

std::string fmt(const std::optional<double>& v) {
  if (!v) return "";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", *v);
  return buf;
}

// The point's rows: one per detector in results.json (sorted by name).
void point_rows(const fs::path& folder, const SweepManifest& m, std::size_t index,
                std::vector<SweepRow>& rows) {
  const json point = eval::read_json_file(folder / kSweepPointJson);
  const json results = eval::read_run_results(folder);
  const std::optional<double> pot =
      points_on_target(folder, point.value("target", std::string("van")));
  if (!results.contains("detectors") || !results["detectors"].is_object()) return;
  for (const auto& [det, metrics] : results["detectors"].items()) {
    SweepRow r;
    r.index = index;
    for (const json& v : point.at("values")) r.values.push_back(v.get<std::string>());
    r.detector = det;
    for (const std::string& name : m.metrics)
      r.metrics.push_back(name == "points_on_target" ? pot : at_path(metrics, name));
    rows.push_back(std::move(r));
  }
}

}  // namespace

json sweep_manifest(const Study& s) {
  json axes = json::array();
  for (const StudyAxis& a : s.axes) axes.push_back({{"path", a.path}, {"values", a.values}});
  json overrides = json::array();
  for (const StudyOverride& o : s.overrides)
    overrides.push_back({{"path", o.path}, {"value", o.yaml}});
  return {
      {"name", s.name},         {"study", s.file},      {"base", s.base},           {"axes", axes},
      {"overrides", overrides}, {"metrics", s.metrics}, {"points", s.point_count()}};
}

void write_sweep_manifest(const fs::path& dir, const Study& s) {
  json j = sweep_manifest(s);
  const fs::path file = dir / kSweepManifest;
  if (fs::exists(file)) {
    json old = eval::read_json_file(file);
    // The same grid may be named by another path and tabulate other metrics.
    json now = j;
    for (const char* key : {"study", "metrics"}) old.erase(key), now.erase(key);
    if (old != now)
      throw ConfigError(file.string(), 0, "",
                        "this folder holds another study's grid (" + old.value("name", "?") +
                            "); use another --out");
  }
  write_file_atomic(file, j.dump(2) + "\n");
}

SweepManifest read_sweep_manifest(const fs::path& dir) {
  const fs::path file = dir / kSweepManifest;
  if (!fs::is_regular_file(file))
    throw ConfigError(file.string(), 0, "", "no such file: not a sweep folder");
  const json j = eval::read_json_file(file);
  SweepManifest m;
  try {
    m.name = j.at("name").get<std::string>();
    for (const json& a : j.at("axes"))
      m.axes.push_back(
          {a.at("path").get<std::string>(), a.at("values").get<std::vector<std::string>>(), 0});
    m.metrics = j.at("metrics").get<std::vector<std::string>>();
    m.points = j.at("points").get<std::size_t>();
  } catch (const json::exception& e) {
    throw ConfigError(file.string(), 0, "", std::string("malformed: ") + e.what());
  }
  return m;
}

json point_json(const Study& s, std::size_t index, const std::string& target) {
  return {{"index", index}, {"values", study_point_values(s, index)}, {"target", target}};
}

std::vector<SweepRow> sweep_rows(const fs::path& dir, const SweepManifest& m,
                                 std::vector<std::size_t>& missing) {
  std::vector<SweepRow> rows;
  for (std::size_t i = 0; i < m.points; ++i) {
    if (!sweep_point_complete(dir, i)) {
      missing.push_back(i);
      continue;
    }
    point_rows(dir / sweep_point_folder(i), m, i, rows);
  }
  return rows;
}

std::string sweep_csv(const fs::path& dir, std::vector<std::size_t>* missing) {
  const SweepManifest m = read_sweep_manifest(dir);
  std::vector<std::size_t> miss;
  const std::vector<SweepRow> rows = sweep_rows(dir, m, miss);
  if (missing) *missing = miss;
  std::ostringstream out;
  out << "index";
  for (const StudyAxis& a : m.axes) out << "," << csv_field(a.path);
  out << ",detector";
  for (const std::string& name : m.metrics) out << "," << csv_field(name);
  out << "\n";
  for (const SweepRow& r : rows) {
    out << r.index;
    for (const std::string& v : r.values) out << "," << csv_field(v);
    out << "," << csv_field(r.detector);
    for (const auto& v : r.metrics) out << "," << fmt(v);
    out << "\n";
  }
  return out.str();
}

SweepMerge merge_sweep(const fs::path& dir, bool allow_partial) {
  SweepMerge out;
  const SweepManifest m = read_sweep_manifest(dir);
  const std::string csv = sweep_csv(dir, &out.missing);
  if (!out.missing.empty() && !allow_partial) {
    std::string list;
    for (std::size_t i = 0; i < out.missing.size() && i < 20; ++i)
      list += (i ? ", " : "") + std::to_string(out.missing[i]);
    if (out.missing.size() > 20) list += ", ...";
    throw RuntimeError("sweep merge: " + std::to_string(out.missing.size()) + " of " +
                       std::to_string(m.points) + " points are not complete (" + list +
                       "); run them (--point I) or merge with --allow-partial");
  }
  out.csv = dir / "sweep.csv";
  write_file_atomic(out.csv, csv);
  std::vector<std::size_t> again;
  const std::vector<SweepRow> rows = sweep_rows(dir, m, again);
  out.rows = rows.size();
  out.report = write_sweep_report(dir, m, rows);
  out.costs = write_sweep_costs(dir);
  return out;
}

}  // namespace lb
