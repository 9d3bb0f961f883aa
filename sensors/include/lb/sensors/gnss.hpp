#pragma once
// RTK-GNSS receiver model, one per vehicle (docs/gnss.md): antenna lever arm, a Markov chain
// of fix states, per-state accuracy as first-order Gauss-Markov drift plus white noise, output
// rate and latency, an optional heading solution; local, UTM and WGS84 outputs.
#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <lb/core/types.hpp>
#include <lb/sim/track.hpp>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace lb {

// Values are the NMEA GGA fix-quality codes.
enum class GnssFixState : std::uint8_t {
  kSingle = 1,
  kDgps = 2,
  kRtkFixed = 4,
  kRtkFloat = 5,
};
const char* to_string(GnssFixState s);
// "rtk_fixed", "rtk_float", "single", "dgps"; empty when unknown.
std::optional<GnssFixState> gnss_fix_state_from_string(const std::string& s);

struct GnssConfig {
  Eigen::Vector3d lever_arm_m{0.0, 0.0, 1.8};  // antenna in the vehicle frame (x fwd, y left,
                                               // z up from the footprint centre) [m]
  double rate_hz = 10.0;                       // output rate, 1..20 [Hz]
  double latency_s = 0.05;                     // epoch time to output time [s]
  GnssFixState initial_state = GnssFixState::kRtkFixed;
  // Markov chain of fix states: transition rates [1/s] (probability per epoch 1-exp(-r dt)).
  // Single covers DGPS: when dgps is true the receiver reports quality 2 instead of 1.
  double fixed_to_float_per_s = 0.005;   // loss of the integer fix (cycle slip, shading)
  double fixed_to_single_per_s = 0.001;  // loss of corrections
  double float_to_fixed_per_s = 0.33;    // re-fix, ~3 s on average
  double float_to_single_per_s = 0.01;
  double single_to_float_per_s = 0.2;  // corrections back, ~5 s
  bool dgps = false;
  // Accuracy: 1-sigma per horizontal axis (east, north) and vertical [m].
  double fixed_sigma_h_m = 0.008;  // + fixed_ppm of the baseline (added)
  double fixed_sigma_v_m = 0.015;
  double fixed_ppm = 1.0;      // [mm per km of baseline]
  double baseline_m = 2000.0;  // distance to the RTK base station [m]
  double float_sigma_h_m = 0.2;
  double float_sigma_v_m = 0.35;
  double single_sigma_h_m = 2.0;
  double single_sigma_v_m = 3.5;
  double dgps_sigma_h_m = 0.5;
  double dgps_sigma_v_m = 0.9;
  // Error model: a unit first-order Gauss-Markov process (per axis) plus unit white noise,
  // scaled by the state's sigma; drift_fraction of the variance is drift.
  double drift_tau_s = 30.0;    // Gauss-Markov correlation time [s]
  double drift_fraction = 0.6;  // share of the variance in the drift, 0..1 [-]
  // Heading solution (dual-antenna / INS), yaw from east CCW like the world frame.
  bool heading = false;
  double heading_sigma_rad = 0.003;  // white noise, 1-sigma [rad]
  // Reporting.
  int satellites = 16;               // satellites in use (single: minus 4) [-]
  double hdop = 0.8;                 // [-]
  double utc_start_s = 43200.0;      // UTC seconds of day at simulation t = 0 [s]
  double geoid_separation_m = 47.5;  // geoid above the ellipsoid (Monza, EGM96 ~47.5) [m]
  int station_id = 1;                // RTK base station id in GGA [-]
};

// Defaults for a van, the paper's target (Sec. V and VI; docs/paper.md): the antenna on the
// roof, 1.2 m ahead of the back (1.3 m behind the centre of a 5 m van) and 1 m in from the
// lateral edge, which on the 2 m van is the centreline (lateral_m = 0, + left), 0.1 m up.
GnssConfig van_gnss_config(double length_m = 5.0, double height_m = 2.5, double lateral_m = 0.0);
// Defaults for the ego: antenna at the LiDAR above the centre, with a heading solution.
GnssConfig ego_gnss_config();

struct GnssFix {
  double epoch_s = 0.0;   // measurement time, simulation clock [s]
  double output_s = 0.0;  // epoch + latency [s]
  GnssFixState state = GnssFixState::kRtkFixed;
  Eigen::Vector3d antenna_local_m = Eigen::Vector3d::Zero();  // noisy, local world frame [m]
  Eigen::Vector3d true_antenna_local_m = Eigen::Vector3d::Zero();
  double easting_m = 0.0;  // UTM, the origin's zone [m]
  double northing_m = 0.0;
  double lat_deg = 0.0;  // WGS84
  double lon_deg = 0.0;
  double height_m = 0.0;              // WGS84 ellipsoidal [m]
  std::optional<double> heading_rad;  // noisy yaw from east CCW (when configured)
  double true_heading_rad = 0.0;
  double sigma_h_m = 0.0;  // the state's configured 1-sigma [m]
  double sigma_v_m = 0.0;
  int satellites = 0;
  double hdop = 0.0;
  double utc_s_of_day = 0.0;
};

class GnssReceiver {
 public:
  GnssReceiver(GnssConfig cfg, GeoOrigin origin, std::uint64_t seed);
  // Called every simulation tick with the exact vehicle pose; epochs between the previous and
  // this tick use the pose interpolated between the two. Returns the fixes whose output time
  // (epoch + latency) is <= t_s, in epoch order. t_s must not decrease.
  std::vector<GnssFix> update(double t_s, const Pose& T_world_vehicle);
  const GnssConfig& config() const { return cfg_; }

 private:
  GnssFix measure(double epoch_s, const Pose& T_world_vehicle);
  void step_state(double dt_s);
  void step_noise(double dt_s);
  double sigma_h() const;
  double sigma_v() const;

  GnssConfig cfg_;
  GeoOrigin origin_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  GnssFixState state_;
  Eigen::Vector3d drift_ = Eigen::Vector3d::Zero();  // unit Gauss-Markov state per axis
  std::uint64_t next_epoch_ = 0;
  bool started_ = false;
  double last_t_s_ = 0.0;
  Pose last_pose_ = Pose::Identity();
  std::deque<GnssFix> pending_;
};

}  // namespace lb
