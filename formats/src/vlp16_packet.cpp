#include <lb/formats/vlp16_packet.hpp>

namespace lb {
namespace {

constexpr std::size_t kBlockBytes = 100;
constexpr std::size_t kNmeaOffset = 206;  // VLP-16 manual, position packet layout
constexpr std::size_t kNmeaBytes = 128;

std::uint16_t le16(const std::uint8_t* p) { return std::uint16_t(p[0] | p[1] << 8); }

}  // namespace

void encode_vlp16(const Vlp16Packet& packet, std::uint8_t* out) {
  for (int b = 0; b < kVlp16Blocks; ++b) {
    std::uint8_t* p = out + b * kBlockBytes;
    const Vlp16Block& blk = packet.blocks[b];
    p[0] = 0xFF;
    p[1] = 0xEE;
    p[2] = std::uint8_t(blk.azimuth_cdeg);
    p[3] = std::uint8_t(blk.azimuth_cdeg >> 8);
    for (int c = 0; c < kVlp16Channels; ++c) {
      p[4 + 3 * c] = std::uint8_t(blk.distance[c]);
      p[5 + 3 * c] = std::uint8_t(blk.distance[c] >> 8);
      p[6 + 3 * c] = blk.reflectivity[c];
    }
  }
  for (int i = 0; i < 4; ++i) out[1200 + i] = std::uint8_t(packet.timestamp_us >> (8 * i));
  out[1204] = packet.mode_byte;
  out[1205] = packet.product_id;
}

bool decode_vlp16(const std::uint8_t* data, std::size_t size, Vlp16Packet& out, std::string* why) {
  if (size != kVlp16PayloadBytes) {
    if (why) *why = "payload of " + std::to_string(size) + " bytes, not 1206";
    return false;
  }
  for (int b = 0; b < kVlp16Blocks; ++b) {
    const std::uint8_t* p = data + b * kBlockBytes;
    if (p[0] != 0xFF || p[1] != 0xEE) {
      if (why) *why = "block " + std::to_string(b) + " has no 0xFFEE flag";
      return false;
    }
    Vlp16Block& blk = out.blocks[b];
    blk.azimuth_cdeg = le16(p + 2);
    // 0..35999 hundredths of a degree; 65535 (and the rest) is no azimuth a sensor reports.
    if (blk.azimuth_cdeg > 35999) {
      if (why)
        *why = "block " + std::to_string(b) + " azimuth " + std::to_string(blk.azimuth_cdeg) +
               " is over 35999 (359.99 degrees)";
      return false;
    }
    for (int c = 0; c < kVlp16Channels; ++c) {
      blk.distance[c] = le16(p + 4 + 3 * c);
      blk.reflectivity[c] = p[6 + 3 * c];
    }
  }
  out.timestamp_us = std::uint32_t(data[1200]) | std::uint32_t(data[1201]) << 8 |
                     std::uint32_t(data[1202]) << 16 | std::uint32_t(data[1203]) << 24;
  out.mode_byte = data[1204];
  out.product_id = data[1205];
  return true;
}

std::string vlp16_position_nmea(const std::uint8_t* payload, std::size_t size) {
  if (size <= kNmeaOffset) return {};
  std::string s;
  for (std::size_t i = kNmeaOffset; i < size && i < kNmeaOffset + kNmeaBytes; ++i) {
    const char c = static_cast<char>(payload[i]);
    if (c == '\0' || c == '\r' || c == '\n') break;
    s.push_back(c);
  }
  return s.empty() || s[0] != '$' ? std::string() : s;
}

}  // namespace lb
