#include <lb/scenarios/gnss_yaml.hpp>
#include <string>
#include <vector>

namespace lb {
namespace {

void read_lever_arm(Fields& f, GnssConfig& out) {
  if (!f.has("lever_arm_m")) {
    f.node("lever_arm_m");  // mark as known
    return;
  }
  std::vector<double> v;
  f.opt("lever_arm_m", v);
  if (v.size() != 3) f.fail("lever_arm_m", "expected [x, y, z] in metres");
  out.lever_arm_m = {v[0], v[1], v[2]};
  for (double c : v) f.check_range("lever_arm_m", c, -20.0, 20.0);
}

void read_state(Fields& f, GnssConfig& out) {
  std::string s = to_string(out.initial_state);
  f.opt("initial_state", s);
  const auto st = gnss_fix_state_from_string(s);
  if (!st) f.fail("initial_state", "expected rtk_fixed, rtk_float, single or dgps");
  out.initial_state = *st;
  f.opt("dgps", out.dgps);
}

void read_rates(Fields& f, GnssConfig& out) {
  const std::pair<const char*, double*> rates[] = {
      {"fixed_to_float_per_s", &out.fixed_to_float_per_s},
      {"fixed_to_single_per_s", &out.fixed_to_single_per_s},
      {"float_to_fixed_per_s", &out.float_to_fixed_per_s},
      {"float_to_single_per_s", &out.float_to_single_per_s},
      {"single_to_float_per_s", &out.single_to_float_per_s},
  };
  for (const auto& [key, dst] : rates) {
    f.opt(key, *dst);
    f.check_range(key, *dst, 0.0, 100.0);
  }
}

void read_accuracy(Fields& f, GnssConfig& out) {
  const std::pair<const char*, double*> sigmas[] = {
      {"fixed_sigma_h_m", &out.fixed_sigma_h_m},     {"fixed_sigma_v_m", &out.fixed_sigma_v_m},
      {"float_sigma_h_m", &out.float_sigma_h_m},     {"float_sigma_v_m", &out.float_sigma_v_m},
      {"single_sigma_h_m", &out.single_sigma_h_m},   {"single_sigma_v_m", &out.single_sigma_v_m},
      {"dgps_sigma_h_m", &out.dgps_sigma_h_m},       {"dgps_sigma_v_m", &out.dgps_sigma_v_m},
      {"heading_sigma_rad", &out.heading_sigma_rad},
  };
  for (const auto& [key, dst] : sigmas) {
    f.opt(key, *dst);
    f.check_range(key, *dst, 0.0, 100.0);
  }
  f.opt("fixed_ppm", out.fixed_ppm).check_range("fixed_ppm", out.fixed_ppm, 0.0, 100.0);
  f.opt("baseline_m", out.baseline_m).check_range("baseline_m", out.baseline_m, 0.0, 1e6);
  f.opt("drift_tau_s", out.drift_tau_s).check_positive("drift_tau_s", out.drift_tau_s);
  f.opt("drift_fraction", out.drift_fraction);
  f.check_range("drift_fraction", out.drift_fraction, 0.0, 1.0);
  f.opt("heading", out.heading);
}

void read_reporting(Fields& f, GnssConfig& out) {
  f.opt("rate_hz", out.rate_hz).check_range("rate_hz", out.rate_hz, 0.1, 20.0);
  f.opt("latency_s", out.latency_s).check_range("latency_s", out.latency_s, 0.0, 2.0);
  f.opt("satellites", out.satellites).check_range("satellites", out.satellites, 4, 99);
  f.opt("hdop", out.hdop).check_range("hdop", out.hdop, 0.1, 99.0);
  f.opt("utc_start_s", out.utc_start_s).check_range("utc_start_s", out.utc_start_s, 0.0, 86400.0);
  f.opt("geoid_separation_m", out.geoid_separation_m);
  f.check_range("geoid_separation_m", out.geoid_separation_m, -200.0, 200.0);
  f.opt("station_id", out.station_id).check_range("station_id", out.station_id, 0, 1023);
}

}  // namespace

void read_gnss_config(const Fields& block, GnssConfig& out) {
  Fields f = block;  // a copy: the opt() bookkeeping is per block, finished here
  read_lever_arm(f, out);
  read_state(f, out);
  read_rates(f, out);
  read_accuracy(f, out);
  read_reporting(f, out);
  f.finish();
}

}  // namespace lb
