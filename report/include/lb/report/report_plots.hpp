#pragma once
// The report's figures, drawn by gnuplot (a subprocess fed a generated script; PNG output via
// the pngcairo terminal, or png where cairo is missing).
#include <filesystem>
#include <lb/eval/metrics.hpp>
#include <lb/eval/results.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace lb::report {

struct Plot {
  std::string id;     // e.g. "x_loc_time", "bev_0"
  std::string title;  // caption in the report
  std::filesystem::path png;
};

struct PlotSet {
  std::vector<Plot> plots;  // only those that were drawn
  bool ok = true;           // false when gnuplot is missing or failed
  std::string error;        // why, for the report and the log
};

// The gnuplot script that draws every figure into plots_dir (outputs under temporary names
// ".ID.png.tmp"); also returns the figures it will draw.
struct PlotScript {
  std::string text;
  std::vector<Plot> plots;
};
PlotScript plot_script(const std::filesystem::path& plots_dir,
                       const std::vector<eval::FrameRow>& rows, const nlohmann::json& results,
                       const eval::ReportData& data);

// Writes the script to plots_dir/plots.gp, runs `gnuplot` on it (log in plots_dir/gnuplot.log)
// and renames each finished PNG into place.
PlotSet make_plots(const std::filesystem::path& plots_dir, const std::vector<eval::FrameRow>& rows,
                   const nlohmann::json& results, const eval::ReportData& data,
                   const std::string& gnuplot = "gnuplot");

}  // namespace lb::report
