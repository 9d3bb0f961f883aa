#pragma once
// report.html: a self-contained page (PNGs embedded as base64 data URIs, copies in plots/)
// rebuilt from a run folder's results.json, per_frame.csv and report_data.json; and the
// side-by-side comparison of several run folders.
#include <filesystem>
#include <lb/eval/metrics.hpp>
#include <lb/eval/point_stats.hpp>
#include <lb/eval/results.hpp>
#include <lb/report/report_plots.hpp>
#include <optional>
#include <string>
#include <vector>

namespace lb::report {

struct ReportOptions {
  std::string title = "lidarbench run";
  std::string gnuplot = "gnuplot";  // executable, looked up on PATH
};

struct ReportResult {
  std::filesystem::path html;
  std::size_t n_plots = 0;
  bool plots_ok = true;    // false when gnuplot is missing or failed (tables are still written)
  std::string plot_error;  // why
};

// The page itself, from already-loaded inputs; plot PNGs are read from plots and embedded.
std::string report_html(const nlohmann::json& results, const eval::ReportData& data,
                        const std::vector<Plot>& plots, const std::string& title,
                        const std::string& plot_error);

// The section "The paper's findings" from results.json's `paper_findings` ("" without them).
std::string findings_table(const nlohmann::json& results);

// Reads run_dir/results.json (required), per_frame.csv and report_data.json (optional), draws
// run_dir/plots/*.png and writes run_dir/report.html atomically.
ReportResult render_report(const std::filesystem::path& run_dir, const ReportOptions& opt = {});

// For the runner: write_eval_outputs() and then render_report().
ReportResult write_run_report(const std::filesystem::path& run_dir, const eval::RunMetrics& m,
                              const std::vector<eval::FrameRow>& rows, const eval::ReportData& data,
                              const ReportOptions& opt = {});

// Headline metrics of several runs, one row per (run, detector).
struct CompareRow {
  std::string run, detector;
  std::vector<std::optional<double>> values;  // in CompareTable::columns order
};
// Point statistics of one run folder (point_stats.json), for sim vs real (issue 13).
struct RunPointStats {
  std::string run;
  std::string kind;  // "sim" (lidarbench run), "replay" (lidarbench detect) or "run"
  eval::PointStats stats;
};
struct CompareTable {
  std::vector<std::string> columns;
  std::vector<CompareRow> rows;
  std::vector<RunPointStats> point_stats;  // runs that have a point_stats.json
};

// Reads DIR/results.json and DIR/point_stats.json of each run; a folder needs at least one of
// them (a `detect` replay without labels has only point statistics). ConfigError when a
// folder has neither or one is malformed.
CompareTable compare_runs(const std::vector<std::filesystem::path>& run_dirs);
std::string compare_text(const CompareTable& t);
// The page: metrics table, point-statistics table and, for the runs with statistics,
// overlaid histograms (range, intensity, returns per ring; per revolution) drawn by gnuplot
// in a temporary folder and embedded; without gnuplot the page says why figures are missing.
std::string compare_html(const CompareTable& t, const std::string& gnuplot = "gnuplot");

}  // namespace lb::report
