#pragma once
// Droplet returns in rain and in the spray behind vehicles (issue 25, item 2), in the manner of
// Kilic, Gupta, Wang and Tuzel 2021 ("Lidar Light Scattering Augmentation (LISA): Physics-based
// Simulation of Adverse Weather Conditions for 3D Object Detection", arXiv:2107.07004): each
// beam's cone holds a Poisson number of drops; a drop of diameter D at range r returns
//   P = rho_w min(1, (D / (theta r))^2) exp(-2 tau(r)) / r^2,
// rho_w = ((n - 1) / (n + 1))^2 the Fresnel reflectance of water at normal incidence, theta the
// beam's full divergence, tau the optical depth to the drop; the strongest drop replaces the
// hard return when it is stronger. docs/lidar.md, "Weather", has the derivation and the sources.
#include <cstdint>
#include <lb/core/pose.hpp>
#include <random>
#include <vector>

namespace lb {

// Drops of an exponential size distribution N(D) = n0 exp(-lambda D) [1/(m^3 mm)], D >= d_min.
struct DropPopulation {
  double n0_per_m3_mm = 0.0;   // intercept [1/(m^3 mm)]
  double lambda_per_mm = 1.0;  // slope [1/mm]
  double d_min_mm = 0.0;       // the smallest drop counted [mm]
};

// Marshall-Palmer rain: n0 = 8000 /(m^3 mm), lambda = 4.1 R^-0.21 /mm, drops from 0.05 mm (as
// Kilic et al. sample them). R = 0: no drops.
DropPopulation rain_drops(double rain_rate_mmph);
// Spray: drops of mean diameter `mean_mm` (exponential, lambda = 1 / mean), as many as give the
// extinction alpha = n pi <D^2> / 4 Q_ext with Q_ext = 2 (large drops) and <D^2> = 2 mean^2, so
// n = alpha / (pi mean^2) [1/m^3].
DropPopulation spray_drops(double extinction_per_m, double mean_mm);
// Drops per m^3 of the population (all sizes from d_min).
double drops_per_m3(const DropPopulation& p);

// What decides whether one drop is seen: the beam cone and the receiver's threshold.
struct DropOptics {
  double divergence_rad = 0.003;  // full cone angle of the beam [rad]
  double min_power = 1e-6;        // LidarConfig::min_return_power [1/m^2]
  double min_range_m = 0.5;       // no drop nearer is seen (the spec's minimum range) [m]
  double max_range_m = 100.0;     // drops are sampled up to here on a beam that hits nothing [m]
};

double water_drop_reflectance();  // ((1.328 - 1) / (1.328 + 1))^2 = 0.0199
// Received power of a drop of diameter d_mm at range r_m behind optical depth tau [1/m^2].
double drop_power(const DropOptics& o, double d_mm, double r_m, double tau);
// The smallest drop at r_m that reaches min_power [mm]; +inf where none does (even a drop
// filling the beam is too weak there).
double min_visible_diameter_mm(const DropOptics& o, double r_m, double tau);
// Visible drops per metre of beam path at r_m: density of drops >= that size x the cone's
// cross-section pi (theta r / 2)^2 [1/m].
double visible_drops_per_m(const DropPopulation& p, const DropOptics& o, double r_m, double tau);

// Visible drops along one stretch [r0, r0 + n step] of a beam, the optical depth rising
// linearly over it (tau(r) = tau0 + alpha (r - r0)): the running expected count, trapezoidal.
struct DropPath {
  DropPopulation drops;
  double r0_m = 0.0, step_m = 0.01;
  double tau0 = 0.0, alpha_per_m = 0.0;
  std::vector<double> expected;  // expected[i]: visible drops in [r0, r0 + i step]

  double end_m() const {
    return r0_m + step_m * double(expected.empty() ? 0 : expected.size() - 1);
  }
  double expected_to(double r_m) const;  // visible drops in [r0, r_m], interpolated
  double tau_at(double r_m) const { return tau0 + alpha_per_m * (r_m - r0_m); }
};
DropPath drop_path(const DropPopulation& p, const DropOptics& o, double r0_m, double r1_m,
                   int intervals, double tau0, double alpha_per_m);

// A drop that returned: its range and power (before any other weather on its path).
struct DropEcho {
  double range_m = 0.0;
  double power = 0.0;  // [1/m^2]; 0 = none
  double fill = 0.0;   // share of the beam's cross-section it covers, 0..1
  double tau = 0.0;    // optical depth to it
};
// The strongest and the furthest of the visible drops drawn on [r0, r_end_m] of a path: a
// Poisson count with the path's expected number, each drop's range by inverting the running
// count, its diameter the smallest visible one plus an exponential excess (the distribution is
// memoryless). Draws nothing when the expected count is 0.
struct DropDraw {
  DropEcho strongest, furthest;
};
DropDraw draw_drops(const DropPath& path, const DropOptics& o, double r_end_m,
                    std::mt19937_64& rng);

// The spray behind vehicles on a wet road (docs/lidar.md, "Weather"; a scenario's
// `weather.spray`): a box of drops from each vehicle's rear, as wide and as high as the vehicle,
// `length_m` long, moving with it; its extinction grows with the vehicle's speed v as
// alpha = extinction_per_m (v / reference_speed_mps)^speed_exponent (0 at standstill).
struct SprayConfig {
  bool enabled = false;               // needs a wet road
  double extinction_per_m = 0.1;      // inside the spray at the reference speed [1/m] (MOR 30 m)
  double reference_speed_mps = 25.0;  // where extinction_per_m holds (90 km/h) [m/s]
  double speed_exponent = 2.0;        // alpha ~ v^k [-]
  double length_m = 10.0;             // from the vehicle's rear backwards [m]
  double mean_drop_mm = 0.3;          // mean diameter of the spray's drops [mm]
};
double spray_extinction_per_m(const SprayConfig& c, double speed_mps);

// One vehicle that throws up spray, over the sweep (poses at its start and end).
struct SprayEmitter {
  Pose T_world_vehicle_start = Pose::Identity();  // footprint centre on the ground, x forward
  Pose T_world_vehicle_end = Pose::Identity();
  double length_m = 0.0, width_m = 0.0, height_m = 0.0;  // the vehicle's box [m]
  double speed_mps = 0.0;
};

// A spray volume in the sensor frame at one moment: points p with |R (p - centre)| <= half.
struct SprayBox {
  Eigen::Matrix3d R_box_sensor = Eigen::Matrix3d::Identity();
  Eigen::Vector3d centre_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d half_m = Eigen::Vector3d::Zero();
  double alpha_per_m = 0.0;
  DropPopulation drops;
};
// The volume behind a vehicle at pose T_world_vehicle, in the frame of the sensor at
// T_world_sensor. None (alpha 0) when the vehicle stands.
SprayBox spray_box(const SprayConfig& c, const SprayEmitter& e, const Pose& T_world_vehicle,
                   const Pose& T_world_sensor);

// Where a ray (sensor frame, unit direction) runs through a box: [enter, leave] [m]; empty when
// it misses (enter > leave).
struct SpraySpan {
  double enter_m = 1.0, leave_m = 0.0;
  const SprayBox* box = nullptr;
};
SpraySpan ray_through(const SprayBox& box, const Eigen::Vector3d& origin,
                      const Eigen::Vector3d& direction);
// Two-way transmission exp(-2 alpha L) of the spray in front of range r_m, L the path inside
// each span before r_m.
double spray_transmission(const std::vector<SpraySpan>& spans, double r_m);

}  // namespace lb
