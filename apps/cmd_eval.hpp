#pragma once
// `lidarbench eval RUN_DIR --detections DIR --name NAME [--format kitti|csv] [--out DIR2]`:
// scores an external program's detections of a simulated run's exported frames
// (docs/offline_eval.md).
#include <CLI/CLI.hpp>

namespace lb::app {

void add_eval_command(CLI::App& root);

}  // namespace lb::app
