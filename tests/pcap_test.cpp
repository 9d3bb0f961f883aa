// The pcap file format, UDP framing and the VLP-16 packet (formats' pcap.hpp and
// vlp16_packet.hpp); captures of a scanned LiDAR are vlp16_pcap_test's.
#include <gtest/gtest.h>

#include <filesystem>
#include <lb/formats/pcap.hpp>
#include <lb/formats/vlp16_packet.hpp>
#include <string>
#include <vector>

TEST(Pcap, RecordsOfUdpFramesRoundTrip) {
  const std::filesystem::path p = std::filesystem::temp_directory_path() / "lb_pcap_test.pcap";
  const std::vector<std::uint8_t> payload = {1, 2, 3, 4, 5};
  const std::vector<std::uint8_t> frame =
      lb::make_udp_frame(payload.data(), payload.size(), 2368, 2369);
  lb::PcapWriter w(p);
  w.write(1.7e9 + 0.25, frame.data(), frame.size());
  w.write(1.7e9 + 0.9999996, frame.data(), frame.size());  // rounds into the next second
  w.commit();
  lb::PcapReader r(p);
  EXPECT_EQ(r.link_type(), lb::kPcapLinkEthernet);
  lb::PcapRecord rec;
  ASSERT_TRUE(r.next(rec));
  EXPECT_DOUBLE_EQ(rec.time_s, 1.7e9 + 0.25);
  EXPECT_EQ(rec.data, frame);
  const auto udp = lb::parse_udp(rec.data.data(), rec.data.size());
  ASSERT_TRUE(udp.has_value());
  EXPECT_EQ(udp->src_port, 2368);
  EXPECT_EQ(udp->dst_port, 2369);
  EXPECT_EQ(std::vector<std::uint8_t>(udp->payload, udp->payload + udp->size), payload);
  ASSERT_TRUE(r.next(rec));
  EXPECT_DOUBLE_EQ(rec.time_s, 1.7e9 + 1.0);
  EXPECT_FALSE(r.next(rec));
  EXPECT_EQ(r.records_read(), 2u);
  EXPECT_FALSE(lb::parse_udp(frame.data(), 20));  // cut inside the IPv4 header
}

TEST(Vlp16Packet, EncodeDecodeIsExact) {
  lb::Vlp16Packet a;
  a.timestamp_us = 3599999999u;
  a.mode_byte = 0x39;
  for (int b = 0; b < 12; ++b) {
    a.blocks[b].azimuth_cdeg = static_cast<std::uint16_t>(35988 + b);  // up to 35999, the largest
    for (int c = 0; c < 32; ++c) {
      a.blocks[b].distance[c] = static_cast<std::uint16_t>(b * 1000 + c * 7);
      a.blocks[b].reflectivity[c] = static_cast<std::uint8_t>(b * 20 + c);
    }
  }
  std::uint8_t bytes[lb::kVlp16PayloadBytes];
  lb::encode_vlp16(a, bytes);
  EXPECT_EQ(bytes[0], 0xFF);
  EXPECT_EQ(bytes[1], 0xEE);
  EXPECT_EQ(bytes[1205], 0x22);
  lb::Vlp16Packet b;
  ASSERT_TRUE(lb::decode_vlp16(bytes, sizeof bytes, b));
  EXPECT_EQ(b.timestamp_us, a.timestamp_us);
  EXPECT_EQ(b.mode_byte, 0x39);
  for (int k = 0; k < 12; ++k) {
    EXPECT_EQ(b.blocks[k].azimuth_cdeg, a.blocks[k].azimuth_cdeg);
    EXPECT_EQ(b.blocks[k].distance, a.blocks[k].distance);
    EXPECT_EQ(b.blocks[k].reflectivity, a.blocks[k].reflectivity);
  }
  bytes[100] = 0xDD;  // block 1's flag
  std::string why;
  EXPECT_FALSE(lb::decode_vlp16(bytes, sizeof bytes, b, &why));
  EXPECT_NE(why.find("block 1"), std::string::npos);
}

TEST(Vlp16Packet, PositionPacketNmea) {
  std::vector<std::uint8_t> pos(lb::kVlp16PositionPayloadBytes, 0);
  const std::string gga = "$GPGGA,092750.25,4537.1360,N,00916.8740,E,4,16,0.8,162.3,M,47.5,M,,*4B";
  std::copy(gga.begin(), gga.end(), pos.begin() + 206);
  pos[206 + gga.size()] = '\r';
  EXPECT_EQ(lb::vlp16_position_nmea(pos.data(), pos.size()), gga);
  EXPECT_EQ(lb::vlp16_position_nmea(pos.data(), 206), "");
  pos[206] = 'X';  // not a sentence
  EXPECT_EQ(lb::vlp16_position_nmea(pos.data(), pos.size()), "");
}
