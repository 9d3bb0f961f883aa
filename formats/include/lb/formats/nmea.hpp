#pragma once
// NMEA 0183 GGA sentences (fix data): formatting with the XOR checksum and parsing back.
// The sentence format only, on WGS84 degrees: the geodesy (GeographicLib, behind sim/geo.hpp) and
// the receiver that makes the fixes stay in sim/ and sensors/ (gnss_io.hpp fills GgaFields).
// Layout: $GPGGA,hhmmss.ss,ddmm.mmmmmmm,N,dddmm.mmmmmmm,E,q,ss,h.h,a.aaa,M,g.gg,M,age,stn*CS
#include <optional>
#include <string>
#include <string_view>

namespace lb {

// GGA fix-quality codes.
enum class GgaQuality : int {
  kInvalid = 0,
  kSingle = 1,
  kDgps = 2,
  kRtkFixed = 4,
  kRtkFloat = 5,
};

struct GgaFields {
  double utc_s_of_day = 0.0;        // seconds since 00:00 UTC [s], 0..86400
  double lat_deg = 0.0;             // WGS84 latitude, + north [deg]
  double lon_deg = 0.0;             // WGS84 longitude, + east [deg]
  int quality = 0;                  // GgaQuality code
  int satellites = 0;               // satellites in use
  double hdop = 0.0;                // horizontal dilution of precision [-]
  double altitude_msl_m = 0.0;      // antenna height above mean sea level (geoid) [m]
  double geoid_separation_m = 0.0;  // geoid above the WGS84 ellipsoid [m]
  std::optional<double> age_s;      // age of differential corrections [s] (DGPS / RTK)
  int station_id = 0;               // differential reference station id, 0..1023
};

// Two upper-case hex digits: XOR of every character of `body` (the text between '$' and '*').
std::string nmea_checksum(std::string_view body);
// hhmmss.ss from seconds of day (wrapped into one day, rounded to 0.01 s with carry).
std::string format_nmea_time(double utc_s_of_day);
// Angle as (d)ddmm.mmm... with `minute_decimals` decimals and the hemisphere letter.
// deg_digits is 2 for latitude, 3 for longitude.
std::string format_nmea_angle(double deg, int deg_digits, int minute_decimals);

// The full sentence "$GPGGA,...*CS" (no line ending). Real RTK receivers print 7 minute
// decimals (~0.02 mm); 4 (the classic ddmm.mmmm) loses ~0.2 m.
std::string format_gga(const GgaFields& f, int minute_decimals = 7);
// Parses a GGA sentence (any talker: GP, GN, ...); empty on a bad checksum, a wrong sentence
// type or malformed fields. Trailing CR/LF is allowed.
std::optional<GgaFields> parse_gga(std::string_view sentence);

}  // namespace lb
