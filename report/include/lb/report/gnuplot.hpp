#pragma once
// One gnuplot run for the reports (run, compare and sweep pages all draw their figures so).
#include <filesystem>
#include <string>

namespace lb::report {

// Runs `gnuplot script` (gnuplot found on PATH unless it is a path) with its stdout and stderr
// in `log`, and waits. Returns "" on success, else one line: "cannot run G: why" or
// "G failed; see LOG".
// A gnuplot single-quoted string: a quote inside is written twice.
std::string gnuplot_quote(const std::string& text);
// A number as a script writes it (%.6g).
std::string gnuplot_number(double v);

std::string run_gnuplot_script(const std::filesystem::path& script,
                               const std::filesystem::path& log,
                               const std::string& gnuplot = "gnuplot");

}  // namespace lb::report
