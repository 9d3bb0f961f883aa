// lidarbench export mcap RUN_DIR [-o FILE]: a run folder as a ROS 2 bag (docs/ros2.md).
#include <spdlog/spdlog.h>

#include <cstdio>
#include <lb/core/error.hpp>
#include <lb/runner/mcap_export.hpp>
#include <memory>
#include <string>

#include "commands.hpp"

namespace lb::app {
namespace {

struct ExportMcapArgs {
  std::string run_dir, out, compression = "zstd";
  double chunk_mib = 1.0;  // [MiB] uncompressed per chunk
  bool quiet = false;      // no progress line
};

void run_export_mcap(const ExportMcapArgs& a) {
  McapExportOptions o;
  o.run_dir = a.run_dir;
  o.out_file = a.out;
  o.chunk_size_bytes = static_cast<std::size_t>(a.chunk_mib * 1024 * 1024);
  if (a.compression == "zstd")
    o.compression = McapCompression::kZstd;
  else if (a.compression == "lz4")
    o.compression = McapCompression::kLz4;
  else if (a.compression == "none")
    o.compression = McapCompression::kNone;
  else
    throw ConfigError("(command line)", 0, "--compression",
                      "'" + a.compression + "': zstd, lz4 or none");
  o.progress = !a.quiet;
  const McapExportSummary s = export_mcap(o);
  if (s.frames == 0)
    spdlog::warn("{}: no clouds in the bag (the run exported no pcd or bin frames)", a.run_dir);
  std::uint64_t n = 0;
  for (const auto& [topic, count] : s.messages) n += count;
  std::printf("%zu clouds, %llu messages on %zu topics, %llu bytes -> %s\n", s.frames,
              static_cast<unsigned long long>(n), s.messages.size(),
              static_cast<unsigned long long>(s.bytes), s.out_file.string().c_str());
}

}  // namespace

void add_export_commands(CLI::App& root) {
  CLI::App* e = root.add_subcommand("export", "Export a run folder in another format");
  e->require_subcommand(1);
  auto a = std::make_shared<ExportMcapArgs>();
  CLI::App* m = e->add_subcommand(
      "mcap",
      "A run folder as a ROS 2 bag (MCAP): clouds, tf, ground truth and detections as "
      "markers, GNSS fixes (docs/ros2.md)");
  m->add_option("RUN_DIR", a->run_dir, "a finished simulated run folder")->required();
  m->add_option("-o,--out", a->out, "output file (default RUN_DIR/run.mcap)");
  m->add_option("--compression", a->compression, "chunk compression: zstd (default), lz4, none");
  m->add_option("--chunk-mib", a->chunk_mib, "uncompressed chunk size [MiB] (default 1)")
      ->check(CLI::Range(0.001, 1024.0));
  m->add_flag("--quiet", a->quiet, "No progress line");
  m->callback([a] { run_export_mcap(*a); });
}

}  // namespace lb::app
