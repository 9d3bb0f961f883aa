#pragma once
// Driving behaviours composed on a timeline (issue 3): cruise, follow, overtake, let the other
// overtake, hold side-by-side, change lane. Pure logic: given where everyone is, each
// controller says what speed and lane its vehicle should aim for; the traffic layer turns that
// into SUMO commands.
#include <map>
#include <string>
#include <vector>

namespace lb {

enum class BehaviourKind { kCruise, kFollow, kOvertake, kLetOvertake, kSideBySide, kChangeLane };
const char* to_string(BehaviourKind k);

// When a timeline step starts.
struct Trigger {
  enum class Kind { kTime, kArcLength, kGapBelow, kGapAbove };
  Kind kind = Kind::kTime;
  double value = 0.0;  // [s] for time, [m] for arc length and gaps
};

struct BehaviourStep {
  Trigger at;
  BehaviourKind kind = BehaviourKind::kCruise;
  std::string target;            // the other vehicle (follow, overtake, let_overtake, side_by_side)
  double speed_mps = 15.0;       // cruise, let_overtake, change_lane; overtake: speed after it
  double time_gap_s = 1.5;       // follow: bumper gap = time_gap * target speed ...
  double distance_gap_m = 0.0;   // ... or this fixed bumper gap when > 0
  int side = +1;                 // overtake, side_by_side: +1 left, -1 right
  double speed_delta_mps = 5.0;  // overtake: how much faster than the target while passing
  double clearance_m = 8.0;      // overtake: bumper gap ahead of the target before pulling in
  int lane = -1;                 // cruise, change_lane, let_overtake: lane to hold (0 rightmost;
                                 // -1 keep); follow: lane to hold (-1: the target's)
};

// What a controller needs to know of a vehicle.
struct Kinematics {
  double s_m = 0.0;        // arc length along the track, wrapped to [0, lap)
  double lateral_m = 0.0;  // left of the centreline
  double speed_mps = 0.0;
  int lane = 0;  // the lane whose centre is nearest
  double length_m = 0.0;
};

struct DriveCommand {
  double speed_mps = 0.0;
  int lane = 0;
};

// Signed bumper-to-bumper gap from `self` to `other` along the track: positive when the other
// is ahead; negative overlap means side by side.
double bumper_gap_m(const Kinematics& self, const Kinematics& other, double lap_length_m);
// Signed centre distance from self to other along the track, in (-lap/2, lap/2].
double centre_gap_m(const Kinematics& self, const Kinematics& other, double lap_length_m);

class BehaviourController {
 public:
  BehaviourController(std::string self_name, std::vector<BehaviourStep> timeline,
                      double lap_length_m, int lane_count);

  // Advances the timeline (triggers) and returns the command for this tick.
  DriveCommand update(double t_s, const std::map<std::string, Kinematics>& everyone);

  // Index of the active step (-1 before the first trigger) and the overtake's state.
  int active_step() const { return active_; }
  const char* overtake_state() const;

 private:
  enum class Overtake { kPullOut, kPass, kPullIn, kDone };
  bool triggered(const BehaviourStep& step, double t_s, const Kinematics& self,
                 const std::map<std::string, Kinematics>& everyone) const;
  DriveCommand command(const BehaviourStep& step, const Kinematics& self,
                       const std::map<std::string, Kinematics>& everyone);
  DriveCommand overtake(const BehaviourStep& step, const Kinematics& self, const Kinematics& other);
  int clamp_lane(int lane) const;

  std::string self_;
  std::vector<BehaviourStep> timeline_;
  double lap_m_;
  int lane_count_;
  int active_ = -1;
  Overtake overtake_ = Overtake::kPullOut;
  int home_lane_ = -1;  // the lane an overtake starts from and returns to
  double last_s_m_ = -1.0;
  DriveCommand last_{0.0, 0};
};

}  // namespace lb
