// The sweep's report.html: the grid, the table, and for each axis and metric a gnuplot PNG
// of the metric (mean over the other axes' points) against the axis, a line per detector.

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <lb/core/atomic_file.hpp>
#include <lb/formats/escape.hpp>
#include <lb/report/gnuplot.hpp>
#include <map>
#include <set>
#include <sstream>

#include "sweep_manifest.hpp"

namespace lb {
namespace fs = std::filesystem;
namespace {

struct Figure {
  std::string title;
  fs::path png;
};

bool numeric(const std::vector<std::string>& values) {
  for (const std::string& v : values) {
    char* end = nullptr;
    std::strtod(v.c_str(), &end);
    if (v.empty() || *end != '\0') return false;
  }
  return true;
}

std::vector<std::string> detectors(const std::vector<SweepRow>& rows) {
  std::set<std::string> s;
  for (const SweepRow& r : rows) s.insert(r.detector);
  return {s.begin(), s.end()};
}

// Metric `m` of detector `det` against axis `a`: one "position label mean" line per value.
std::string series(const SweepManifest& man, const std::vector<SweepRow>& rows, std::size_t a,
                   std::size_t m, const std::string& det, bool is_numeric) {
  std::string out;
  for (std::size_t k = 0; k < man.axes[a].values.size(); ++k) {
    const std::string& v = man.axes[a].values[k];
    double sum = 0;
    std::size_t n = 0;
    for (const SweepRow& r : rows)
      if (r.detector == det && r.values[a] == v && r.metrics[m]) sum += *r.metrics[m], ++n;
    if (n == 0) continue;
    // Data columns take double quotes (a label with a space is one column).
    std::string label = v;
    label.erase(std::remove(label.begin(), label.end(), '"'), label.end());
    out += (is_numeric ? v : std::to_string(k)) + " \"" + label + "\" " +
           report::gnuplot_number(sum / static_cast<double>(n)) + "\n";
  }
  return out;
}

std::string figure_script(const SweepManifest& man, const std::vector<SweepRow>& rows,
                          std::size_t a, std::size_t m, const fs::path& png) {
  const bool is_numeric = numeric(man.axes[a].values);
  std::ostringstream gp;
  gp << "reset\nif (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {\n  set terminal pngcairo "
        "noenhanced size 640,400 font 'Sans,10'\n} else {\n  set terminal png noenhanced size "
        "640,400\n}\n";
  gp << "set output "
     << report::gnuplot_quote(
            (png.parent_path() / ("." + png.filename().string() + ".tmp")).string())
     << "\nset title " << report::gnuplot_quote(man.metrics[m] + " vs " + man.axes[a].path)
     << "\nset grid\nset key outside right top\nset xlabel "
     << report::gnuplot_quote(man.axes[a].path) << "\nset ylabel "
     << report::gnuplot_quote(man.metrics[m]) << "\nset offsets 0.2, 0.2, 0, 0\n";
  const std::vector<std::string> dets = detectors(rows);
  std::string plot;
  for (std::size_t d = 0; d < dets.size(); ++d) {
    const std::string name = "$s" + std::to_string(d);
    gp << name << " << EOD\n" << series(man, rows, a, m, dets[d], is_numeric) << "EOD\n";
    plot += std::string(plot.empty() ? "plot " : ", ") + name + " using 1:3" +
            (is_numeric ? "" : ":xtic(2)") + " with linespoints title " +
            report::gnuplot_quote(dets[d]);
  }
  return gp.str() + plot + "\n";
}

// Runs gnuplot on the script; renames each finished PNG into place. "" or why it failed.
std::string run_gnuplot(const fs::path& script, const std::vector<Figure>& figs) {
  const std::string error =
      report::run_gnuplot_script(script, script.parent_path() / "gnuplot.log");
  for (const Figure& f : figs) {
    const fs::path tmp = f.png.parent_path() / ("." + f.png.filename().string() + ".tmp");
    std::error_code ec;
    if (fs::exists(tmp, ec)) fs::rename(tmp, f.png, ec);
  }
  return error;
}

std::string table_html(const SweepManifest& m, const std::vector<SweepRow>& rows) {
  std::ostringstream h;
  h << "<table>\n<tr><th>point</th>";
  for (const StudyAxis& a : m.axes) h << "<th>" << html_escape(a.path) << "</th>";
  h << "<th>detector</th>";
  for (const std::string& name : m.metrics) h << "<th>" << html_escape(name) << "</th>";
  h << "</tr>\n";
  for (const SweepRow& r : rows) {
    h << "<tr><td>" << r.index << "</td>";
    for (const std::string& v : r.values) h << "<td>" << html_escape(v) << "</td>";
    h << "<td>" << html_escape(r.detector) << "</td>";
    for (const auto& v : r.metrics) h << "<td>" << (v ? report::gnuplot_number(*v) : "") << "</td>";
    h << "</tr>\n";
  }
  return h.str() + "</table>\n";
}

// The metrics no point produced (a range bin the target never entered): they get no figure,
// since an empty plot is a gnuplot error that stopped the script and every figure after it.
std::vector<std::string> metrics_without_values(const SweepManifest& m,
                                                const std::vector<SweepRow>& rows) {
  std::vector<std::string> out;
  for (std::size_t k = 0; k < m.metrics.size(); ++k)
    if (std::none_of(rows.begin(), rows.end(), [&](const SweepRow& r) { return r.metrics[k]; }))
      out.push_back(m.metrics[k]);
  return out;
}

}  // namespace

fs::path write_sweep_report(const fs::path& dir, const SweepManifest& m,
                            const std::vector<SweepRow>& rows) {
  const fs::path plots = dir / "plots";
  fs::create_directories(plots);
  std::vector<Figure> figs;
  std::string script;
  const std::vector<std::string> without_values = metrics_without_values(m, rows);
  for (std::size_t a = 0; a < m.axes.size(); ++a)
    for (std::size_t k = 0; k < m.metrics.size() && !rows.empty(); ++k) {
      const fs::path png = plots / ("axis" + std::to_string(a) + "_" + m.metrics[k] + ".png");
      if (std::count(without_values.begin(), without_values.end(), m.metrics[k])) {
        std::error_code ec;
        fs::remove(png, ec);  // nor an old one from an earlier merge
        continue;
      }
      figs.push_back({m.metrics[k] + " vs " + m.axes[a].path, png});
      script += figure_script(m, rows, a, k, png);
    }
  std::string plot_error;
  if (!figs.empty()) {
    write_file_atomic(plots / "sweep.gp", script);
    plot_error = run_gnuplot(plots / "sweep.gp", figs);
  }
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>sweep " << html_escape(m.name)
    << "</title>\n<style>body{font-family:sans-serif;margin:2em}table{border-collapse:collapse}"
       "td,th{border:1px solid #ccc;padding:2px 6px;text-align:right}</style></head><body>\n"
    << "<h1>Sweep " << html_escape(m.name) << "</h1>\n<p>" << m.points << " points";
  for (const StudyAxis& a : m.axes)
    h << "; " << html_escape(a.path) << " (" << a.values.size() << ")";
  h << ". Table: <a href=\"sweep.csv\">sweep.csv</a>; each point's run folder: points/NNNN/"
       ".</p>\n";
  if (!plot_error.empty()) h << "<p><b>No figures:</b> " << html_escape(plot_error) << "</p>\n";
  if (!without_values.empty() && !rows.empty()) {
    h << "<p>No point has a value of";
    for (std::size_t i = 0; i < without_values.size(); ++i)
      h << (i ? ", " : " ") << html_escape(without_values[i]);
    h << " (no figure).</p>\n";
  }
  for (const Figure& f : figs)
    if (fs::exists(f.png))
      h << "<figure><img src=\"plots/" << html_escape(f.png.filename().string())
        << "\"><figcaption>" << html_escape(f.title)
        << " (mean over the other axes)</figcaption></figure>\n";
  h << "<h2>Table</h2>\n" << table_html(m, rows) << "</body></html>\n";
  write_file_atomic(dir / "report.html", h.str());
  return dir / "report.html";
}

}  // namespace lb
