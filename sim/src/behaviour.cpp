#include <algorithm>
#include <cmath>
#include <lb/sim/behaviour.hpp>
#include <stdexcept>

namespace lb {
namespace {

constexpr double kFollowGain_1ps = 0.4;  // speed correction per metre of gap error
constexpr double kSideGain_1ps = 0.6;    // same, holding side by side

}  // namespace

const char* to_string(BehaviourKind k) {
  switch (k) {
    case BehaviourKind::kCruise:
      return "cruise";
    case BehaviourKind::kFollow:
      return "follow";
    case BehaviourKind::kOvertake:
      return "overtake";
    case BehaviourKind::kLetOvertake:
      return "let_overtake";
    case BehaviourKind::kSideBySide:
      return "side_by_side";
    case BehaviourKind::kChangeLane:
      return "change_lane";
  }
  return "?";
}

double centre_gap_m(const Kinematics& self, const Kinematics& other, double lap_length_m) {
  double d = std::fmod(other.s_m - self.s_m, lap_length_m);
  if (d > lap_length_m / 2) d -= lap_length_m;
  if (d <= -lap_length_m / 2) d += lap_length_m;
  return d;
}

double bumper_gap_m(const Kinematics& self, const Kinematics& other, double lap_length_m) {
  const double d = centre_gap_m(self, other, lap_length_m);
  const double half = 0.5 * (self.length_m + other.length_m);
  return d >= 0 ? d - half : d + half;
}

BehaviourController::BehaviourController(std::string self_name, std::vector<BehaviourStep> timeline,
                                         double lap_length_m, int lane_count)
    : self_(std::move(self_name)),
      timeline_(std::move(timeline)),
      lap_m_(lap_length_m),
      lane_count_(lane_count) {}

int BehaviourController::clamp_lane(int lane) const {
  return std::clamp(lane, 0, std::max(0, lane_count_ - 1));
}

const char* BehaviourController::overtake_state() const {
  switch (overtake_) {
    case Overtake::kPullOut:
      return "pull_out";
    case Overtake::kPass:
      return "pass";
    case Overtake::kPullIn:
      return "pull_in";
    case Overtake::kDone:
      return "done";
  }
  return "?";
}

bool BehaviourController::triggered(const BehaviourStep& step, double t_s, const Kinematics& self,
                                    const std::map<std::string, Kinematics>& everyone) const {
  switch (step.at.kind) {
    case Trigger::Kind::kTime:
      return t_s + 1e-9 >= step.at.value;
    case Trigger::Kind::kArcLength: {
      if (last_s_m_ < 0) return false;
      // Crossed value between the last tick and this one (the loop may wrap in between).
      const double a = last_s_m_, b = self.s_m, v = step.at.value;
      return a <= b ? (a < v && v <= b) : (a < v || v <= b);
    }
    case Trigger::Kind::kGapBelow:
    case Trigger::Kind::kGapAbove: {
      const auto it = everyone.find(step.target);
      if (it == everyone.end()) return false;
      const double gap = bumper_gap_m(self, it->second, lap_m_);
      return step.at.kind == Trigger::Kind::kGapBelow ? gap < step.at.value : gap > step.at.value;
    }
  }
  return false;
}

DriveCommand BehaviourController::update(double t_s,
                                         const std::map<std::string, Kinematics>& everyone) {
  const auto me = everyone.find(self_);
  if (me == everyone.end()) throw std::logic_error("behaviour: unknown vehicle " + self_);
  const Kinematics& self = me->second;
  // Steps fire in order: the next one starts once its trigger holds.
  while (active_ + 1 < static_cast<int>(timeline_.size()) &&
         triggered(timeline_[active_ + 1], t_s, self, everyone)) {
    ++active_;
    overtake_ = Overtake::kPullOut;
    home_lane_ = -1;
  }
  last_s_m_ = self.s_m;
  if (active_ < 0) {
    last_ = {self.speed_mps, self.lane};
    return last_;
  }
  last_ = command(timeline_[active_], self, everyone);
  last_.lane = clamp_lane(last_.lane);
  last_.speed_mps = std::max(0.0, last_.speed_mps);
  return last_;
}

DriveCommand BehaviourController::command(const BehaviourStep& step, const Kinematics& self,
                                          const std::map<std::string, Kinematics>& everyone) {
  const auto it = everyone.find(step.target);
  const Kinematics* other = it == everyone.end() ? nullptr : &it->second;
  const int keep_lane = step.lane >= 0 ? step.lane : last_.lane;
  switch (step.kind) {
    case BehaviourKind::kCruise:
    case BehaviourKind::kChangeLane:
    case BehaviourKind::kLetOvertake:
      return {step.speed_mps, keep_lane};
    case BehaviourKind::kFollow: {
      if (!other) return {step.speed_mps, keep_lane};
      // Constant time-gap policy: v = v_target + k (gap - desired).
      const double desired =
          step.distance_gap_m > 0 ? step.distance_gap_m : step.time_gap_s * other->speed_mps;
      const double gap = bumper_gap_m(self, *other, lap_m_);
      // lane >= 0: follow staggered, in a lane of its own (the paper's laterally offset
      // following, docs/paper.md); -1: in line, in the target's lane.
      return {other->speed_mps + kFollowGain_1ps * (gap - desired),
              step.lane >= 0 ? step.lane : other->lane};
    }
    case BehaviourKind::kSideBySide: {
      if (!other) return {step.speed_mps, keep_lane};
      const double d = centre_gap_m(self, *other, lap_m_);
      return {other->speed_mps + kSideGain_1ps * d, other->lane + step.side};
    }
    case BehaviourKind::kOvertake:
      if (!other) return {step.speed_mps, keep_lane};
      return overtake(step, self, *other);
  }
  return last_;
}

DriveCommand BehaviourController::overtake(const BehaviourStep& step, const Kinematics& self,
                                           const Kinematics& other) {
  // The lanes are latched when the manoeuvre starts, so the two vehicles never chase each
  // other's lane changes.
  if (home_lane_ < 0) home_lane_ = other.lane;
  const int pass_lane = clamp_lane(home_lane_ + step.side);
  const double pass_speed = other.speed_mps + step.speed_delta_mps;
  const double ahead_gap = -bumper_gap_m(self, other, lap_m_);  // > 0 once ahead of the other
  // Advance the manoeuvre first, so this tick's command belongs to the new state.
  if (overtake_ == Overtake::kPullOut && self.lane == pass_lane) overtake_ = Overtake::kPass;
  if (overtake_ == Overtake::kPass && ahead_gap >= step.clearance_m) overtake_ = Overtake::kPullIn;
  if (overtake_ == Overtake::kPullIn && self.lane == home_lane_) overtake_ = Overtake::kDone;
  switch (overtake_) {
    case Overtake::kPullOut:
      return {other.speed_mps + 0.5 * step.speed_delta_mps, pass_lane};
    case Overtake::kPass:
      return {pass_speed, pass_lane};
    case Overtake::kPullIn:
      return {pass_speed, other.lane};
    case Overtake::kDone:
      break;
  }
  // Back in the lane ahead of the other: hold the step's own speed from here on.
  return {step.speed_mps, home_lane_};
}

}  // namespace lb
