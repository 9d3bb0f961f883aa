#include <cmath>
#include <lb/core/error.hpp>
#include <lb/sensors/lidar_scanner.hpp>
#include <string>

namespace lb {
namespace {

[[noreturn]] void bad(const std::string& field, const std::string& why) {
  throw ConfigError("lidar config", 0, field, why);
}

void validate_faults(const LidarFaults& f, int rings) {
  for (int r : f.dead_rings)
    if (r < 0 || r >= rings) bad("faults.dead_rings", "ring out of range");
  if (f.blocked_sector)
    for (double a : {f.blocked_sector->from_deg, f.blocked_sector->to_deg})
      if (!(std::abs(a) <= 360.0)) bad("faults.blocked_sector", "angles must be in [-360, 360]");
  if (!(f.window_transmission >= 0.0 && f.window_transmission <= 1.0))
    bad("faults.window_transmission", "must be in [0, 1]");
  if (!f.ring_gain.empty() && int(f.ring_gain.size()) != rings)
    bad("faults.ring_gain", "needs one gain per ring");
  for (double g : f.ring_gain)
    if (!(g >= 0.0 && g <= 100.0)) bad("faults.ring_gain", "gains must be in [0, 100]");
  if (!(f.gain_sigma >= 0.0 && f.gain_sigma <= 10.0))
    bad("faults.gain_sigma", "must be in [0, 10]");
}

void validate_spray(const Weather& w) {
  const SprayConfig& s = w.spray;
  if (!s.enabled) return;
  if (!w.wet_road) bad("weather.spray.enabled", "spray needs a wet road (weather.wet_road: true)");
  if (!(s.extinction_per_m >= 0.0)) bad("weather.spray.extinction_per_m", "must not be negative");
  if (!(s.reference_speed_mps > 0.0)) bad("weather.spray.reference_speed_mps", "must be positive");
  if (!(s.length_m > 0.0)) bad("weather.spray.length_m", "must be positive");
  if (!(s.mean_drop_mm > 0.0)) bad("weather.spray.mean_drop_mm", "must be positive");
  if (!(s.speed_exponent >= 0.0)) bad("weather.spray.speed_exponent", "must not be negative");
}

}  // namespace

std::string rotation_hz_problem(const LidarSpec& s, double hz) {
  if (hz >= s.rotation_hz_min && hz <= s.rotation_hz_max) return "";
  return "must be in [" + std::to_string(s.rotation_hz_min) + ", " +
         std::to_string(s.rotation_hz_max) + "]";
}

void validate(const LidarConfig& c) {
  const LidarSpec& s = c.spec;
  if (s.lasers.empty()) bad("model", "the model '" + s.name + "' has no lasers");
  if (const std::string why = rotation_hz_problem(s, c.rotation_hz); !why.empty())
    bad("rotation_hz", why);
  if (!s.supports(c.return_mode))
    bad("return_mode",
        std::string("the ") + s.name + " has no '" + to_string(c.return_mode) + "' return mode");
  if (c.noise_sigma_m() < 0.0) bad("range_noise_sigma_m", "must not be negative");
  if (!(c.dropout_probability >= 0.0 && c.dropout_probability <= 1.0))
    bad("dropout_probability", "must be in [0, 1]");
  if (c.divergence_rays < 0 || c.divergence_rays > 64) bad("divergence_rays", "must be in [0, 64]");
  if (c.min_return_power < 0.0) bad("min_return_power", "must not be negative");
  if (c.mount.height_above_ground_m < 0.0)
    bad("mount.height_above_ground_m", "must not be negative");
  if (s.lasers_per_firing < 1) bad("lasers_per_firing", "must be at least 1");
  if (!s.firing_order.empty() && s.firing_order.size() != s.lasers.size())
    bad("firing_order", "must list every laser once");
  for (int id : s.firing_order)
    if (id < 0 || id >= s.laser_count()) bad("firing_order", "laser id out of range");
  if (!(s.sequence_period_at(c.rotation_hz) > 0.0)) bad("sequence_period_s", "must be positive");
  validate_faults(c.faults, s.laser_count());
  if (c.weather.visibility_m && !(*c.weather.visibility_m > 0.0))
    bad("weather.visibility_m", "must be positive");
  if (!(c.weather.rain_rate_mmph >= 0.0)) bad("weather.rain_rate_mmph", "must not be negative");
  validate_spray(c.weather);
}

}  // namespace lb
