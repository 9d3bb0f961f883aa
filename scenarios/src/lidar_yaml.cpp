#include <algorithm>
#include <cmath>
#include <filesystem>
#include <lb/core/limits.hpp>
#include <lb/core/types.hpp>
#include <lb/scenarios/lidar_yaml.hpp>

namespace lb {
namespace {

constexpr double kDegToRad = M_PI / 180.0;
// Rays a second a LiDAR spec may cast: 1.5 times the densest spinning sensor sold (Ouster
// OS-128 at 2048 x 20 Hz, 2.6 M); the ray caster does about 2 M a second on one core
// (1.6e8 took 80 s), so a simulated second stays within a few seconds of wall time.
constexpr double kMaxLidarRaysPerSecond = 4e6;

std::vector<double> read_list(const Fields& f, const std::string& key, std::size_t n,
                              bool required) {
  std::vector<double> v;
  if (required)
    f.req(key, v);
  else
    f.opt(key, v);
  if (v.empty() && !required) v.assign(n, 0.0);
  if (v.size() != n) f.fail(key, "needs " + std::to_string(n) + " values, one per laser");
  return v;
}

void read_lasers(const Fields& f, LidarSpec& s) {
  std::vector<double> el;
  f.req("elevation_deg", el);
  if (el.empty()) f.fail("elevation_deg", "needs at least one laser");
  const auto az = read_list(f, "azimuth_offset_deg", el.size(), false);
  const auto dz = read_list(f, "vertical_offset_m", el.size(), false);
  for (std::size_t i = 0; i < el.size(); ++i) {
    if (!(el[i] >= -90.0 && el[i] <= 90.0)) f.fail("elevation_deg", "angles must be in [-90, 90]");
    if (!(std::abs(az[i]) <= 180.0)) f.fail("azimuth_offset_deg", "angles must be in [-180, 180]");
    if (!(std::abs(dz[i]) <= 1.0)) f.fail("vertical_offset_m", "offsets must be in [-1, 1] m");
    s.lasers.push_back({el[i], az[i], dz[i]});
  }
  f.opt("firing_order", s.firing_order);
  if (!s.firing_order.empty()) {
    std::vector<bool> seen(s.lasers.size(), false);
    if (s.firing_order.size() != s.lasers.size()) f.fail("firing_order", "must list every laser");
    for (int id : s.firing_order) {
      if (id < 0 || id >= s.laser_count() || seen[id]) f.fail("firing_order", "not a permutation");
      seen[id] = true;
    }
  }
}

// Each timing field can be in range while together they ask for more rays than a run can
// cast (1e6 sequences a revolution: 2.2 GB, 80 s a simulated second) or a sequence period
// that overflows the firing counter (1e-300 s). Rays a second at the fastest rotation bound
// the time; one revolution's points at the slowest (x2, dual return) bound the frame.
void check_ray_budget(const Fields& f, const LidarSpec& s) {
  const std::string key =
      s.sequences_per_revolution > 0 ? "sequences_per_revolution" : "sequence_period_s";
  const double lasers = s.laser_count();
  const double rays_per_s = s.sequences_per_revolution > 0
                                ? lasers * s.sequences_per_revolution * s.rotation_hz_max
                                : lasers / s.sequence_period_s;
  if (!(rays_per_s <= kMaxLidarRaysPerSecond))
    f.fail(key, "gives " + std::to_string(std::llround(std::min(rays_per_s, 1e18))) +
                    " rays a second, over the limit of " +
                    std::to_string(static_cast<long long>(kMaxLidarRaysPerSecond)));
  const double frame_bytes = rays_per_s / s.rotation_hz_min * 2.0 * sizeof(LidarPoint);
  if (!(frame_bytes <= double(kBufferBudgetBytes)))
    f.fail(key, "one revolution at rotation_hz.min takes " +
                    std::to_string(static_cast<long long>(frame_bytes / double(1 << 20))) +
                    " MiB of points, over the " + std::to_string(kBufferBudgetBytes >> 20) +
                    " MiB budget of one buffer");
}

void read_timing(const Fields& f, LidarSpec& s) {
  f.opt("lasers_per_firing", s.lasers_per_firing);
  f.check_range("lasers_per_firing", s.lasers_per_firing, 1, s.laser_count());
  f.opt("firing_period_s", s.firing_period_s).opt("sequence_period_s", s.sequence_period_s);
  f.opt("sequences_per_revolution", s.sequences_per_revolution);
  f.check_range("firing_period_s", s.firing_period_s, 0.0, 1e-3);
  f.check_range("sequences_per_revolution", s.sequences_per_revolution, 0, 1e6);
  if (s.sequences_per_revolution == 0) {
    f.check_positive("sequence_period_s", s.sequence_period_s);
    if (s.firing_period_s * (s.firings_per_sequence() - 1) >= s.sequence_period_s)
      f.fail("sequence_period_s", "shorter than its firings");
  }
  const Fields r = f.child("rotation_hz");
  r.req("default", s.rotation_hz_default)
      .req("min", s.rotation_hz_min)
      .req("max", s.rotation_hz_max);
  // Below 0.1 Hz a revolution outlasts most scenarios (0 frames) and its frame the budget.
  r.check_range("min", s.rotation_hz_min, 0.1, 1000.0);
  r.check_range("max", s.rotation_hz_max, s.rotation_hz_min, 1000.0);
  r.check_range("default", s.rotation_hz_default, s.rotation_hz_min, s.rotation_hz_max);
  r.finish();
  f.opt("clockwise", s.clockwise);
  check_ray_budget(f, s);
}

}  // namespace

LidarSpec read_lidar_spec(const Fields& f) {
  LidarSpec s;
  f.req("name", s.name);
  read_lasers(f, s);
  read_timing(f, s);
  f.opt("min_range_m", s.min_range_m).opt("max_range_m", s.max_range_m);
  f.check_range("min_range_m", s.min_range_m, 0.0, 1e4);
  f.check_range("max_range_m", s.max_range_m, s.min_range_m + 1e-6, 1e4);
  f.opt("range_resolution_m", s.range_resolution_m)
      .opt("range_noise_sigma_m", s.range_noise_sigma_m);
  f.check_range("range_resolution_m", s.range_resolution_m, 0.0, 1.0);
  f.check_range("range_noise_sigma_m", s.range_noise_sigma_m, 0.0, 10.0);
  f.opt("beam_divergence_rad", s.beam_divergence_rad).opt("wavelength_nm", s.wavelength_nm);
  f.check_range("beam_divergence_rad", s.beam_divergence_rad, 0.0, 0.1);
  f.check_positive("wavelength_nm", s.wavelength_nm);
  std::vector<std::string> modes;
  f.req("return_modes", modes);
  s.return_modes.clear();
  for (const auto& m : modes) {
    const auto rm = parse_return_mode(m);
    if (!rm) f.fail("return_modes", "'" + m + "' is not strongest, last or dual");
    s.return_modes.push_back(*rm);
  }
  if (s.return_modes.empty()) f.fail("return_modes", "needs at least one mode");
  f.opt("packet_product_id", s.packet_product_id);
  f.check_range("packet_product_id", s.packet_product_id, 0, 255);
  f.finish();
  return s;
}

LidarSpec load_lidar_spec(const std::string& name_or_path) {
  const bool is_path =
      name_or_path.find('/') != std::string::npos ||
      (name_or_path.size() > 5 && name_or_path.compare(name_or_path.size() - 5, 5, ".yaml") == 0);
  const std::string dir = std::string(LB_SOURCE_DIR) + "/sensors/models";
  const std::string path = is_path ? name_or_path : dir + "/" + name_or_path + ".yaml";
  if (!is_path && !std::filesystem::is_regular_file(path))
    throw ConfigError(path, 0, "",
                      "no such model (models: " + yaml_names_in(dir) + "; or a spec file path)");
  return read_lidar_spec(Fields(load_yaml_file(path), path));
}

namespace {

void read_mount(const Fields& m, SensorMount& mount) {
  Eigen::Vector3d t = mount.T_vehicle_sensor.translation();
  double roll = 0.0, pitch = 0.0, yaw = 0.0;
  m.opt("x_m", t.x()).opt("y_m", t.y()).opt("z_m", t.z());
  m.opt("roll_deg", roll).opt("pitch_deg", pitch).opt("yaw_deg", yaw);
  // On the vehicle: within 50 m of its origin, at most 10 m above or below it.
  m.check_range("x_m", t.x(), -50.0, 50.0);
  m.check_range("y_m", t.y(), -50.0, 50.0);
  m.check_range("z_m", t.z(), -10.0, 10.0);
  for (const char* k : {"roll_deg", "pitch_deg", "yaw_deg"})
    m.check_range(k, k[0] == 'r' ? roll : k[0] == 'p' ? pitch : yaw, -180.0, 180.0);
  mount.height_above_ground_m = t.z();  // the vehicle frame's origin is on the ground
  m.opt("height_above_ground_m", mount.height_above_ground_m);
  m.check_range("height_above_ground_m", mount.height_above_ground_m, 0.0, 10.0);
  mount.T_vehicle_sensor = Pose::Identity();
  mount.T_vehicle_sensor.linear() =
      (Eigen::AngleAxisd(yaw * kDegToRad, Eigen::Vector3d::UnitZ()) *
       Eigen::AngleAxisd(pitch * kDegToRad, Eigen::Vector3d::UnitY()) *
       Eigen::AngleAxisd(roll * kDegToRad, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  mount.T_vehicle_sensor.translation() = t;
  m.finish();
}

}  // namespace

void read_lidar_config(const Fields& f, LidarConfig& out) {
  if (f.has("model")) {
    std::string model;
    f.req("model", model);
    try {
      out.spec = load_lidar_spec(model);
    } catch (const ConfigError& e) {
      f.fail("model", std::string("cannot load '") + model + "': " + e.what());
    }
    out.rotation_hz = out.spec.rotation_hz_default;
  }
  f.opt("rotation_hz", out.rotation_hz);
  // validate()'s rule (sensors), reported here at the field's line.
  if (const std::string why = rotation_hz_problem(out.spec, out.rotation_hz); !why.empty())
    f.fail("rotation_hz", why);
  if (f.has("return_mode")) {
    std::string m;
    f.req("return_mode", m);
    const auto rm = parse_return_mode(m);
    if (!rm) f.fail("return_mode", "'" + m + "' is not strongest, last or dual");
    if (!out.spec.supports(*rm))
      f.fail("return_mode", "the " + out.spec.name + " has no " + m + " mode");
    out.return_mode = *rm;
  }
  f.node("return_mode");
  if (f.has("range_noise_sigma_m")) {
    double s = 0.0;
    f.req("range_noise_sigma_m", s);
    f.check_range("range_noise_sigma_m", s, 0.0, 10.0);
    out.range_noise_sigma_m = s;
  }
  f.node("range_noise_sigma_m");
  f.opt("dropout_probability", out.dropout_probability);
  f.check_range("dropout_probability", out.dropout_probability, 0.0, 1.0);
  f.opt("min_return_power", out.min_return_power).opt("min_intensity", out.min_intensity);
  f.check_range("min_return_power", out.min_return_power, 0.0, 1e6);
  f.check_range("min_intensity", out.min_intensity, 0.0, 255.0);
  f.opt("divergence_rays", out.divergence_rays);
  f.check_range("divergence_rays", out.divergence_rays, 0, 64);
  f.opt("deskew", out.deskew).opt("seed", out.seed);
  if (f.has("mount")) read_mount(f.child("mount"), out.mount);
  f.node("mount");
  if (f.has("faults")) read_lidar_faults(f.child("faults"), out.faults, out.spec.laser_count());
  f.node("faults");
  f.node("model");
  f.finish();
}

}  // namespace lb
