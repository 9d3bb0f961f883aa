#pragma once
// `lidarbench eval` (being written).
#include <CLI/CLI.hpp>

namespace lb::app {

void add_eval_command(CLI::App& root);

}  // namespace lb::app
