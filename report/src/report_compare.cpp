// lidarbench compare: headline metrics of several runs side by side, and the point statistics
// of simulated and recorded clouds (sim vs real, issue 13).
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <lb/core/atomic_file.hpp>
#include <lb/core/error.hpp>
#include <lb/core/read_file.hpp>
#include <lb/report/gnuplot.hpp>
#include <lb/report/report.hpp>
#include <lb/report/report_format.hpp>
#include <sstream>

namespace lb::report {

// A report renders eval's results, metrics and ground truth.
using namespace lb::eval;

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
    {"precision_roi", {"exact", "roi", "precision"}, 3},  // inside the track ROI (a sim run)
    {"mota", {"exact", "tracking", "mota"}, 3},
    {"idf1", {"exact", "tracking", "idf1"}, 3},
    {"ms_median", {"exact", "frame_ms", "median"}, 1},
    {"ms_p95", {"exact", "frame_ms", "p95"}, 1},
};

// run.json says which command made the folder: `detect` replays recorded clouds.
std::string run_kind(const std::filesystem::path& dir) {
  std::ifstream in(dir / "run.json");
  if (!in) return "run";
  const json j = json::parse(in, nullptr, false);
  if (!j.is_object()) return "run";
  if (j.value("command", std::string()) == "detect") return "replay";
  return j.contains("scenario") ? "sim" : "run";
}

int decimals_of(const std::string& col) {
  for (const Column& c : kColumns)
    if (col == c.name) return c.decimals;
  return 2;
}

// Headline point statistics of one run: per revolution, and histogram means (bin centres).
struct StatsRow {
  double mean = 0, min = 0, max = 0, range_mean_m = 0, intensity_mean = 0, beyond = 0;
  std::size_t rings = 0;
};

StatsRow stats_row(const PointStats& p) {
  StatsRow r{p.points_mean(), double(p.points_min()), double(p.points_max()), 0, 0, 0, 0};
  double n = 0, sum = 0;
  for (std::size_t k = 0; k < PointStats::kRangeBins; ++k) {
    n += double(p.range_hist()[k]);
    sum += (double(k) + 0.5) * PointStats::kRangeBinM * double(p.range_hist()[k]);
  }
  r.range_mean_m = n > 0 ? sum / n : 0.0;
  n = sum = 0;
  for (std::size_t k = 0; k < PointStats::kIntensityBins; ++k) {
    n += double(p.intensity_hist()[k]);
    sum += (double(k) + 0.5) * double(p.intensity_hist()[k]);
  }
  r.intensity_mean = n > 0 ? sum / n : 0.0;
  r.beyond = p.frames() ? double(p.range_beyond()) / double(p.frames()) : 0.0;
  for (std::uint64_t c : p.returns_per_ring()) r.rings += c > 0;
  return r;
}

const char* kStatsHead[] = {
    "run",         "kind",         "frames",         "pts/rev mean", "pts/rev min",
    "pts/rev max", "range mean m", "intensity mean", "rings",        "beyond 100 m/rev"};

std::vector<std::string> stats_cells(const RunPointStats& s) {
  const StatsRow r = stats_row(s.stats);
  return {s.run,
          s.kind,
          std::to_string(s.stats.frames()),
          cell(std::optional<double>(r.mean), 1),
          cell(std::optional<double>(r.min), 0),
          cell(std::optional<double>(r.max), 0),
          cell(std::optional<double>(r.range_mean_m), 2),
          cell(std::optional<double>(r.intensity_mean), 1),
          std::to_string(r.rings),
          cell(std::optional<double>(r.beyond), 1)};
}

std::string gp_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

// Per-revolution histogram of every run as one gnuplot data block each, drawn as steps
// centred on the bins (x_offset: bin centre - bin index).
template <class F>
std::string overlay(const std::vector<RunPointStats>& runs, const std::string& id,
                    const std::string& png, const std::string& title, const std::string& xlabel,
                    double x_offset, F values) {
  std::string out;
  std::size_t bins = 1;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    out += "$" + id + std::to_string(i) + " << EOD\n";
    const double f = runs[i].stats.frames() ? 1.0 / double(runs[i].stats.frames()) : 0.0;
    const std::vector<std::uint64_t> v = values(runs[i].stats);
    bins = std::max(bins, v.size());
    char buf[64];
    for (std::size_t k = 0; k < v.size(); ++k) {
      std::snprintf(buf, sizeof buf, "%.6g %.6g\n", double(k) + x_offset, double(v[k]) * f);
      out += buf;
    }
    out += "EOD\n";
  }
  out +=
      "reset\nif (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {\n  set terminal pngcairo "
      "noenhanced size 900,400 font 'Sans,10'\n} else {\n  set terminal png noenhanced "
      "size 900,400\n}\nset output " +
      gp_quote(png) + "\nset title " + gp_quote(title) +
      "\nset grid\nset key outside right top\nset xlabel " + gp_quote(xlabel) +
      "\nset ylabel 'per revolution'\nset xrange [" + std::to_string(x_offset - 0.5) + ":" +
      std::to_string(double(bins) + x_offset - 0.5) + "]\nplot ";
  for (std::size_t i = 0; i < runs.size(); ++i)
    out += std::string(i ? ", " : "") + "$" + id + std::to_string(i) +
           " using 1:2 with histeps lw 2 dt " + std::to_string(i % 5 + 1) + " title " +
           gp_quote(runs[i].run + " (" + runs[i].kind + ")");
  return out + "\n";
}

// Writes `script` into `dir` and runs gnuplot on it; "" on success, else why.
std::string run_gnuplot(const std::filesystem::path& dir, const std::string& script,
                        const std::string& gnuplot) {
  write_file_atomic(dir / "compare.gp", script);
  return run_gnuplot_script(dir / "compare.gp", dir / "gnuplot.log", gnuplot);
}

// The three overlaid histograms as <figure>s with embedded PNGs (a temporary folder).
std::string stats_figures(const std::vector<RunPointStats>& runs, const std::string& gnuplot) {
  static int counter = 0;
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      ("lidarbench-compare-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return "<p>Figures missing: cannot create " + html_escape(dir.string()) + "</p>\n";
  struct Fig {
    const char* id;
    const char* title;
  };
  const Fig figs[] = {{"range", "Range histogram (1 m bins)"},
                      {"intensity", "Intensity histogram (0-255)"},
                      {"rings", "Returns per ring"}};
  std::string script;
  script +=
      overlay(runs, "range", (dir / "range.png").string(), figs[0].title, "range [m]", 0.5,
              [](const PointStats& p) {
                return std::vector<std::uint64_t>(p.range_hist().begin(), p.range_hist().end());
              });
  script += overlay(runs, "intensity", (dir / "intensity.png").string(), figs[1].title, "intensity",
                    0.5, [](const PointStats& p) {
                      return std::vector<std::uint64_t>(p.intensity_hist().begin(),
                                                        p.intensity_hist().end());
                    });
  script += overlay(runs, "rings", (dir / "rings.png").string(), figs[2].title, "ring", 0.0,
                    [](const PointStats& p) { return p.returns_per_ring(); });
  const std::string err = run_gnuplot(dir, script, gnuplot);
  std::string out;
  if (!err.empty()) out += "<p>Figures missing: " + html_escape(err) + "</p>\n";
  for (const Fig& f : figs) {
    const std::filesystem::path png = dir / (std::string(f.id) + ".png");
    if (!std::filesystem::exists(png) || std::filesystem::file_size(png, ec) == 0) continue;
    out += "<figure><img alt=\"" + std::string(f.id) + "\" src=\"data:image/png;base64," +
           base64_encode(read_file_if_present(png).value_or("")) + "\"><figcaption>" + f.title +
           "</figcaption></figure>\n";
  }
  std::filesystem::remove_all(dir, ec);
  return out;
}

}  // namespace

CompareTable compare_runs(const std::vector<std::filesystem::path>& run_dirs) {
  CompareTable t;
  for (const Column& c : kColumns) t.columns.emplace_back(c.name);
  for (const std::filesystem::path& dir : run_dirs) {
    const std::filesystem::path file = dir / kResultsJson, stats = dir / kPointStatsJson;
    const bool has_results = std::filesystem::exists(file);
    if (!has_results && !std::filesystem::exists(stats))
      throw ConfigError(file.string(), 0, "",
                        "no results.json (nor point_stats.json): not a finished run folder");
    std::string run = dir.filename().string();
    if (run.empty() || run == ".") run = dir.string();
    if (std::filesystem::exists(stats))
      t.point_stats.push_back({run, run_kind(dir), read_point_stats(stats)});
    if (!has_results) continue;
    const json results = read_run_results(dir);
    const json dets = at_path(results, {"detectors"});
    if (!dets.is_object()) throw ConfigError(file.string(), 0, "detectors", "missing");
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
  if (t.point_stats.empty()) return out;
  std::vector<std::vector<std::string>> st = {{std::begin(kStatsHead), std::end(kStatsHead)}};
  for (const RunPointStats& p : t.point_stats) st.push_back(stats_cells(p));
  std::vector<std::size_t> w(st[0].size(), 0);
  for (const auto& line : st)
    for (std::size_t i = 0; i < line.size(); ++i) w[i] = std::max(w[i], line[i].size());
  out += "\npoint statistics:\n";
  for (const auto& line : st) {
    for (std::size_t i = 0; i < line.size(); ++i)
      out += (i ? "  " : "") + line[i] + std::string(w[i] - line[i].size(), ' ');
    out += "\n";
  }
  return out;
}

std::string compare_html(const CompareTable& t, const std::string& gnuplot) {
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
  s += "</table>\n";
  if (!t.point_stats.empty()) {
    s += "<h2>Point statistics (sim vs real)</h2>\n<p>Per LiDAR revolution; range = |(x, y, z)| "
         "in the sensor frame; means from the histograms' bin centres.</p>\n<table>\n<tr>";
    for (const char* h : kStatsHead) s += std::string("<th>") + h + "</th>";
    s += "</tr>\n";
    for (const RunPointStats& p : t.point_stats) {
      const std::vector<std::string> c = stats_cells(p);
      s += "<tr>";
      for (std::size_t i = 0; i < c.size(); ++i)
        s += (i < 2 ? "<td class=\"l\">" : "<td>") + html_escape(c[i]) + "</td>";
      s += "</tr>\n";
    }
    s += "</table>\n" + stats_figures(t.point_stats, gnuplot);
  }
  return s + "</body></html>\n";
}

}  // namespace lb::report
