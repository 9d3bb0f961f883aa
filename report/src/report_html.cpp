// report.html: tables beside the paper's values, the figures, and the run's configuration.
#include <cmath>
#include <fstream>
#include <lb/core/atomic_file.hpp>
#include <lb/core/error.hpp>
#include <lb/core/read_file.hpp>
#include <lb/report/report.hpp>
#include <lb/report/report_format.hpp>
#include <sstream>

namespace lb::report {

// A report renders eval's results, metrics and ground truth.
using namespace lb::eval;

using nlohmann::json;

namespace {

// The paper's results (dimension table and x_loc offsets against RTK ground truth).
struct PaperRow {
  const char* prefix;  // detectors whose name starts with this are compared with the row
  double e_l, sigma_l, e_w, sigma_w, x_mean, x_std;
  const char* note;
};
const PaperRow kPaper[] = {
    {"geometric", 4.03, 1.7, 2.12, 0.37, -2.09, 1.25, ""},
    {"fcnn", 4.48, 0.6, 2.25, 0.23, 1.77, 0.54, "no detections while following"},
};

const PaperRow* paper_row(const std::string& detector) {
  for (const PaperRow& r : kPaper)
    if (detector.rfind(r.prefix, 0) == 0) return &r;
  return nullptr;
}

const char* kStyle =
    "<style>body{font-family:sans-serif;margin:2em;max-width:1200px}"
    "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #bbb;padding:3px 8px;"
    "text-align:right}th{background:#eee}td.l,th.l{text-align:left}.paper{color:#1a5fb4}"
    "img{max-width:100%;border:1px solid #ddd}pre{background:#f6f6f6;padding:1em;"
    "overflow:auto}figure{margin:1em 0}</style>";

std::string th(const std::vector<std::string>& cols) {
  std::string s = "<tr>";
  for (const std::string& c : cols) s += "<th>" + html_escape(c) + "</th>";
  return s + "</tr>\n";
}

std::string td(const std::string& v, const char* cls = nullptr) {
  return cls ? "<td class=\"" + std::string(cls) + "\">" + v + "</td>" : "<td>" + v + "</td>";
}

// Precision and recall come from the ROI figures when the run has them (docs/evaluation.md):
// outside the drivable area a detection is neither a vehicle nor a false one.
bool has_roi(const json& dets) {
  for (const auto& [name, d] : dets.items())
    if (at_path(d, {"exact", "roi"}).is_object()) return true;
  return false;
}

std::string headline_table(const json& dets) {
  const bool roi = has_roi(dets);
  std::string s = "<h2>Headline metrics</h2><p>" +
                  std::string(roi ? "Precision and recall inside the track ROI (road, kerbs and "
                                    "a margin); the PR table has both."
                                  : "Precision and recall over every detection (no ROI).") +
                  "</p><table>\n" +
                  th({"detector", "GT", "frames", "availability", "x_loc mean [m]", "x_loc σ [m]",
                      "y_loc mean [m]", "y_loc σ [m]", roi ? "precision (ROI)" : "precision",
                      roi ? "recall (ROI)" : "recall", "static detections", "frame ms median",
                      "frame ms p95", "failed frames"});
  for (const auto& [name, d] : dets.items())
    for (const char* src : {"exact", "rtk"}) {
      json m = at_path(d, {src});
      if (roi && at_path(m, {"roi"}).is_object()) m.update(json(m["roi"]));  // ROI counts
      s += "<tr>" + td(html_escape(name), "l") + td(src, "l") +
           td(cell(at_path(m, {"frames"}), 0)) + td(cell(at_path(m, {"availability"}), 3)) +
           td(cell(at_path(m, {"x_loc", "mean_offset_m"}))) +
           td(cell(at_path(m, {"x_loc", "std_m"}))) +
           td(cell(at_path(m, {"y_loc", "mean_offset_m"}))) +
           td(cell(at_path(m, {"y_loc", "std_m"}))) + td(cell(at_path(m, {"precision"}), 3)) +
           td(cell(at_path(m, {"recall"}), 3)) +
           td(static_detections_text(at_path(m, {"static_detections"})), "l") +
           td(cell(at_path(m, {"frame_ms", "median"}), 1)) +
           td(cell(at_path(m, {"frame_ms", "p95"}), 1)) +
           td(cell(at_path(d, {"failed_frames"}), 0)) + "</tr>\n";
    }
  return s + "</table>\n";
}

std::string paper_table(const json& dets) {
  std::string s =
      "<h2>Dimensions and offsets beside the paper</h2><p>Simulated values; the paper's in "
      "<span class=\"paper\">blue</span> (its ground truth is RTK-GNSS).</p><table>\n" +
      th({"detector", "GT", "E[l] [m]", "σ_l [m]", "E[w] [m]", "σ_w [m]", "x_loc mean [m]",
          "x_loc σ [m]", "availability following", "paper note"});
  auto paper = [](std::optional<double> v) { return "<td class=\"paper\">" + cell(v) + "</td>"; };
  for (const auto& [name, d] : dets.items()) {
    const PaperRow* p = paper_row(name);
    for (const char* src : {"exact", "rtk"}) {
      const json m = at_path(d, {src});
      s += "<tr>" + td(html_escape(name), "l") + td(src, "l") +
           td(cell(at_path(m, {"length", "mean_m"}))) + td(cell(at_path(m, {"length", "std_m"}))) +
           td(cell(at_path(m, {"width", "mean_m"}))) + td(cell(at_path(m, {"width", "std_m"}))) +
           td(cell(at_path(m, {"x_loc", "mean_offset_m"}))) +
           td(cell(at_path(m, {"x_loc", "std_m"}))) +
           td(cell(at_path(m, {"availability_by_phase", "following"}), 3)) + td("", "l") +
           "</tr>\n";
    }
    if (!p) continue;
    s += "<tr class=\"paper\">" + td(html_escape(name), "l") + td("paper", "l") + paper(p->e_l) +
         paper(p->sigma_l) + paper(p->e_w) + paper(p->sigma_w) + paper(p->x_mean) +
         paper(p->x_std) + paper(std::nullopt) + "<td class=\"l paper\">" + p->note +
         "</td></tr>\n";
  }
  return s + "</table>\n";
}

std::string target_rows(const std::string& label, const json& m) {
  return "<tr>" + td(html_escape(label), "l") + td(cell(at_path(m, {"frames"}), 0)) +
         td(cell(at_path(m, {"availability"}), 3)) +
         td(cell(at_path(m, {"x_loc", "mean_offset_m"}))) +
         td(cell(at_path(m, {"x_loc", "std_m"}))) +
         td(cell(at_path(m, {"y_loc", "mean_offset_m"}))) +
         td(cell(at_path(m, {"y_loc", "std_m"}))) + td(cell(at_path(m, {"length", "mean_m"}))) +
         td(cell(at_path(m, {"width", "mean_m"}))) + "</tr>\n";
}

std::string breakdown_tables(const json& dets) {
  const std::vector<std::string> cols = {"",           "frames",  "availability",
                                         "x_loc mean", "x_loc σ", "y_loc mean",
                                         "y_loc σ",    "E[l]",    "E[w]"};
  std::string s = "<h2>By phase and by range (exact GT)</h2>\n";
  for (const auto& [name, d] : dets.items()) {
    const json m = at_path(d, {"exact"});
    s += "<h3>" + html_escape(name) + "</h3><table>\n" + th(cols);
    const json phases = at_path(m, {"by_phase"}), bins = at_path(m, {"by_range"});
    if (phases.is_object())
      for (const auto& [phase, t] : phases.items()) s += target_rows("phase " + phase, t);
    if (bins.is_array())
      for (const json& b : bins)
        s += target_rows(
            cell(at_path(b, {"min_m"}), 0) + "–" + cell(at_path(b, {"max_m"}), 0) + " m", b);
    s += "</table>\n";
  }
  return s;
}

std::string pr_table(const json& dets) {
  std::string s =
      "<h3>Precision, recall, AP (all actors; ROI: inside the track ROI)</h3><table>\n" +
      th({"detector", "GT", "scope", "criterion", "TP", "FP", "FN", "precision", "recall", "AP"});
  for (const auto& [name, d] : dets.items())
    for (const char* src : {"exact", "rtk"})
      for (const char* scope : {"all", "ROI"}) {
        const json pr = scope[0] == 'a' ? at_path(d, {src, "pr"}) : at_path(d, {src, "roi", "pr"});
        if (!pr.is_object()) continue;
        for (const auto& [crit, p] : pr.items())
          s += "<tr>" + td(html_escape(name), "l") + td(src, "l") + td(scope, "l") +
               td(html_escape(crit), "l") + td(cell(at_path(p, {"tp"}), 0)) +
               td(cell(at_path(p, {"fp"}), 0)) + td(cell(at_path(p, {"fn"}), 0)) +
               td(cell(at_path(p, {"precision"}), 3)) + td(cell(at_path(p, {"recall"}), 3)) +
               td(cell(at_path(p, {"ap"}), 3)) + "</tr>\n";
      }
  return s + "</table>\n";
}

std::string latency_table(const json& dets) {
  std::string s = "<h3>Latency per stage [ms]</h3><table>\n" +
                  th({"detector", "stage", "median", "p95", "mean", "n"});
  for (const auto& [name, d] : dets.items()) {
    json stages = at_path(d, {"exact", "stage_ms"});
    if (!stages.is_object()) stages = json::object();
    stages["(whole frame)"] = at_path(d, {"exact", "frame_ms"});
    for (const auto& [stage, l] : stages.items())
      s += "<tr>" + td(html_escape(name), "l") + td(html_escape(stage), "l") +
           td(cell(at_path(l, {"median"}))) + td(cell(at_path(l, {"p95"}))) +
           td(cell(at_path(l, {"mean"}))) + td(cell(at_path(l, {"n"}), 0)) + "</tr>\n";
  }
  return s + "</table>\n";
}

std::string yaw_table(const json& dets) {
  std::string s =
      "<h3>Heading and tracking (exact GT)</h3><table>\n" +
      th({"detector", "yaw error mean [°]", "yaw error σ [°]", "n", "target id switches", "MOTA",
          "MOTP [m]", "IDF1", "id switches / 100 frames", "fragmentations"});
  const double deg = 180.0 / M_PI;
  for (const auto& [name, d] : dets.items()) {
    const json y = at_path(d, {"exact", "yaw_error"});
    auto in_deg = [&](const char* k) {
      const json v = at_path(y, {k});
      return v.is_number() ? json(v.get<double>() * deg) : json(nullptr);
    };
    s += "<tr>" + td(html_escape(name), "l") + td(cell(in_deg("mean_offset_rad"))) +
         td(cell(in_deg("std_rad"))) + td(cell(at_path(y, {"n"}), 0)) +
         td(cell(at_path(d, {"exact", "id_switches"}), 0));
    const json t = at_path(d, {"exact", "tracking"});  // null: no track ids
    s += td(cell(at_path(t, {"mota"}), 3)) + td(cell(at_path(t, {"motp_m"}), 2)) +
         td(cell(at_path(t, {"idf1"}), 3)) +
         td(cell(at_path(t, {"id_switches_per_100_frames"}), 2)) +
         td(cell(at_path(t, {"fragmentations"}), 0)) + "</tr>\n";
  }
  return s + "</table>\n";
}

std::string rtk_table(const json& dets, const json& results) {
  std::string s =
      "<h3>RTK ground-truth error decomposition [m]</h3><p>RTK GT − exact GT (lever "
      "arm and GNSS noise) over the run: x mean " +
      cell(at_path(results, {"rtk_error", "x", "mean_offset_m"}), 3) + ", σ " +
      cell(at_path(results, {"rtk_error", "x", "std_m"}), 3) + "; y mean " +
      cell(at_path(results, {"rtk_error", "y", "mean_offset_m"}), 3) + ", σ " +
      cell(at_path(results, {"rtk_error", "y", "std_m"}), 3) + "; horizontal RMS " +
      cell(at_path(results, {"rtk_error", "horizontal_rms_m"}), 3) + ".</p><table>\n" +
      th({"detector", "term", "x mean", "x σ", "y mean", "y σ", "n"});
  for (const auto& [name, d] : dets.items())
    for (const char* term : {"det_minus_exact", "rtk_minus_exact", "det_minus_rtk"}) {
      const json t = at_path(d, {"rtk_decomposition", term});
      s += "<tr>" + td(html_escape(name), "l") + td(term, "l") +
           td(cell(at_path(t, {"x", "mean_offset_m"}), 3)) +
           td(cell(at_path(t, {"x", "std_m"}), 3)) +
           td(cell(at_path(t, {"y", "mean_offset_m"}), 3)) +
           td(cell(at_path(t, {"y", "std_m"}), 3)) + td(cell(at_path(t, {"x", "n"}), 0)) +
           "</tr>\n";
    }
  return s + "</table>\n";
}

std::string extras_tables(const json& dets, const json& results) {
  return "<h2>Beyond the paper</h2>" + pr_table(dets) + latency_table(dets) + yaw_table(dets) +
         rtk_table(dets, results);
}

std::string figures(const std::vector<Plot>& plots, const std::string& plot_error) {
  std::string s = "<h2>Figures</h2>\n";
  if (!plot_error.empty()) s += "<p><b>Figures incomplete:</b> " + html_escape(plot_error) + "</p>";
  if (plots.empty()) s += "<p>No figures (no frames with detectors or snapshots).</p>\n";
  for (const Plot& p : plots)
    s += "<figure><img alt=\"" + html_escape(p.id) + "\" src=\"data:image/png;base64," +
         base64_encode(read_file_if_present(p.png).value_or("")) + "\"><figcaption>" +
         html_escape(p.title) + " (plots/" + html_escape(p.png.filename().string()) +
         ")</figcaption></figure>\n";
  return s;
}

}  // namespace

std::string report_html(const json& results, const ReportData& data, const std::vector<Plot>& plots,
                        const std::string& title, const std::string& plot_error) {
  json dets = at_path(results, {"detectors"});
  if (!dets.is_object()) dets = json::object();
  std::string s =
      "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" + html_escape(title) +
      "</title>" + kStyle + "</head><body>\n<h1>" + html_escape(title) +
      "</h1>\n<p>Frames: " + cell(at_path(results, {"frames"}), 0) +
      "; with the target: " + cell(at_path(results, {"frames_with_target"}), 0) +
      "; with RTK: " + cell(at_path(results, {"frames_with_rtk"}), 0) +
      "; detectors: " + std::to_string(dets.size()) + ". Association gate " +
      cell(at_path(results, {"config", "gate_m"}), 1) +
      " m (docs/evaluation.md). Warm-up: " + cell(at_path(results, {"warmup", "frames"}), 0) +
      " frames (" + cell(at_path(results, {"warmup", "s"}), 2) +
      " s, the trackers' confirmation) not scored; latency counts them.</p>\n";
  if (dets.empty()) s += "<p>No detector ran in this run.</p>\n";
  s += headline_table(dets) + findings_table(results) + paper_table(dets) + breakdown_tables(dets) +
       extras_tables(dets, results) + figures(plots, plot_error);
  s += "<h2>Configuration</h2><pre>" +
       html_escape(data.config_text.empty() ? "(not recorded)" : data.config_text) +
       "</pre>\n</body></html>\n";
  return s;
}

ReportResult render_report(const std::filesystem::path& run_dir, const ReportOptions& opt) {
  const json results = read_run_results(run_dir);
  std::vector<FrameRow> rows;
  if (std::filesystem::exists(run_dir / kPerFrameCsv))
    rows = read_per_frame_csv(run_dir / kPerFrameCsv);
  ReportData data;
  if (std::filesystem::exists(run_dir / kReportDataJson))
    data = read_report_data(run_dir / kReportDataJson);
  const PlotSet plots = make_plots(run_dir / "plots", rows, results, data, opt.gnuplot);
  ReportResult r;
  r.html = run_dir / "report.html";
  r.n_plots = plots.plots.size();
  r.plots_ok = plots.ok;
  r.plot_error = plots.error;
  write_file_atomic(r.html, report_html(results, data, plots.plots, opt.title, plots.error));
  return r;
}

ReportResult write_run_report(const std::filesystem::path& run_dir, const RunMetrics& m,
                              const std::vector<FrameRow>& rows, const ReportData& data,
                              const ReportOptions& opt) {
  write_eval_outputs(run_dir, m, rows, data);
  return render_report(run_dir, opt);
}

}  // namespace lb::report
