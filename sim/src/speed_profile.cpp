#include <algorithm>
#include <cmath>
#include <lb/sim/speed_profile.hpp>

namespace lb {

SpeedProfile::SpeedProfile(const Track& track, const SpeedProfileConfig& cfg)
    : length_m_(track.length_m()) {
  const size_t n = std::max<size_t>(8, static_cast<size_t>(std::ceil(length_m_ / cfg.ds_m)));
  ds_m_ = length_m_ / static_cast<double>(n);
  v_mps_.resize(n);
  // Cornering limit v = sqrt(a_lat / |kappa|), taking the tightest curvature within 10 m.
  for (size_t i = 0; i < n; ++i) {
    double kappa = 0.0;
    for (double d = -10.0; d <= 10.0; d += 2.0)
      kappa = std::max(kappa, std::abs(track.at(i * ds_m_ + d).curvature_1pm));
    v_mps_[i] = kappa > 1e-9
                    ? std::min(cfg.max_speed_mps, std::sqrt(cfg.lateral_accel_mps2 / kappa))
                    : cfg.max_speed_mps;
  }
  // Two passes around the closed loop each: braking backwards, accelerating forwards
  // (v^2 = v0^2 + 2 a ds).
  for (int pass = 0; pass < 2; ++pass) {
    for (size_t k = 2 * n; k-- > 0;) {
      const size_t i = k % n, next = (k + 1) % n;
      v_mps_[i] =
          std::min(v_mps_[i], std::sqrt(v_mps_[next] * v_mps_[next] + 2 * cfg.brake_mps2 * ds_m_));
    }
    for (size_t k = 1; k <= 2 * n; ++k) {
      const size_t i = k % n, prev = (k - 1) % n;
      v_mps_[i] =
          std::min(v_mps_[i], std::sqrt(v_mps_[prev] * v_mps_[prev] + 2 * cfg.accel_mps2 * ds_m_));
    }
  }
}

double SpeedProfile::max_speed_mps(double s_m) const {
  const double s = wrap_s(s_m, length_m_);
  const size_t i = static_cast<size_t>(s / ds_m_) % v_mps_.size();
  const size_t j = (i + 1) % v_mps_.size();
  const double a = s / ds_m_ - std::floor(s / ds_m_);
  return (1 - a) * v_mps_[i] + a * v_mps_[j];
}

}  // namespace lb
