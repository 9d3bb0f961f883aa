#pragma once
// A vehicle's `gnss:` block -> GnssConfig. Keys are the GnssConfig field names (units in the
// names): lever_arm_m: [x, y, z], rate_hz, latency_s, initial_state (rtk_fixed | rtk_float |
// single | dgps), the *_per_s transition rates, the *_sigma_*_m accuracies, fixed_ppm,
// baseline_m, drift_tau_s, drift_fraction, heading, heading_sigma_rad, satellites, hdop,
// utc_start_s, geoid_separation_m, station_id, dgps.
#include <lb/scenarios/yaml_fields.hpp>
#include <lb/sensors/gnss.hpp>

namespace lb {

// Overrides the fields present in `f` (out keeps its defaults for the others, e.g. from
// van_gnss_config()), checks ranges, and rejects unknown keys in the block: every bad value is
// a ConfigError with file, line and field (exit 2).
void read_gnss_config(const Fields& f, GnssConfig& out);

}  // namespace lb
