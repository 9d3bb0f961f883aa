#pragma once
// `lidarbench ci DIR_OR_FILES... [--jobs N] [--out DIR] [--timeout S]` (docs/scenario_ci.md).
#include <CLI/CLI.hpp>

namespace lb::app {

void add_ci_command(CLI::App& root);

}  // namespace lb::app
