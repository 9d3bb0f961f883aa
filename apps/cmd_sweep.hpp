#pragma once
// `lidarbench sweep` (being written).
#include <CLI/CLI.hpp>

namespace lb::app {

void add_sweep_command(CLI::App& root);

}  // namespace lb::app
