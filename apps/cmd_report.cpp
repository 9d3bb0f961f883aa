// report: rebuild report.html from a run folder without re-simulating.
// compare: headline metrics of several run folders side by side (printed and as HTML).
#include "cmd_report.hpp"

#include <spdlog/spdlog.h>

#include <cstdio>
#include <lb/core/atomic_file.hpp>
#include <lb/core/error.hpp>
#include <lb/report/report.hpp>
#include <memory>

namespace lb::app {

namespace {

struct ReportArgs {
  std::string dir;
  std::string title;
};

struct CompareArgs {
  std::vector<std::string> dirs;
  std::string out = "compare.html";
};

void run_report(const ReportArgs& a) {
  if (!std::filesystem::is_directory(a.dir)) throw ConfigError(a.dir, 0, "DIR", "not a run folder");
  // A report needs a finished run's results (a folder of anything else was exit 1).
  if (!std::filesystem::is_regular_file(std::filesystem::path(a.dir) / "results.json"))
    throw ConfigError(a.dir, 0, "DIR", "not a run folder (no results.json)");
  report::ReportOptions opt;
  opt.title = a.title.empty() ? "lidarbench run " + std::filesystem::path(a.dir).filename().string()
                              : a.title;
  const report::ReportResult r = report::render_report(a.dir, opt);
  if (!r.plots_ok) spdlog::warn("figures incomplete: {}", r.plot_error);
  std::printf("wrote %s (%zu figures)\n", r.html.string().c_str(), r.n_plots);
}

void run_compare(const CompareArgs& a) {
  std::vector<std::filesystem::path> dirs(a.dirs.begin(), a.dirs.end());
  const report::CompareTable t = report::compare_runs(dirs);
  std::fputs(report::compare_text(t).c_str(), stdout);
  write_file_atomic(a.out, report::compare_html(t));
  std::printf("wrote %s\n", a.out.c_str());
}

}  // namespace

void add_report_commands(CLI::App& root) {
  auto report_args = std::make_shared<ReportArgs>();
  CLI::App* report =
      root.add_subcommand("report", "Rebuild report.html of a run folder from its results");
  report->add_option("DIR", report_args->dir, "run folder (holds results.json)")->required();
  report->add_option("--title", report_args->title, "page title");
  report->callback([report_args] { run_report(*report_args); });

  auto compare_args = std::make_shared<CompareArgs>();
  CLI::App* compare =
      root.add_subcommand("compare", "Compare the headline metrics of several run folders");
  compare->add_option("DIRS", compare_args->dirs, "run folders")->required()->expected(1, -1);
  compare->add_option("--out", compare_args->out, "HTML file to write (default compare.html)");
  compare->callback([compare_args] { run_compare(*compare_args); });
}

}  // namespace lb::app
