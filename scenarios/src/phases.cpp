#include <cmath>
#include <lb/scenarios/phases.hpp>

namespace lb {

const char* to_string(Phase p) {
  switch (p) {
    case Phase::kFollowing:
      return "following";
    case Phase::kLeading:
      return "leading";
    case Phase::kOvertaking:
      return "overtaking";
    case Phase::kSideBySide:
      return "side_by_side";
    case Phase::kOffsetFollowing:
      return "offset_following";
    case Phase::kOffsetLeading:
      return "offset_leading";
  }
  return "?";
}

double along_track_gap_m(const Track& track, const ActorState& ego, const ActorState& target) {
  const double L = track.length_m();
  double d = std::fmod(target.s_m - ego.s_m, L);
  if (d > L / 2) d -= L;
  if (d <= -L / 2) d += L;
  return d;
}

Phase classify_phase(const Track& track, const ActorState& ego, const ActorState& target,
                     const PhaseConfig& cfg) {
  const double lat_ego = track.project(ego.T_world_vehicle.translation().head<2>()).lateral_m;
  const double lat_tgt = track.project(target.T_world_vehicle.translation().head<2>()).lateral_m;
  const bool same_lane =
      std::abs(lat_ego - lat_tgt) < cfg.same_lane_fraction * track.description().lane_width_m;
  const double d = along_track_gap_m(track, ego, target);
  if (!same_lane) {
    if (std::abs(d) < 0.5 * (ego.length_m + target.length_m) + cfg.side_margin_m)
      return Phase::kSideBySide;
    if (std::abs(d) < cfg.overtake_window_m &&
        std::abs(target.speed_mps - ego.speed_mps) >= cfg.overtake_min_speed_diff_mps)
      return Phase::kOvertaking;
    return d >= 0 ? Phase::kOffsetFollowing : Phase::kOffsetLeading;
  }
  return d >= 0 ? Phase::kFollowing : Phase::kLeading;
}

int count_order_swaps(const std::vector<double>& gaps_m, double hysteresis_m) {
  int swaps = 0, sign = 0;
  for (double g : gaps_m) {
    if (std::abs(g) < hysteresis_m) continue;
    const int s = g > 0 ? 1 : -1;
    if (sign != 0 && s != sign) ++swaps;
    sign = s;
  }
  return swaps;
}

}  // namespace lb
