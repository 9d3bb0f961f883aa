#include <algorithm>
#include <cmath>
#include <cstdio>
#include <lb/core/error.hpp>
#include <lb/formats/pcap.hpp>

namespace lb {
namespace {

std::uint16_t be16(const std::uint8_t* p) { return std::uint16_t(p[0] << 8 | p[1]); }

void put_le32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = std::uint8_t(v >> (8 * i));
}

void put_be16(std::uint8_t* p, std::uint16_t v) {
  p[0] = std::uint8_t(v >> 8);
  p[1] = std::uint8_t(v);
}

}  // namespace

PcapReader::PcapReader(const std::filesystem::path& path) : path_(path.string()) {
  // A FIFO or device would block the open (or the reads) forever: captures are files.
  std::error_code kind;
  if (std::filesystem::exists(path, kind) && !std::filesystem::is_regular_file(path, kind))
    throw ConfigError(path_, 0, "", "not a regular file (a capture is read from a file)");
  in_.open(path, std::ios::binary);
  if (!in_) throw ConfigError(path_, 0, "", "cannot open the capture");
  std::error_code ec;
  size_ = std::filesystem::file_size(path, ec);
  if (ec) throw ConfigError(path_, 0, "", "cannot read the capture's size");
  std::uint8_t h[24];
  if (size_ < 24 || !in_.read(reinterpret_cast<char*>(h), 24))
    throw ConfigError(path_, 0, "", "not a pcap file: shorter than its 24-byte header");
  const std::uint32_t magic =
      std::uint32_t(h[0]) | h[1] << 8 | h[2] << 16 | std::uint32_t(h[3]) << 24;
  if (magic == 0xA1B2C3D4u || magic == 0xA1B23C4Du) {
    swapped_ = false;
  } else if (magic == 0xD4C3B2A1u || magic == 0x4D3CB2A1u) {
    swapped_ = true;
  } else if (magic == 0x0A0D0D0Au) {
    throw ConfigError(path_, 0, "", "pcapng is not supported: convert it (editcap -F pcap)");
  } else {
    char buf[16];
    std::snprintf(buf, sizeof buf, "0x%08X", magic);
    throw ConfigError(path_, 0, "", std::string("not a pcap file (magic ") + buf + ")");
  }
  nanoseconds_ = magic == 0xA1B23C4Du || magic == 0x4D3CB2A1u;
  link_type_ = u32(h + 20) & 0x0FFFFFFFu;
  offset_ = 24;
}

std::uint32_t PcapReader::u32(const std::uint8_t* p) const {
  return swapped_ ? (std::uint32_t(p[0]) << 24 | p[1] << 16 | p[2] << 8 | p[3])
                  : (std::uint32_t(p[3]) << 24 | p[2] << 16 | p[1] << 8 | p[0]);
}

bool PcapReader::next(PcapRecord& record) {
  if (offset_ == size_) return false;
  const std::string where = "record " + std::to_string(records_ + 1);
  std::uint8_t h[16];
  if (size_ - offset_ < 16 || !in_.read(reinterpret_cast<char*>(h), 16))
    throw ConfigError(path_, 0, where, "truncated capture: the record header is cut off");
  const std::uint32_t incl = u32(h + 8);
  if (incl > kPcapMaxRecordBytes)
    throw ConfigError(path_, 0, where,
                      "record length " + std::to_string(incl) + " bytes is absurd (corrupt file)");
  if (size_ - offset_ - 16 < incl)
    throw ConfigError(path_, 0, where,
                      "truncated capture: the record needs " + std::to_string(incl) + " bytes, " +
                          std::to_string(size_ - offset_ - 16) + " are left");
  record.data.resize(incl);
  if (incl > 0 && !in_.read(reinterpret_cast<char*>(record.data.data()), incl))
    throw ConfigError(path_, 0, where, "read error");
  record.time_s = double(u32(h)) + double(u32(h + 4)) * (nanoseconds_ ? 1e-9 : 1e-6);
  record.original_bytes = u32(h + 12);
  offset_ += 16 + incl;
  ++records_;
  return true;
}

PcapWriter::PcapWriter(const std::filesystem::path& path) : out_(path, true) {
  std::uint8_t h[24] = {};
  put_le32(h, 0xA1B2C3D4u);
  h[4] = 2;  // version 2.4
  h[6] = 4;
  put_le32(h + 16, 65535);  // snapshot length
  put_le32(h + 20, kPcapLinkEthernet);
  out_.stream().write(reinterpret_cast<const char*>(h), 24);
}

void PcapWriter::write(double time_s, const std::uint8_t* data, std::size_t size) {
  std::uint8_t h[16];
  double sec = std::floor(time_s);
  auto usec = static_cast<std::uint32_t>(std::llround((time_s - sec) * 1e6));
  if (usec >= 1000000u) {
    usec -= 1000000u;
    sec += 1.0;
  }
  put_le32(h, static_cast<std::uint32_t>(sec));
  put_le32(h + 4, usec);
  put_le32(h + 8, static_cast<std::uint32_t>(size));
  put_le32(h + 12, static_cast<std::uint32_t>(size));
  out_.stream().write(reinterpret_cast<const char*>(h), 16);
  out_.stream().write(reinterpret_cast<const char*>(data), std::streamsize(size));
}

std::optional<UdpView> parse_udp(const std::uint8_t* f, std::size_t n) {
  std::size_t off = 14;
  if (n < off) return std::nullopt;
  std::uint16_t type = be16(f + 12);
  if (type == 0x8100 && n >= 18) {  // 802.1Q VLAN tag
    type = be16(f + 16);
    off = 18;
  }
  if (type != 0x0800 || n < off + 20 || (f[off] >> 4) != 4) return std::nullopt;
  const std::size_t ihl = std::size_t(f[off] & 0x0F) * 4;
  const std::uint16_t frag = be16(f + off + 6);
  if (ihl < 20 || f[off + 9] != 17 || (frag & 0x3FFF) != 0) return std::nullopt;
  off += ihl;
  if (n < off + 8) return std::nullopt;
  UdpView u;
  u.src_port = be16(f + off);
  u.dst_port = be16(f + off + 2);
  const std::size_t udp_len = be16(f + off + 4);
  if (udp_len < 8) return std::nullopt;
  u.payload = f + off + 8;
  u.size = std::min(udp_len - 8, n - off - 8);
  return u;
}

std::vector<std::uint8_t> make_udp_frame(const std::uint8_t* payload, std::size_t size,
                                         std::uint16_t src_port, std::uint16_t dst_port,
                                         std::uint32_t src_ip) {
  std::vector<std::uint8_t> f(42 + size, 0);
  for (int i = 0; i < 6; ++i) f[i] = 0xFF;  // broadcast, as the sensor sends by default
  const std::uint8_t src_mac[6] = {0x60, 0x76, 0x88, 0x00, 0x00, 0x01};  // Velodyne's OUI
  std::copy(src_mac, src_mac + 6, f.begin() + 6);
  put_be16(&f[12], 0x0800);
  std::uint8_t* ip = &f[14];
  ip[0] = 0x45;
  put_be16(ip + 2, std::uint16_t(20 + 8 + size));
  put_be16(ip + 6, 0x4000);  // don't fragment
  ip[8] = 64;                // TTL
  ip[9] = 17;                // UDP
  for (int i = 0; i < 4; ++i) ip[12 + i] = std::uint8_t(src_ip >> (24 - 8 * i));
  for (int i = 0; i < 4; ++i) ip[16 + i] = 0xFF;
  std::uint32_t sum = 0;
  for (int i = 0; i < 20; i += 2) sum += be16(ip + i);
  while (sum >> 16) sum = (sum & 0xFFFF) + (sum >> 16);
  put_be16(ip + 10, std::uint16_t(~sum));
  std::uint8_t* udp = &f[34];
  put_be16(udp, src_port);
  put_be16(udp + 2, dst_port);
  put_be16(udp + 4, std::uint16_t(8 + size));  // checksum 0: none (allowed over IPv4)
  std::copy(payload, payload + size, f.begin() + 42);
  return f;
}

}  // namespace lb
