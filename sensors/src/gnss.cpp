#include <algorithm>
#include <cmath>
#include <lb/core/error.hpp>
#include <lb/core/pose.hpp>
#include <lb/sensors/gnss.hpp>
#include <lb/sim/geo.hpp>

namespace lb {
namespace {

constexpr double kEpochTolS = 1e-9;  // ticks like 10 * 0.01 s land a hair under 0.1 s

}  // namespace

const char* to_string(GnssFixState s) {
  switch (s) {
    case GnssFixState::kSingle:
      return "single";
    case GnssFixState::kDgps:
      return "dgps";
    case GnssFixState::kRtkFixed:
      return "rtk_fixed";
    case GnssFixState::kRtkFloat:
      return "rtk_float";
  }
  return "unknown";
}

std::optional<GnssFixState> gnss_fix_state_from_string(const std::string& s) {
  for (GnssFixState st : {GnssFixState::kSingle, GnssFixState::kDgps, GnssFixState::kRtkFixed,
                          GnssFixState::kRtkFloat})
    if (s == to_string(st)) return st;
  return std::nullopt;
}

GnssConfig van_gnss_config(double length_m, double height_m, double lateral_m) {
  GnssConfig c;
  c.lever_arm_m = {-0.5 * length_m + 1.2, lateral_m, height_m + 0.1};
  return c;
}

GnssConfig ego_gnss_config() {
  GnssConfig c;
  c.lever_arm_m = {0.0, 0.0, 1.8};
  c.heading = true;
  return c;
}

GnssReceiver::GnssReceiver(GnssConfig cfg, GeoOrigin origin, std::uint64_t seed)
    : cfg_(std::move(cfg)), origin_(origin), rng_(seed), state_(cfg_.initial_state) {
  if (!(cfg_.rate_hz > 0.0)) throw RuntimeError("GnssReceiver: rate_hz must be > 0");
  if (cfg_.dgps && state_ == GnssFixState::kSingle) state_ = GnssFixState::kDgps;
  for (int i = 0; i < 3; ++i) drift_[i] = normal_(rng_);  // start in the stationary law
}

double GnssReceiver::sigma_h() const {
  switch (state_) {
    case GnssFixState::kRtkFixed:
      return cfg_.fixed_sigma_h_m + 1e-6 * cfg_.fixed_ppm * cfg_.baseline_m;
    case GnssFixState::kRtkFloat:
      return cfg_.float_sigma_h_m;
    case GnssFixState::kDgps:
      return cfg_.dgps_sigma_h_m;
    case GnssFixState::kSingle:
      break;
  }
  return cfg_.single_sigma_h_m;
}

double GnssReceiver::sigma_v() const {
  switch (state_) {
    case GnssFixState::kRtkFixed:
      return cfg_.fixed_sigma_v_m;
    case GnssFixState::kRtkFloat:
      return cfg_.float_sigma_v_m;
    case GnssFixState::kDgps:
      return cfg_.dgps_sigma_v_m;
    case GnssFixState::kSingle:
      break;
  }
  return cfg_.single_sigma_v_m;
}

// Continuous-time Markov chain sampled per epoch: leave with 1-exp(-r_total dt), the
// destination drawn in proportion to its rate. Two draws every epoch keep the stream aligned.
void GnssReceiver::step_state(double dt_s) {
  const double u_leave = uniform_(rng_);
  const double u_dest = uniform_(rng_);
  double r_a = 0.0, r_b = 0.0;
  GnssFixState a = state_, b = state_;
  const GnssFixState single = cfg_.dgps ? GnssFixState::kDgps : GnssFixState::kSingle;
  if (state_ == GnssFixState::kRtkFixed) {
    a = GnssFixState::kRtkFloat, r_a = cfg_.fixed_to_float_per_s;
    b = single, r_b = cfg_.fixed_to_single_per_s;
  } else if (state_ == GnssFixState::kRtkFloat) {
    a = GnssFixState::kRtkFixed, r_a = cfg_.float_to_fixed_per_s;
    b = single, r_b = cfg_.float_to_single_per_s;
  } else {
    a = GnssFixState::kRtkFloat, r_a = cfg_.single_to_float_per_s;
  }
  const double r = r_a + r_b;
  if (r <= 0.0 || u_leave >= 1.0 - std::exp(-r * dt_s)) return;
  state_ = (u_dest * r < r_a) ? a : b;
}

// Exact discretisation of a unit first-order Gauss-Markov process: x' = a x + sqrt(1-a^2) n.
void GnssReceiver::step_noise(double dt_s) {
  const double a = cfg_.drift_tau_s > 0.0 ? std::exp(-dt_s / cfg_.drift_tau_s) : 0.0;
  const double q = std::sqrt(std::max(0.0, 1.0 - a * a));
  for (int i = 0; i < 3; ++i) drift_[i] = a * drift_[i] + q * normal_(rng_);
}

GnssFix GnssReceiver::measure(double epoch_s, const Pose& T_world_vehicle) {
  GnssFix f;
  f.epoch_s = epoch_s;
  f.output_s = epoch_s + cfg_.latency_s;
  f.state = state_;
  f.true_antenna_local_m = T_world_vehicle * cfg_.lever_arm_m;
  const double fd = std::clamp(cfg_.drift_fraction, 0.0, 1.0);
  const double kd = std::sqrt(fd), kw = std::sqrt(1.0 - fd);
  Eigen::Vector3d white;
  for (int i = 0; i < 3; ++i) white[i] = normal_(rng_);
  const Eigen::Vector3d unit_err = kd * drift_ + kw * white;
  f.sigma_h_m = sigma_h();
  f.sigma_v_m = sigma_v();
  const Eigen::Vector3d err(f.sigma_h_m * unit_err.x(), f.sigma_h_m * unit_err.y(),
                            f.sigma_v_m * unit_err.z());
  f.antenna_local_m = f.true_antenna_local_m + err;
  // Local x/y is the UTM grid shifted to the origin, so a local heading is a grid heading.
  const Eigen::Vector2d en = local_to_utm(origin_, f.antenna_local_m.head<2>());
  f.easting_m = en.x();
  f.northing_m = en.y();
  const GeoPoint g = local_to_geo(origin_, f.antenna_local_m);
  f.lat_deg = g.lat_deg;
  f.lon_deg = g.lon_deg;
  f.height_m = g.height_m;
  f.true_heading_rad = yaw_of(T_world_vehicle);
  const double heading_noise = normal_(rng_);  // drawn always: same stream with/without
  if (cfg_.heading)
    f.heading_rad = wrap_angle(f.true_heading_rad + cfg_.heading_sigma_rad * heading_noise);
  const bool rtk = state_ == GnssFixState::kRtkFixed || state_ == GnssFixState::kRtkFloat;
  f.satellites = rtk ? cfg_.satellites : std::max(4, cfg_.satellites - 4);
  f.hdop = cfg_.hdop;
  f.utc_s_of_day = std::fmod(cfg_.utc_start_s + epoch_s, 86400.0);
  return f;
}

std::vector<GnssFix> GnssReceiver::update(double t_s, const Pose& T_world_vehicle) {
  const double dt_s = 1.0 / cfg_.rate_hz;
  if (!started_) {
    next_epoch_ = static_cast<std::uint64_t>(std::max(0.0, std::ceil(t_s * cfg_.rate_hz - 1e-6)));
    last_t_s_ = t_s;
    last_pose_ = T_world_vehicle;
  }
  for (;; ++next_epoch_) {
    const double te = static_cast<double>(next_epoch_) * dt_s;
    if (te > t_s + kEpochTolS) break;
    const double span = t_s - last_t_s_;
    const double alpha = span > 0.0 ? std::clamp((te - last_t_s_) / span, 0.0, 1.0) : 1.0;
    if (started_) {
      step_state(dt_s);
      step_noise(dt_s);
    }
    started_ = true;
    pending_.push_back(measure(te, interpolate(last_pose_, T_world_vehicle, alpha)));
  }
  started_ = true;
  last_t_s_ = t_s;
  last_pose_ = T_world_vehicle;
  std::vector<GnssFix> out;
  while (!pending_.empty() && pending_.front().output_s <= t_s + kEpochTolS) {
    out.push_back(pending_.front());
    pending_.pop_front();
  }
  return out;
}

}  // namespace lb
