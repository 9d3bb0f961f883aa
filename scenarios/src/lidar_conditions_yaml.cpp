// A scenario's `sensors.lidar.faults` and `weather` blocks (docs/scenarios.md; docs/lidar.md,
// "Faults" and "Weather").
#include <cmath>
#include <lb/scenarios/lidar_yaml.hpp>
#include <string>

namespace lb {
namespace {

// One ring (a sweep axis value) or a list of rings.
void read_dead_rings(const Fields& f, std::vector<int>& out, int rings) {
  if (!f.has("dead_rings")) return;
  if (f.node("dead_rings").is_scalar()) {
    int r = 0;
    f.req("dead_rings", r);
    out = {r};
  } else {
    f.req("dead_rings", out);
  }
  for (int r : out)
    if (r < 0 || r >= rings)
      f.fail("dead_rings", "ring " + std::to_string(r) + " is not in [0, " +
                               std::to_string(rings - 1) + "] (0 = the lowest beam)");
}

void read_blocked_sector(const Fields& f, std::optional<AzimuthSector>& out) {
  if (!f.has("blocked_sector")) return;
  const Fields s = f.child("blocked_sector");
  AzimuthSector a;
  s.req("from_deg", a.from_deg).req("to_deg", a.to_deg);
  s.check_range("from_deg", a.from_deg, -360.0, 360.0);
  s.check_range("to_deg", a.to_deg, -360.0, 360.0);
  if (std::fmod(a.to_deg - a.from_deg, 360.0) == 0.0)
    s.fail("to_deg", "the same direction as from_deg: an empty sector");
  s.finish();
  out = a;
}

// weather.spray (docs/scenarios.md): the drops behind vehicles on a wet road.
void read_spray(const Fields& f, SprayConfig& out) {
  f.opt("enabled", out.enabled);
  f.opt("extinction_per_m", out.extinction_per_m);
  // Up to MOR 3 m inside the spray at the reference speed; a denser one is a wall of water.
  f.check_range("extinction_per_m", out.extinction_per_m, 0.0, 1.0);
  f.opt("reference_speed_mps", out.reference_speed_mps);
  f.check_range("reference_speed_mps", out.reference_speed_mps, 1.0, 100.0);
  f.opt("speed_exponent", out.speed_exponent);
  f.check_range("speed_exponent", out.speed_exponent, 0.0, 4.0);
  f.opt("length_m", out.length_m);
  f.check_range("length_m", out.length_m, 0.5, 50.0);
  f.opt("mean_drop_mm", out.mean_drop_mm);
  // Mist (0.05 mm) to splash (3 mm); smaller drops are never seen one by one.
  f.check_range("mean_drop_mm", out.mean_drop_mm, 0.05, 3.0);
  f.finish();
}

}  // namespace

void read_lidar_faults(const Fields& f, LidarFaults& out, int rings) {
  read_dead_rings(f, out.dead_rings, rings);
  read_blocked_sector(f, out.blocked_sector);
  f.opt("window_transmission", out.window_transmission);
  f.check_range("window_transmission", out.window_transmission, 0.0, 1.0);
  f.opt("ring_gain", out.ring_gain);
  if (!out.ring_gain.empty() && int(out.ring_gain.size()) != rings)
    f.fail("ring_gain", "needs " + std::to_string(rings) + " gains, one per ring");
  for (double g : out.ring_gain)
    if (!(g >= 0.0 && g <= 100.0)) f.fail("ring_gain", "gains must be in [0, 100]");
  f.opt("gain_sigma", out.gain_sigma);
  f.check_range("gain_sigma", out.gain_sigma, 0.0, 10.0);
  f.finish();
}

void read_weather(const Fields& f, Weather& out) {
  if (f.has("visibility_m")) {
    double v = 0.0;
    f.req("visibility_m", v);
    // Below 10 m is beyond dense fog (Hahner et al. simulate MOR >= 15 m); 1e6 m is clear air.
    f.check_range("visibility_m", v, 10.0, 1e6);
    out.visibility_m = v;
  }
  f.node("visibility_m");
  f.opt("rain_rate_mmph", out.rain_rate_mmph);
  // 0 dry .. 300 mm/h, about the heaviest rain rates measured (cloudbursts).
  f.check_range("rain_rate_mmph", out.rain_rate_mmph, 0.0, 300.0);
  f.opt("wet_road", out.wet_road);
  if (f.has("spray")) read_spray(f.child("spray"), out.spray);
  f.node("spray");
  if (out.spray.enabled && !out.wet_road)
    f.fail("spray", "spray needs a wet road: set weather.wet_road: true");
  f.finish();
}

}  // namespace lb
