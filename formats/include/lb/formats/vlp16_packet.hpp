#pragma once
// The Velodyne VLP-16 data packet (user manual, section 9): a 1206-byte UDP payload of 12 data
// blocks (flag 0xFFEE, azimuth in 0.01 deg, 32 channels of distance in 2 mm units and a
// calibrated reflectivity byte), a 4-byte timestamp in microseconds past the hour and two
// factory bytes (return mode 0x37/0x38/0x39, product id 0x22 = VLP-16).
#include <array>
#include <cstdint>
#include <string>

namespace lb {

constexpr std::size_t kVlp16PayloadBytes = 1206;
constexpr std::size_t kVlp16PositionPayloadBytes = 512;
constexpr std::uint16_t kVlp16DataPort = 2368;
constexpr std::uint16_t kVlp16PositionPort = 8308;
constexpr int kVlp16Blocks = 12;
constexpr int kVlp16Channels = 32;
constexpr double kVlp16DistanceUnitM = 0.002;
constexpr std::uint8_t kVlp16ProductId = 0x22;

// Factory byte 1204, the return mode. Their meaning for the scanner's ReturnMode is sensors'
// (vlp16_pcap.hpp): the packet format does not depend on the LiDAR model.
constexpr std::uint8_t kVlp16ModeStrongest = 0x37;
constexpr std::uint8_t kVlp16ModeLast = 0x38;
constexpr std::uint8_t kVlp16ModeDual = 0x39;

struct Vlp16Block {
  std::uint16_t azimuth_cdeg = 0;               // of the block's first firing [0.01 deg]
  std::array<std::uint16_t, 32> distance{};     // [2 mm], 0 = no return
  std::array<std::uint8_t, 32> reflectivity{};  // 0..100 diffuse, 101..255 retroreflective
};

struct Vlp16Packet {
  std::array<Vlp16Block, 12> blocks{};
  std::uint32_t timestamp_us = 0;  // of the first firing of block 0, microseconds past the hour
  std::uint8_t mode_byte = kVlp16ModeStrongest;
  std::uint8_t product_id = kVlp16ProductId;
};

// Writes the 1206 payload bytes.
void encode_vlp16(const Vlp16Packet& packet, std::uint8_t* out);
// Parses a payload; false (with the reason) when it is not 1206 bytes or a flag is not 0xFFEE.
bool decode_vlp16(const std::uint8_t* data, std::size_t size, Vlp16Packet& out,
                  std::string* why = nullptr);
// The NMEA sentence of a VLP-16 position packet (bytes 206..), "" when absent or blank.
std::string vlp16_position_nmea(const std::uint8_t* payload, std::size_t size);

}  // namespace lb
