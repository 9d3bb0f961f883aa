#pragma once
// lidarbench detect: a registered detector over recorded point clouds (.pcap, .pcd, KITTI .bin
// and folders of them), optionally scored against KITTI labels (docs/replay.md).
#include <CLI/CLI.hpp>

namespace lb::app {

void add_detect_command(CLI::App& root);

}  // namespace lb::app
