// NMEA 0183 GGA sentences (formats' nmea.hpp): checksum, field formatting, round trip and
// rejection; the receiver's sentences are gnss_test's.
#include <gtest/gtest.h>

#include <lb/formats/nmea.hpp>
#include <string>

TEST(Nmea, ChecksumOfAKnownSentence) {
  EXPECT_EQ(lb::nmea_checksum("GPGGA,092750.000,5321.6802,N,00630.3372,W,1,8,1.03,61.7,M,55.2,M,,"),
            "76");
  EXPECT_EQ(lb::nmea_checksum(""), "00");
}

TEST(Nmea, TimeAndAngleFormatting) {
  EXPECT_EQ(lb::format_nmea_time(12.0 * 3600 + 34 * 60 + 56.789), "123456.79");
  EXPECT_EQ(lb::format_nmea_time(86399.999), "000000.00");  // rounds into the next day
  EXPECT_EQ(lb::format_nmea_angle(45.5, 2, 4), "4530.0000,N");
  EXPECT_EQ(lb::format_nmea_angle(-6.50562, 3, 4), "00630.3372,W");
  EXPECT_EQ(lb::format_nmea_angle(45.9999999999, 2, 4), "4600.0000,N");  // carry, not 60.0
}

TEST(Nmea, GgaRoundTrip) {
  lb::GgaFields g;
  g.utc_s_of_day = 9 * 3600 + 27 * 60 + 50.25;
  g.lat_deg = 45.618934512;
  g.lon_deg = -9.281234567;
  g.quality = 4;
  g.satellites = 16;
  g.hdop = 0.8;
  g.altitude_msl_m = 162.345;
  g.geoid_separation_m = 47.5;
  g.age_s = 1.0;
  g.station_id = 12;
  const std::string s = lb::format_gga(g);
  EXPECT_EQ(s.substr(0, 18), "$GPGGA,092750.25,4");
  const std::size_t star = s.find('*');
  EXPECT_EQ(s.substr(star + 1), lb::nmea_checksum(s.substr(1, star - 1)));
  const auto p = lb::parse_gga(s + "\r\n");
  ASSERT_TRUE(p.has_value());
  EXPECT_NEAR(p->utc_s_of_day, g.utc_s_of_day, 1e-9);
  EXPECT_NEAR(p->lat_deg, g.lat_deg, 1e-9);
  EXPECT_NEAR(p->lon_deg, g.lon_deg, 1e-9);
  EXPECT_EQ(p->quality, 4);
  EXPECT_EQ(p->satellites, 16);
  EXPECT_NEAR(p->hdop, 0.8, 1e-12);
  EXPECT_NEAR(p->altitude_msl_m, 162.345, 1e-9);
  EXPECT_NEAR(p->geoid_separation_m, 47.5, 1e-9);
  ASSERT_TRUE(p->age_s.has_value());
  EXPECT_EQ(p->station_id, 12);
  std::string bad = s;
  bad[10] = bad[10] == '1' ? '2' : '1';
  EXPECT_FALSE(lb::parse_gga(bad));
  EXPECT_FALSE(lb::parse_gga(""));
  EXPECT_FALSE(lb::parse_gga("$GPRMC,*00"));
}
