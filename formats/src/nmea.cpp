#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <lb/formats/csv.hpp>
#include <lb/formats/nmea.hpp>
#include <vector>

namespace lb {
namespace {

bool to_double(const std::string& s, double& out) {
  if (s.empty()) return false;
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return end == s.c_str() + s.size();
}

bool to_int(const std::string& s, int& out) {
  double v = 0.0;
  if (!to_double(s, v) || v != std::floor(v)) return false;
  out = static_cast<int>(v);
  return true;
}

// (d)ddmm.mmm + hemisphere -> signed degrees.
bool parse_angle(const std::string& value, const std::string& hemi, int deg_digits,
                 double& out_deg) {
  if (value.size() < static_cast<std::size_t>(deg_digits) + 2) return false;
  double deg = 0.0;
  double min = 0.0;
  if (!to_double(value.substr(0, deg_digits), deg) || !to_double(value.substr(deg_digits), min))
    return false;
  if (min >= 60.0) return false;
  out_deg = deg + min / 60.0;
  if (hemi == "S" || hemi == "W") {
    out_deg = -out_deg;
  } else if (hemi != "N" && hemi != "E") {
    return false;
  }
  return true;
}

// hhmmss.ss -> seconds of day.
bool parse_time(const std::string& s, double& out_s) {
  double hh = 0, mm = 0, ss = 0;
  if (s.size() < 6 || !to_double(s.substr(0, 2), hh) || !to_double(s.substr(2, 2), mm) ||
      !to_double(s.substr(4), ss))
    return false;
  out_s = hh * 3600.0 + mm * 60.0 + ss;
  return true;
}

}  // namespace

std::string nmea_checksum(std::string_view body) {
  unsigned char x = 0;
  for (char c : body) x ^= static_cast<unsigned char>(c);
  char buf[3];
  std::snprintf(buf, sizeof(buf), "%02X", x);
  return buf;
}

std::string format_nmea_time(double utc_s_of_day) {
  long long cs = std::llround(utc_s_of_day * 100.0) % 8640000LL;  // centiseconds, one day
  if (cs < 0) cs += 8640000LL;
  const long long hh = cs / 360000, mm = (cs / 6000) % 60, ss = (cs / 100) % 60, frac = cs % 100;
  char buf[16];
  std::snprintf(buf, sizeof(buf), "%02lld%02lld%02lld.%02lld", hh, mm, ss, frac);
  return buf;
}

std::string format_nmea_angle(double deg, int deg_digits, int minute_decimals) {
  const bool negative = deg < 0.0;
  // Integer units of 10^-decimals minute, so rounding carries into the degrees (59.99999 ->
  // next degree) instead of printing 60.0000 minutes.
  const double scale = std::pow(10.0, minute_decimals);
  const long long units = std::llround(std::abs(deg) * 60.0 * scale);
  const long long per_deg = static_cast<long long>(std::llround(60.0 * scale));
  const long long d = units / per_deg;
  const double minutes = static_cast<double>(units % per_deg) / scale;
  char buf[48];
  std::snprintf(buf, sizeof(buf), "%0*lld%0*.*f,%c", deg_digits, d,
                minute_decimals > 0 ? minute_decimals + 3 : 2, minute_decimals, minutes,
                deg_digits == 2 ? (negative ? 'S' : 'N') : (negative ? 'W' : 'E'));
  return buf;
}

std::string format_gga(const GgaFields& f, int minute_decimals) {
  char tail[160];
  std::string age;
  if (f.age_s) {
    char a[16];
    std::snprintf(a, sizeof(a), "%.1f", *f.age_s);
    age = a;
  }
  char stn[8] = "";
  if (f.age_s) std::snprintf(stn, sizeof(stn), "%04d", f.station_id);
  std::snprintf(tail, sizeof(tail), ",%d,%02d,%.1f,%.3f,M,%.3f,M,%s,%s", f.quality, f.satellites,
                f.hdop, f.altitude_msl_m, f.geoid_separation_m, age.c_str(), stn);
  const std::string body = "GPGGA," + format_nmea_time(f.utc_s_of_day) + "," +
                           format_nmea_angle(f.lat_deg, 2, minute_decimals) + "," +
                           format_nmea_angle(f.lon_deg, 3, minute_decimals) + tail;
  return "$" + body + "*" + nmea_checksum(body);
}

std::optional<GgaFields> parse_gga(std::string_view sentence) {
  while (!sentence.empty() && (sentence.back() == '\n' || sentence.back() == '\r'))
    sentence.remove_suffix(1);
  const std::size_t star = sentence.rfind('*');
  if (sentence.size() < 7 || sentence.front() != '$' || star == std::string_view::npos ||
      star + 3 != sentence.size())
    return std::nullopt;
  const std::string_view body = sentence.substr(1, star - 1);
  if (nmea_checksum(body) != std::string(sentence.substr(star + 1))) return std::nullopt;
  const std::vector<std::string> v = split_fields(body, ',');
  if (v.size() != 15 || v[0].size() != 5 || v[0].substr(2) != "GGA") return std::nullopt;
  GgaFields f;
  if (!parse_time(v[1], f.utc_s_of_day) || !parse_angle(v[2], v[3], 2, f.lat_deg) ||
      !parse_angle(v[4], v[5], 3, f.lon_deg) || !to_int(v[6], f.quality) ||
      !to_int(v[7], f.satellites) || !to_double(v[8], f.hdop) ||
      !to_double(v[9], f.altitude_msl_m) || v[10] != "M" ||
      !to_double(v[11], f.geoid_separation_m) || v[12] != "M")
    return std::nullopt;
  double age = 0.0;
  if (!v[13].empty()) {
    if (!to_double(v[13], age)) return std::nullopt;
    f.age_s = age;
  }
  if (!v[14].empty() && !to_int(v[14], f.station_id)) return std::nullopt;
  return f;
}

}  // namespace lb
