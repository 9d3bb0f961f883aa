// lidarbench compare: headline metrics of several runs side by side.
#include <cstdio>
#include <lb/core/error.hpp>
#include <lb/eval/report.hpp>
#include <lb/eval/report_format.hpp>

namespace lb::eval {

using nlohmann::json;

namespace {

struct Column {
  const char* name;
  std::initializer_list<const char*> path;  // under detectors.NAME
  int decimals;
};

const Column kColumns[] = {
    {"avail", {"exact", "availability"}, 3},
    {"avail_rtk", {"rtk", "availability"}, 3},
    {"x_mean_m", {"exact", "x_loc", "mean_offset_m"}, 2},
    {"x_std_m", {"exact", "x_loc", "std_m"}, 2},
    {"x_mean_rtk_m", {"rtk", "x_loc", "mean_offset_m"}, 2},
    {"y_mean_m", {"exact", "y_loc", "mean_offset_m"}, 2},
    {"y_std_m", {"exact", "y_loc", "std_m"}, 2},
    {"E[l]_m", {"exact", "length", "mean_m"}, 2},
    {"sigma_l_m", {"exact", "length", "std_m"}, 2},
    {"E[w]_m", {"exact", "width", "mean_m"}, 2},
    {"sigma_w_m", {"exact", "width", "std_m"}, 2},
    {"precision", {"exact", "precision"}, 3},
    {"recall", {"exact", "recall"}, 3},
    {"ms_median", {"exact", "frame_ms", "median"}, 1},
    {"ms_p95", {"exact", "frame_ms", "p95"}, 1},
};

int decimals_of(const std::string& col) {
  for (const Column& c : kColumns)
    if (col == c.name) return c.decimals;
  return 2;
}

}  // namespace

CompareTable compare_runs(const std::vector<std::filesystem::path>& run_dirs) {
  CompareTable t;
  for (const Column& c : kColumns) t.columns.emplace_back(c.name);
  for (const std::filesystem::path& dir : run_dirs) {
    const std::filesystem::path file = dir / kResultsJson;
    if (!std::filesystem::exists(file))
      throw ConfigError(file.string(), 0, "", "no results.json: not a finished run folder");
    const json results = read_json_file(file);
    const json dets = at_path(results, {"detectors"});
    if (!dets.is_object()) throw ConfigError(file.string(), 0, "detectors", "missing");
    std::string run = dir.filename().string();
    if (run.empty() || run == ".") run = dir.string();
    for (const auto& [name, d] : dets.items()) {
      CompareRow row{run, name, {}};
      for (const Column& c : kColumns) {
        json v = d;
        for (const char* k : c.path) v = at_path(v, {k});
        row.values.push_back(v.is_number() ? std::optional<double>(v.get<double>()) : std::nullopt);
      }
      t.rows.push_back(std::move(row));
    }
  }
  return t;
}

std::string compare_text(const CompareTable& t) {
  std::vector<std::vector<std::string>> cells;
  std::vector<std::string> head = {"run", "detector"};
  head.insert(head.end(), t.columns.begin(), t.columns.end());
  cells.push_back(head);
  for (const CompareRow& r : t.rows) {
    std::vector<std::string> line = {r.run, r.detector};
    for (std::size_t i = 0; i < r.values.size(); ++i)
      line.push_back(r.values[i] ? cell(r.values[i], decimals_of(t.columns[i])) : "-");
    cells.push_back(line);
  }
  std::vector<std::size_t> width(head.size(), 0);
  for (const auto& line : cells)
    for (std::size_t i = 0; i < line.size(); ++i) width[i] = std::max(width[i], line[i].size());
  std::string out;
  for (const auto& line : cells) {
    for (std::size_t i = 0; i < line.size(); ++i) {
      const std::string pad(width[i] - line[i].size(), ' ');
      out += (i ? "  " : "") + (i < 2 ? line[i] + pad : pad + line[i]);
    }
    out += "\n";
  }
  return out;
}

std::string compare_html(const CompareTable& t) {
  std::string s =
      "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>lidarbench comparison"
      "</title><style>body{font-family:sans-serif;margin:2em}table{border-collapse:collapse}"
      "td,th{border:1px solid #bbb;padding:3px 8px;text-align:right}th{background:#eee}"
      "td.l{text-align:left}</style></head><body>\n<h1>lidarbench comparison</h1>\n"
      "<p>Headline metrics per run and detector (exact ground truth unless marked rtk; "
      "docs/evaluation.md defines each).</p>\n<table>\n<tr><th>run</th><th>detector</th>";
  for (const std::string& c : t.columns) s += "<th>" + html_escape(c) + "</th>";
  s += "</tr>\n";
  for (const CompareRow& r : t.rows) {
    s += "<tr><td class=\"l\">" + html_escape(r.run) + "</td><td class=\"l\">" +
         html_escape(r.detector) + "</td>";
    for (std::size_t i = 0; i < r.values.size(); ++i)
      s += "<td>" + cell(r.values[i], decimals_of(t.columns[i])) + "</td>";
    s += "</tr>\n";
  }
  return s + "</table>\n</body></html>\n";
}

}  // namespace lb::eval
