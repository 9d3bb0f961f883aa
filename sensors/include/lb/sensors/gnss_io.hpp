#pragma once
// Writers for receiver output: gnss.csv (one row per fix, every vehicle) and GGA sentences
// (gnss.nmea). Both appear on disk only on commit() (lb::AtomicOfstream).
#include <filesystem>
#include <lb/core/atomic_file.hpp>
#include <lb/formats/nmea.hpp>
#include <lb/sensors/gnss.hpp>
#include <memory>
#include <string>

namespace lb {

// The GGA record of one fix: altitude above MSL = ellipsoidal height - geoid separation;
// correction age 1 s and the base station id in the differential states.
GgaFields gga_fields(const GnssFix& fix, const GnssConfig& cfg);

class GnssCsvWriter {
 public:
  explicit GnssCsvWriter(const std::filesystem::path& path);
  void append(const std::string& vehicle, const GnssFix& fix);
  void commit();
  static const char* header();

 private:
  std::unique_ptr<AtomicOfstream> out_;
};

// One GGA sentence per fix, CRLF-terminated as NMEA 0183 requires.
class NmeaWriter {
 public:
  explicit NmeaWriter(const std::filesystem::path& path, int minute_decimals = 7);
  void append(const GnssFix& fix, const GnssConfig& cfg);
  void commit();

 private:
  std::unique_ptr<AtomicOfstream> out_;
  int minute_decimals_;
};

}  // namespace lb
