// Figures for report.html: the paper's x_loc / y_loc over time, error against range,
// availability by phase, and bird's-eye views of a few frames.

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <lb/core/atomic_file.hpp>
#include <lb/eval/association.hpp>
#include <lb/report/gnuplot.hpp>
#include <lb/report/report_format.hpp>
#include <lb/report/report_plots.hpp>
#include <set>

namespace lb::report {

// A report renders eval's results, metrics and ground truth.
using namespace lb::eval;

namespace {

using nlohmann::json;

std::string header(const std::filesystem::path& png, const std::string& title, int w, int h) {
  const std::string size = std::to_string(w) + "," + std::to_string(h);
  return "reset\nif (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {\n  set terminal pngcairo "
         "noenhanced size " +
         size +
         " font 'Sans,10'\n} else {\n  set terminal png "
         "noenhanced size " +
         size + "\n}\nset output " +
         gnuplot_quote((png.parent_path() / ("." + png.filename().string() + ".tmp")).string()) +
         "\nset title " + gnuplot_quote(title) + "\nset grid\nset key outside right top\n";
}

std::vector<std::string> detector_names(const std::vector<FrameRow>& rows) {
  std::set<std::string> s;
  for (const FrameRow& r : rows) s.insert(r.detector);
  return {s.begin(), s.end()};
}

// A datablock named $NAME with one "a b" line per row that has both values.
template <class F>
std::string block(const std::string& name, const std::vector<FrameRow>& rows, F values) {
  std::string out = "$" + name + " << EOD\n";
  std::size_t n = 0;
  for (const FrameRow& r : rows) {
    const auto [a, b] = values(r);
    if (!a || !b) continue;
    out += gnuplot_number(*a) + " " + gnuplot_number(*b) + "\n";
    ++n;
  }
  return n ? out + "EOD\n" : std::string();
}

using Opt = std::optional<double>;

// GT, RTK and each detector's estimate of one coordinate (x or y) against time.
std::string time_plot(const Plot& p, const std::vector<FrameRow>& rows, bool x) {
  const std::vector<std::string> dets = detector_names(rows);
  std::vector<FrameRow> one;  // ground truth once per frame: the first detector's rows
  for (const FrameRow& r : rows)
    if (!dets.empty() && r.detector == dets.front()) one.push_back(r);
  std::string data, plot;
  auto add = [&](const std::string& name, const std::string& b, const std::string& style) {
    if (b.empty()) return;
    data += b;
    plot += (plot.empty() ? "plot " : ", ") + ("$" + name) + " using 1:2 " + style;
  };
  add("gt",
      block("gt", one,
            [&](const FrameRow& r) {
              return std::pair<Opt, Opt>{r.t_s, x ? r.x_gt_m : r.y_gt_m};
            }),
      "with lines lw 2 lc rgb 'black' title 'ground truth (exact)'");
  add("rtk",
      block("rtk", one,
            [&](const FrameRow& r) {
              return std::pair<Opt, Opt>{r.t_s, x ? r.x_rtk_m : r.y_rtk_m};
            }),
      "with lines dt 2 lc rgb 'gray40' title 'ground truth (RTK)'");
  for (std::size_t i = 0; i < dets.size(); ++i) {
    std::vector<FrameRow> mine;
    for (const FrameRow& r : rows)
      if (r.detector == dets[i]) mine.push_back(r);
    add("d" + std::to_string(i),
        block("d" + std::to_string(i), mine,
              [&](const FrameRow& r) {
                return std::pair<Opt, Opt>{r.t_s, x ? r.x_est_m : r.y_est_m};
              }),
        "with points pt 7 ps 0.5 lc " + std::to_string(i + 1) + " title " + gnuplot_quote(dets[i]));
  }
  if (plot.empty()) return {};
  return header(p.png, p.title, 900, 420) + data + "set xlabel 't [s]'\nset ylabel " +
         gnuplot_quote(x ? "x_loc [m] (forward)" : "y_loc [m] (left)") + "\n" + plot +
         "\nunset output\n";
}

std::string error_vs_range(const Plot& p, const std::vector<FrameRow>& rows) {
  const std::vector<std::string> dets = detector_names(rows);
  std::string out = header(p.png, p.title, 900, 700) + "set multiplot layout 2,1\n";
  bool any = false;
  for (int axis = 0; axis < 2; ++axis) {
    std::string data, plot;
    for (std::size_t i = 0; i < dets.size(); ++i) {
      std::vector<FrameRow> mine;
      for (const FrameRow& r : rows)
        if (r.detector == dets[i]) mine.push_back(r);
      const std::string name = "e" + std::to_string(axis) + "_" + std::to_string(i);
      const std::string b = block(name, mine, [&](const FrameRow& r) {
        const Opt est = axis == 0 ? r.x_est_m : r.y_est_m, gt = axis == 0 ? r.x_gt_m : r.y_gt_m;
        return std::pair<Opt, Opt>{r.range_m, est && gt ? Opt(*est - *gt) : Opt()};
      });
      if (b.empty()) continue;
      data += b;
      plot += (plot.empty() ? "plot $" : ", $") + name + " using 1:2 with points pt 7 ps 0.5 lc " +
              std::to_string(i + 1) + " title " + gnuplot_quote(dets[i]);
    }
    if (plot.empty())
      plot = "plot 0 with lines lc rgb 'gray' title 'no detections'";
    else
      any = true;
    out += data +
           (axis == 0 ? "set title 'x_loc error (estimate - exact GT)'\n"
                      : "set title 'y_loc error (estimate - exact GT)'\n") +
           "set xlabel 'target range [m]'\nset ylabel 'error [m]'\n" + plot + "\n";
  }
  return any ? out + "unset multiplot\nunset output\n" : std::string();
}

std::string availability_plot(const Plot& p, const json& results) {
  const json dets = results.value("detectors", json::object());
  std::set<std::string> phases;
  for (const auto& [name, d] : dets.items()) {
    const json by_phase = at_path(d, {"exact", "availability_by_phase"});
    if (!by_phase.is_object()) continue;
    for (const auto& [phase, v] : by_phase.items()) phases.insert(phase);
  }
  if (dets.empty() || phases.empty()) return {};
  std::string data = "$avail << EOD\n";
  for (const std::string& ph : phases) {
    data += "\"" + ph + "\"";
    for (const auto& [name, d] : dets.items()) {
      const json v = at_path(d, {"exact", "availability_by_phase", ph.c_str()});
      data += " " + (v.is_number() ? gnuplot_number(v.get<double>()) : std::string("NaN"));
    }
    data += "\n";
  }
  data += "EOD\n";
  std::string plot;
  int col = 2;
  for (const auto& [name, d] : dets.items()) {
    plot += (plot.empty() ? "plot $avail using " : ", '' using ") + std::to_string(col) +
            (col == 2 ? ":xtic(1)" : "") + " title " + gnuplot_quote(name);
    ++col;
  }
  return header(p.png, p.title, 800, 420) + data +
         "set style data histograms\nset style histogram cluster gap 1\n"
         "set style fill solid 0.8 border -1\nset yrange [0:1.05]\nset ylabel 'availability'\n" +
         plot + "\nunset output\n";
}

// Box outlines as closed polylines separated by blank lines (one gnuplot data block).
std::string boxes_block(const std::string& name, const std::vector<Box3>& boxes) {
  if (boxes.empty()) return {};
  std::string out = "$" + name + " << EOD\n";
  for (const Box3& b : boxes) {
    const auto c = bev_corners(b);
    for (int k = 0; k <= 4; ++k)
      out += gnuplot_number(c[k % 4].x()) + " " + gnuplot_number(c[k % 4].y()) + "\n";
    out += "\n";
  }
  return out + "EOD\n";
}

// The part of a BEV worth looking at: the ego, every ground-truth and detected box, a margin;
// the points beyond it are clipped. A whole revolution (100 m ahead and behind, a few metres
// across the track) in a square picture left most of it empty.
struct BevWindow {
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;  // [m], sensor frame
  int width_px = 900, height_px = 900;    // canvas, so that 1 m is as wide as it is high
};

BevWindow bev_window(const BevSnapshot& s) {
  constexpr double kMarginM = 15.0, kMinSpanXM = 60.0, kMinSpanYM = 30.0;
  BevWindow w;
  auto add = [&](const Box3& b) {
    for (const Eigen::Vector2d& c : bev_corners(b)) {
      w.x0 = std::min(w.x0, c.x()), w.x1 = std::max(w.x1, c.x());
      w.y0 = std::min(w.y0, c.y()), w.y1 = std::max(w.y1, c.y());
    }
  };
  for (const Box3& b : s.gt) add(b);
  for (const auto& [name, obs] : s.det)
    for (const Obstacle& o : obs) add(obstacle_box(o));
  auto widen = [&](double& lo, double& hi, double min_span) {
    lo -= kMarginM, hi += kMarginM;
    const double grow = std::max(0.0, min_span - (hi - lo)) / 2.0;
    lo -= grow, hi += grow;
  };
  widen(w.x0, w.x1, kMinSpanXM);
  widen(w.y0, w.y1, kMinSpanYM);
  // Title, axis labels and the key below take about 130 px of the height.
  const double plot_h = w.width_px * (w.y1 - w.y0) / (w.x1 - w.x0);
  w.height_px = static_cast<int>(std::clamp(plot_h + 130.0, 360.0, 1100.0));
  return w;
}

std::string bev_plot(const Plot& p, const BevSnapshot& s) {
  std::string data, plot;
  if (!s.points.empty()) {
    data += "$pts << EOD\n";
    for (const Eigen::Vector3f& q : s.points)
      data += gnuplot_number(q.x()) + " " + gnuplot_number(q.y()) + "\n";
    data += "EOD\n";
    plot = "plot $pts using 1:2 with points pt 7 ps 0.3 lc rgb 'gray50' title 'points'";
  }
  auto add = [&](const std::string& name, const std::vector<Box3>& b, const std::string& style) {
    const std::string blk = boxes_block(name, b);
    if (blk.empty()) return;
    data += blk;
    plot += (plot.empty() ? "plot $" : ", $") + name + " using 1:2 " + style;
  };
  add("gt", s.gt, "with lines lw 2 lc rgb 'forest-green' title 'ground truth'");
  int i = 0;
  for (const auto& [name, obs] : s.det) {
    std::vector<Box3> b;
    for (const Obstacle& o : obs) b.push_back(obstacle_box(o));
    add("det" + std::to_string(i), b,
        "with lines lw 1.5 lc " + std::to_string(i + 1) + " title " + gnuplot_quote(name));
    ++i;
  }
  // The ego sensor at the origin keeps the view anchored on the ego.
  data += "$ego << EOD\n0 0\nEOD\n";
  plot += (plot.empty() ? "plot " : ", ") +
          std::string("$ego using 1:2 with points pt 9 ps 2 lc rgb 'black' title 'ego sensor'");
  const BevWindow w = bev_window(s);
  return header(p.png, p.title, w.width_px, w.height_px) + data +
         "set size ratio -1\nset xlabel 'x [m] (forward)'\nset ylabel 'y [m] (left)'\n"
         "set key below horizontal\nset xrange [" +
         gnuplot_number(w.x0) + ":" + gnuplot_number(w.x1) + "]\nset yrange [" +
         gnuplot_number(w.y0) + ":" + gnuplot_number(w.y1) + "]\n" + plot + "\nunset output\n";
}

}  // namespace

PlotScript plot_script(const std::filesystem::path& plots_dir, const std::vector<FrameRow>& rows,
                       const json& results, const ReportData& data) {
  PlotScript out;
  auto add = [&](const std::string& id, const std::string& title, auto make) {
    Plot p{id, title, plots_dir / (id + ".png")};
    const std::string text = make(p);
    if (text.empty()) return;
    out.text += text;
    out.plots.push_back(p);
  };
  add("x_loc_time", "x_loc over time: ground truth and detectors",
      [&](const Plot& p) { return time_plot(p, rows, true); });
  add("y_loc_time", "y_loc over time: ground truth and detectors",
      [&](const Plot& p) { return time_plot(p, rows, false); });
  add("error_vs_range", "Target position error against range",
      [&](const Plot& p) { return error_vs_range(p, rows); });
  add("availability_by_phase", "Availability by phase (exact GT)",
      [&](const Plot& p) { return availability_plot(p, results); });
  for (std::size_t i = 0; i < data.bev.size(); ++i)
    add("bev_" + std::to_string(i),
        "Bird's-eye view at t = " + gnuplot_number(data.bev[i].t_s) + " s",
        [&](const Plot& p) { return bev_plot(p, data.bev[i]); });
  return out;
}

PlotSet make_plots(const std::filesystem::path& plots_dir, const std::vector<FrameRow>& rows,
                   const json& results, const ReportData& data, const std::string& gnuplot) {
  PlotSet set;
  const PlotScript script = plot_script(plots_dir, rows, results, data);
  if (script.plots.empty()) return set;
  std::filesystem::create_directories(plots_dir);
  const std::filesystem::path gp = plots_dir / "plots.gp";
  write_file_atomic(gp, script.text);
  set.error = run_gnuplot_script(gp, plots_dir / "gnuplot.log", gnuplot);
  set.ok = set.error.empty();
  for (const Plot& p : script.plots) {
    const auto tmp = p.png.parent_path() / ("." + p.png.filename().string() + ".tmp");
    std::error_code ec;
    if (!std::filesystem::exists(tmp) || std::filesystem::file_size(tmp, ec) == 0) continue;
    std::filesystem::rename(tmp, p.png, ec);
    if (!ec) set.plots.push_back(p);
  }
  return set;
}

}  // namespace lb::report
