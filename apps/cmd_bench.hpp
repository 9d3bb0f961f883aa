#pragma once
// `lidarbench bench [--quick] [--json FILE]`: runs the Google Benchmark suites built next to this
// binary (bench/*_bench.cpp) and the default scenario as child processes, pinned to the cores
// each figure is defined on, and prints one table of figures with baselines side by side
// (docs/performance.md).
#include <CLI/CLI.hpp>

namespace lb::app {

void add_bench_command(CLI::App& root);  // bench

}  // namespace lb::app
