#pragma once
// lidarbench dataset --config FILE --out DIR: synthetic KITTI-layout training data with Apollo
// BEV targets (docs/dataset.md).
#include <CLI/CLI.hpp>

namespace lb::app {

void add_dataset_command(CLI::App& root);

}  // namespace lb::app
