#pragma once
// The ray-casting LiDAR emulator: one revolution of a rotating sensor through an RayScene,
// every firing at its own time and sensor pose (motion during the sweep), with range noise,
// quantisation, dropouts, an intensity model and optional beam divergence (docs/lidar.md).
#include <cstdint>
#include <lb/core/types.hpp>
#include <lb/sensors/lidar_faults.hpp>
#include <lb/sensors/lidar_spec.hpp>
#include <lb/sensors/lidar_weather.hpp>
#include <lb/sim/ray_cast.hpp>
#include <lb/sim/ray_scene.hpp>
#include <optional>
#include <string>
#include <vector>

namespace lb {

// Roof mount: sensor axes = vehicle axes, 1.8 m above the road over the vehicle centre.
SensorMount default_roof_mount();

struct LidarConfig {
  LidarSpec spec = vlp16_spec();
  double rotation_hz = 10.0;                        // [Hz], within the spec's range
  ReturnMode return_mode = ReturnMode::kStrongest;  // must be one the spec supports
  std::optional<double> range_noise_sigma_m;        // overrides spec.range_noise_sigma_m [m]
  double dropout_probability = 0.0;                 // chance a return is lost [0..1]
  double min_return_power = 1e-6;                   // weakest detectable rho*cos(theta)/r^2 [1/m^2]
  double min_intensity = 0.0;                       // returns reporting less are dropped [0..255]
  int divergence_rays = 0;  // sub-rays per beam across the divergence cone; 0/1 = off
  bool deskew = false;      // true: points in the sensor frame at the sweep end
  std::uint64_t seed = 1;   // with the frame index, seeds every random draw
  SensorMount mount = default_roof_mount();
  RayPath ray_path = RayPath::kPacket16;  // the faster path (bench/lidar_bench.cpp)
  // Firing sequences cast together, rays laid out laser-major so a 16-wide packet is one laser
  // over 16 consecutive firings (coherent); 1 = one packet per firing (all lasers, a 30-degree
  // fan). Only the speed depends on it: the points are the same to float rounding
  // (tests/lidar_paths_test.cpp).
  int block_sequences = 16;
  LidarFaults faults;  // dead lasers, blocked sector, dirty window, miscalibration; none default
  Weather weather;     // fog and rain between the sensor and its targets; clear by default

  double noise_sigma_m() const { return range_noise_sigma_m.value_or(spec.range_noise_sigma_m); }
};

// Throws ConfigError (file "lidar config") for values outside what the spec allows.
void validate(const LidarConfig& config);
// The one rule for a rotation rate: "" when `hz` is within the spec's rotation_hz min..max, else
// why not. validate() applies it, and the scenario loader reports it at the field's line.
std::string rotation_hz_problem(const LidarSpec& spec, double hz);

class LidarScanner {
 public:
  explicit LidarScanner(LidarConfig config);

  // One revolution over [t_start_s, t_start_s + 1/f). The scene's actor motions must already
  // span that interval (ray time 0 = sweep start, 1 = sweep end). Firings lie on a grid of
  // whole sequence periods since t = 0, so back-to-back sweeps neither overlap nor leave gaps.
  // `spray`: the vehicles that throw up spray (used when the weather has spray on a wet road).
  LidarFrame scan(const RayScene& scene, const Pose& T_world_sensor_start,
                  const Pose& T_world_sensor_end, double t_start_s, std::uint64_t frame_index,
                  const std::vector<SprayEmitter>& spray = {}) const;

  double sweep_period_s() const { return 1.0 / config_.rotation_hz; }
  const LidarConfig& config() const { return config_; }

 private:
  LidarConfig config_;
  std::vector<double> ring_gains_;       // intensity gain by ring (faults; empty when none)
  std::vector<std::uint8_t> ring_dead_;  // 1 for a dead ring (faults; empty when none)
  Atmosphere atmosphere_;                // inactive in clear weather
};

// The firing sequences of one sweep: n in [first, end), sequence n starting at n * period_s,
// those that start inside [t_start_s, t_start_s + 1/f).
struct FiringGrid {
  long long first = 0;
  long long end = 0;
  double period_s = 0.0;  // sequence period [s]
};
FiringGrid firing_grid(const LidarConfig& config, double t_start_s);
// When each laser (by id) fires after the start of its sequence [s].
std::vector<double> laser_firing_offsets_s(const LidarSpec& spec);

// Sensor azimuth [rad] of a firing at `t_since_sweep_start_s`, clockwise from +x (Velodyne's
// convention; the sweep starts at azimuth 0 = straight ahead).
double firing_azimuth_rad(const LidarConfig& config, double t_since_sweep_start_s);

}  // namespace lb
