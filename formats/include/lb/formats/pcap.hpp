#pragma once
// The classic libpcap file format (https://wiki.wireshark.org/Development/LibpcapFileFormat)
// and the Ethernet / IPv4 / UDP framing of LiDAR packets. Nothing here knows about LiDARs.
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <lb/core/atomic_file.hpp>
#include <optional>
#include <string>
#include <vector>

namespace lb {

constexpr std::uint32_t kPcapLinkEthernet = 1;
// Longest record accepted: a jumbo frame and then some. Longer ones are corrupt, not data.
constexpr std::uint32_t kPcapMaxRecordBytes = 262144;

struct PcapRecord {
  double time_s = 0.0;  // capture time, seconds since the Unix epoch
  std::uint32_t original_bytes = 0;
  std::vector<std::uint8_t> data;  // the captured bytes (reused between records)
};

// Reads records one at a time. Bad files (wrong magic, truncated, absurd record lengths) throw
// ConfigError naming the file and the record; nothing is allocated from an unchecked length.
class PcapReader {
 public:
  explicit PcapReader(const std::filesystem::path& path);
  // False at the clean end of the file.
  bool next(PcapRecord& record);
  std::uint32_t link_type() const { return link_type_; }
  std::size_t records_read() const { return records_; }

 private:
  std::uint32_t u32(const std::uint8_t* p) const;
  std::string path_;
  std::ifstream in_;
  std::uint64_t size_ = 0, offset_ = 0;
  bool swapped_ = false, nanoseconds_ = false;
  std::uint32_t link_type_ = 0;
  std::size_t records_ = 0;
};

// Writes an Ethernet capture atomically: nothing appears at `path` until commit().
class PcapWriter {
 public:
  explicit PcapWriter(const std::filesystem::path& path);
  void write(double time_s, const std::uint8_t* data, std::size_t size);
  void commit() { out_.commit(); }

 private:
  AtomicOfstream out_;
};

// A UDP datagram inside a captured Ethernet frame.
struct UdpView {
  std::uint16_t src_port = 0;
  std::uint16_t dst_port = 0;
  const std::uint8_t* payload = nullptr;
  std::size_t size = 0;  // payload bytes (UDP length - 8, cut to what was captured)
};

// Ethernet (optionally 802.1Q tagged) / IPv4 / UDP; nullopt for anything else or fragments.
// The UDP length is trusted over the IPv4 total length (real sensors get the latter wrong).
std::optional<UdpView> parse_udp(const std::uint8_t* frame, std::size_t size);

// An Ethernet broadcast frame carrying `payload` from `src_ip` (e.g. 192.168.1.201) by UDP.
std::vector<std::uint8_t> make_udp_frame(const std::uint8_t* payload, std::size_t size,
                                         std::uint16_t src_port, std::uint16_t dst_port,
                                         std::uint32_t src_ip = 0xC0A801C9u);

}  // namespace lb
