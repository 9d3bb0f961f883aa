// lidarbench pcap to-pcd: a VLP-16 capture (real or written by the bench) to one PCD per full
// revolution.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <lb/core/error.hpp>
#include <lb/formats/cloud_io.hpp>
#include <lb/sensors/lidar_spec.hpp>
#include <lb/sensors/vlp16_pcap.hpp>
#include <memory>
#include <string>

#include "commands.hpp"

namespace lb::app {
namespace {

struct ToPcdArgs {
  std::string capture;
  std::string out_dir;
  bool include_partial = false;
};

void run_to_pcd(const ToPcdArgs& a) {
  Vlp16ReadOptions options;
  options.include_partial = a.include_partial;
  std::error_code ec;
  // As `detect`: never mix these frames with another capture's (refused before reading).
  if (std::filesystem::exists(a.out_dir, ec) &&
      !(std::filesystem::is_directory(a.out_dir, ec) && std::filesystem::is_empty(a.out_dir, ec)))
    throw ConfigError(a.out_dir, 0, "--out", "exists and is not an empty folder");
  const Vlp16Capture cap = read_vlp16_pcap(a.capture, options);
  if (cap.data_packets == 0)
    throw ConfigError(a.capture, 0, "",
                      "no valid VLP-16 data packet (" + std::to_string(cap.skipped_packets) +
                          " skipped, " + std::to_string(cap.position_packets) +
                          " position packets): nothing to decode");
  std::filesystem::create_directories(a.out_dir, ec);
  if (ec) throw RuntimeError("cannot create " + a.out_dir + ": " + ec.message());
  // Only what a capture holds: no ground-truth labels; the laser id beside the ring.
  PcdFields fields;
  fields.ground_truth = false;
  for (int laser : lasers_of_rings(vlp16_spec()))
    fields.laser_of_ring.push_back(static_cast<std::uint16_t>(laser));
  for (const LidarFrame& f : cap.frames) {
    char name[32];
    std::snprintf(name, sizeof name, "%06llu.pcd", static_cast<unsigned long long>(f.index));
    write_pcd(f, std::filesystem::path(a.out_dir) / name, fields);
  }
  std::printf("%zu frames (%s return) from %zu data packets, %zu position packets -> %s\n",
              cap.frames.size(), to_string(cap.return_mode), cap.data_packets, cap.position_packets,
              a.out_dir.c_str());
}

}  // namespace

void add_pcap_commands(CLI::App& root) {
  CLI::App* pcap = root.add_subcommand("pcap", "VLP-16 packet captures (.pcap)");
  pcap->require_subcommand(1);
  auto args = std::make_shared<ToPcdArgs>();
  CLI::App* to_pcd = pcap->add_subcommand(
      "to-pcd",
      "Decode a VLP-16 capture into one PCD per full revolution (x y z intensity ring "
      "time laser_id; strongest, last or dual return)");
  to_pcd->add_option("capture", args->capture, "the .pcap file")
      ->required()
      ->check(CLI::ExistingFile);
  to_pcd->add_option("--out", args->out_dir, "output folder (created; NNNNNN.pcd)")->required();
  to_pcd->add_flag("--include-partial", args->include_partial,
                   "also write the cut-off revolutions at the capture's start and end");
  to_pcd->callback([args] { run_to_pcd(*args); });
}

}  // namespace lb::app
