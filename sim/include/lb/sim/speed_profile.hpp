#pragma once
// SUMO does not slow down for curvature: this profile caps each vehicle's speed from the
// track's curvature with a lateral-acceleration limit, with braking before and accelerating
// after each corner (a forward-backward pass, as lap-time simulators do).
#include <lb/sim/track.hpp>
#include <vector>

namespace lb {

struct SpeedProfileConfig {
  double lateral_accel_mps2 = 4.0;  // comfortable cornering limit
  double brake_mps2 = 3.0;          // deceleration used to reach the corner speed
  double accel_mps2 = 1.5;          // acceleration out of corners
  double max_speed_mps = 60.0;      // cap on straights
  double ds_m = 2.0;                // sampling step
};

class SpeedProfile {
 public:
  SpeedProfile(const Track& track, const SpeedProfileConfig& cfg);
  // Maximum plausible speed at arc length s [m/s].
  double max_speed_mps(double s_m) const;

 private:
  std::vector<double> v_mps_;
  double ds_m_;
  double length_m_;
};

}  // namespace lb
