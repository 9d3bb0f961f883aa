#pragma once
// `lidarbench report DIR` and `lidarbench compare DIR1 DIR2 ... [--out FILE]`.
#include <CLI/CLI.hpp>

namespace lb::app {

void add_report_commands(CLI::App& root);

}  // namespace lb::app
