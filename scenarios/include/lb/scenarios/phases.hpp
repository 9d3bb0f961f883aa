#pragma once
// The relative situation of the target as seen from the ego (issue 3), from the exact poses.
#include <lb/core/types.hpp>
#include <lb/sim/track.hpp>
#include <string>
#include <vector>

namespace lb {

enum class Phase {
  kFollowing,
  kLeading,
  kOvertaking,
  kSideBySide,
  kOffsetFollowing,
  kOffsetLeading
};
const char* to_string(Phase p);

struct PhaseConfig {
  double same_lane_fraction = 0.6;  // same lane when |lateral difference| < this * lane width
  double side_margin_m = 1.0;       // side by side: bodies overlap along the track within this
  double overtake_window_m = 40.0;  // in different lanes and this close (centres): overtaking
  double overtake_min_speed_diff_mps = 1.0;  // ... while the speeds differ by at least this
                                             // (the gap closes by a car length in 5 s) [m/s]
};

// following: ego behind the target in the same lane (in line: the paper's vehicle following);
// leading: ego ahead in the same lane; side_by_side: different lanes, bodies overlapping along
// the track; overtaking: different lanes, close and one faster than the other (pulling out,
// passing, pulling in); offset_following / offset_leading: different lanes otherwise, ego
// behind / ahead (staggered, laterally offset driving: the target seen as an L-shape).
Phase classify_phase(const Track& track, const ActorState& ego, const ActorState& target,
                     const PhaseConfig& cfg = {});

// Signed centre distance from ego to target along the track (+ = target ahead) [m].
double along_track_gap_m(const Track& track, const ActorState& ego, const ActorState& target);

// Number of times the order along the track swapped in a sequence of signed gaps; a sign must
// hold beyond `hysteresis_m` to count (noise near zero is not a swap).
int count_order_swaps(const std::vector<double>& gaps_m, double hysteresis_m = 1.0);

}  // namespace lb
