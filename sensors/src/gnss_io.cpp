#include <cstdio>
#include <lb/sensors/gnss_io.hpp>

namespace lb {

GgaFields gga_fields(const GnssFix& fix, const GnssConfig& cfg) {
  GgaFields g;
  g.utc_s_of_day = fix.utc_s_of_day;
  g.lat_deg = fix.lat_deg;
  g.lon_deg = fix.lon_deg;
  g.quality = static_cast<int>(fix.state);  // GnssFixState values are the GGA codes
  g.satellites = fix.satellites;
  g.hdop = fix.hdop;
  g.geoid_separation_m = cfg.geoid_separation_m;
  g.altitude_msl_m = fix.height_m - cfg.geoid_separation_m;
  if (fix.state != GnssFixState::kSingle) {
    g.age_s = 1.0;
    g.station_id = cfg.station_id;
  }
  return g;
}

GnssCsvWriter::GnssCsvWriter(const std::filesystem::path& path)
    : out_(std::make_unique<AtomicOfstream>(path)) {
  out_->stream() << header() << '\n';
}

const char* GnssCsvWriter::header() {
  return "vehicle,epoch_s,output_s,utc_s,state,quality,x_m,y_m,z_m,true_x_m,true_y_m,true_z_m,"
         "easting_m,northing_m,lat_deg,lon_deg,height_m,heading_rad,true_heading_rad,sigma_h_m,"
         "sigma_v_m,satellites,hdop";
}

void GnssCsvWriter::append(const std::string& vehicle, const GnssFix& f) {
  char heading[32] = "";
  if (f.heading_rad) std::snprintf(heading, sizeof(heading), "%.6f", *f.heading_rad);
  char buf[640];
  std::snprintf(buf, sizeof(buf),
                "%.4f,%.4f,%.2f,%s,%d,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.9f,%.9f,%.4f,%s,"
                "%.6f,%.4f,%.4f,%d,%.1f",
                f.epoch_s, f.output_s, f.utc_s_of_day, to_string(f.state),
                static_cast<int>(f.state), f.antenna_local_m.x(), f.antenna_local_m.y(),
                f.antenna_local_m.z(), f.true_antenna_local_m.x(), f.true_antenna_local_m.y(),
                f.true_antenna_local_m.z(), f.easting_m, f.northing_m, f.lat_deg, f.lon_deg,
                f.height_m, heading, f.true_heading_rad, f.sigma_h_m, f.sigma_v_m, f.satellites,
                f.hdop);
  out_->stream() << vehicle << ',' << buf << '\n';
}

void GnssCsvWriter::commit() { out_->commit(); }

NmeaWriter::NmeaWriter(const std::filesystem::path& path, int minute_decimals)
    : out_(std::make_unique<AtomicOfstream>(path)), minute_decimals_(minute_decimals) {}

void NmeaWriter::append(const GnssFix& fix, const GnssConfig& cfg) {
  out_->stream() << format_gga(gga_fields(fix, cfg), minute_decimals_) << "\r\n";
}

void NmeaWriter::commit() { out_->commit(); }

}  // namespace lb
