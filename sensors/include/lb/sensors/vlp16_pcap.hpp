#pragma once
// VLP-16 packet captures: LidarFrames to a .pcap of data packets as the sensor sends them, and
// a .pcap (real or written) back to LidarFrames, one per full revolution.
#include <cstdint>
#include <filesystem>
#include <lb/core/types.hpp>
#include <lb/formats/pcap.hpp>
#include <lb/formats/vlp16_packet.hpp>
#include <lb/sensors/lidar_scanner.hpp>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace lb {

// The packets' return-mode byte of the scanner's ReturnMode (0x37 strongest, 0x38 last, 0x39
// dual), here and not in formats/: ReturnMode is the sensor model's.
std::uint8_t vlp16_mode_byte(ReturnMode m);
std::optional<ReturnMode> vlp16_mode_from_byte(std::uint8_t b);

// Writes frames of a Velodyne-packet model (VLP-16; 32-laser models one sequence per block) as
// UDP data packets to port 2368: 12 blocks of 2 sequences (single return, one packet every
// 1327.104 us at any rotation rate) or 6 block pairs (dual: last, then strongest, same azimuth).
// Frames must come in time order, not deskewed (points in the sensor frame at firing time).
class Vlp16PcapWriter {
 public:
  // `epoch_unix_s`: the Unix time of simulation time 0 (pcap record times, timestamps).
  Vlp16PcapWriter(const std::filesystem::path& path, const LidarConfig& config,
                  double epoch_unix_s = 0.0);
  ~Vlp16PcapWriter();
  void write_frame(const LidarFrame& frame);
  // Pads the last packet with empty firings, writes it and commits the file atomically.
  void close();
  std::size_t packets_written() const { return packets_; }

 private:
  struct Sequence;
  void push(const Sequence& s);
  void emit_packet();

  LidarConfig config_;
  double epoch_unix_s_;
  PcapWriter pcap_;
  std::vector<Sequence> pending_;
  std::size_t packets_ = 0;
  bool closed_ = false;
};

struct Vlp16ReadOptions {
  bool include_partial = false;  // also the cut-off revolutions at the capture's start and end
  bool keep_nmea = true;         // keep the NMEA sentences of position packets (port 8308)
};

struct Vlp16Capture {
  std::vector<LidarFrame> frames;      // full revolutions, split where the azimuth wraps
  std::vector<std::string> nmea;       // from position packets, in capture order
  std::vector<double> packet_times_s;  // capture times of the data packets [s, Unix]
  std::size_t data_packets = 0;
  std::size_t position_packets = 0;
  std::size_t skipped_packets = 0;  // other traffic, malformed payloads
  std::uint8_t product_id = 0;      // of the first data packet
  ReturnMode return_mode = ReturnMode::kStrongest;
  std::vector<std::string> warnings;  // each said once (also logged)
};

// Decodes a capture with the VLP-16 layout (laser table from `spec`). A product byte other than
// 0x22 is tolerated with a warning (real HDL-32E-labelled VLP-16s say 0x21). Bad files throw
// ConfigError (see PcapReader).
Vlp16Capture read_vlp16_pcap(const std::filesystem::path& path,
                             const Vlp16ReadOptions& options = {},
                             const LidarSpec& spec = vlp16_spec());

}  // namespace lb
