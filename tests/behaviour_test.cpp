#include <gtest/gtest.h>

#include <lb/scenarios/phases.hpp>
#include <lb/scenarios/track_yaml.hpp>
#include <lb/sim/behaviour.hpp>

namespace {

constexpr double kLap = 1000.0;

lb::Kinematics at(double s, int lane, double v, double len = 4.0) { return {s, 0.0, v, lane, len}; }

TEST(Gaps, BumperAndCentreAcrossTheLapEnd) {
  const lb::Kinematics a = at(995, 0, 10), b = at(5, 0, 10);
  EXPECT_NEAR(lb::centre_gap_m(a, b, kLap), 10.0, 1e-9);
  EXPECT_NEAR(lb::bumper_gap_m(a, b, kLap), 6.0, 1e-9);
  EXPECT_NEAR(lb::bumper_gap_m(b, a, kLap), -6.0, 1e-9);
}

TEST(Behaviour, NothingBeforeTheFirstTrigger) {
  lb::BehaviourStep cruise;
  cruise.at = {lb::Trigger::Kind::kTime, 5.0};
  cruise.speed_mps = 20;
  lb::BehaviourController c("me", {cruise}, kLap, 3);
  const auto cmd = c.update(1.0, {{"me", at(0, 1, 12)}});
  EXPECT_DOUBLE_EQ(cmd.speed_mps, 12.0);
  EXPECT_EQ(c.active_step(), -1);
  EXPECT_DOUBLE_EQ(c.update(5.0, {{"me", at(0, 1, 12)}}).speed_mps, 20.0);
}

TEST(Behaviour, FollowHoldsTheTimeGap) {
  lb::BehaviourStep follow;
  follow.kind = lb::BehaviourKind::kFollow;
  follow.target = "van";
  follow.time_gap_s = 2.0;
  lb::BehaviourController c("me", {follow}, kLap, 3);
  // At exactly the desired gap (2 s x 10 m/s = 20 m bumper to bumper) it matches the speed.
  auto cmd = c.update(0.0, {{"me", at(0, 0, 10)}, {"van", at(24, 1, 10)}});
  EXPECT_NEAR(cmd.speed_mps, 10.0, 1e-9);
  EXPECT_EQ(cmd.lane, 1);  // joins the target's lane
  // Too close: slower than the target.
  cmd = c.update(0.1, {{"me", at(10, 1, 10)}, {"van", at(24, 1, 10)}});
  EXPECT_LT(cmd.speed_mps, 10.0);
}

// With a lane of its own the follower keeps the gap staggered, one lane beside the target (the
// paper's laterally offset following, docs/paper.md), whatever lane the target is in.
TEST(Behaviour, FollowWithALaneHoldsThatLane) {
  lb::BehaviourStep follow;
  follow.kind = lb::BehaviourKind::kFollow;
  follow.target = "van";
  follow.time_gap_s = 2.0;
  follow.lane = 0;
  lb::BehaviourController c("me", {follow}, kLap, 3);
  auto cmd = c.update(0.0, {{"me", at(0, 0, 10)}, {"van", at(24, 1, 10)}});
  EXPECT_NEAR(cmd.speed_mps, 10.0, 1e-9);  // the same gap rule as in line
  EXPECT_EQ(cmd.lane, 0);
  cmd = c.update(0.1, {{"me", at(4, 0, 10)}, {"van", at(24, 2, 10)}});  // 4 m too close
  EXPECT_NEAR(cmd.speed_mps, 10.0 - 0.4 * 4.0, 1e-9);
  EXPECT_EQ(cmd.lane, 0);
}

TEST(Behaviour, OvertakeRunsPullOutPassPullIn) {
  lb::BehaviourStep ot;
  ot.kind = lb::BehaviourKind::kOvertake;
  ot.target = "van";
  ot.side = +1;
  ot.speed_delta_mps = 5;
  ot.clearance_m = 10;
  ot.speed_mps = 13;
  lb::BehaviourController c("me", {ot}, kLap, 3);
  auto cmd = c.update(0, {{"me", at(0, 0, 10)}, {"van", at(20, 0, 10)}});
  EXPECT_EQ(cmd.lane, 1);
  EXPECT_STREQ(c.overtake_state(), "pull_out");
  cmd = c.update(1, {{"me", at(5, 1, 12)}, {"van", at(25, 0, 10)}});
  EXPECT_STREQ(c.overtake_state(), "pass");
  EXPECT_NEAR(cmd.speed_mps, 15.0, 1e-9);
  cmd = c.update(2, {{"me", at(45, 1, 15)}, {"van", at(30, 0, 10)}});  // 11 m ahead (bumpers)
  EXPECT_STREQ(c.overtake_state(), "pull_in");
  EXPECT_EQ(cmd.lane, 0);
  cmd = c.update(3, {{"me", at(60, 0, 15)}, {"van", at(40, 0, 10)}});
  EXPECT_STREQ(c.overtake_state(), "done");
  cmd = c.update(4, {{"me", at(75, 0, 15)}, {"van", at(50, 0, 10)}});
  EXPECT_DOUBLE_EQ(cmd.speed_mps, 13.0);
}

TEST(Behaviour, ArcLengthTriggerFiresOnCrossingAcrossTheLapEnd) {
  lb::BehaviourStep a, b;
  a.speed_mps = 10;
  b.at = {lb::Trigger::Kind::kArcLength, 2.0};
  b.speed_mps = 20;
  lb::BehaviourController c("me", {a, b}, kLap, 3);
  EXPECT_DOUBLE_EQ(c.update(0, {{"me", at(990, 0, 10)}}).speed_mps, 10.0);
  EXPECT_DOUBLE_EQ(c.update(1, {{"me", at(999, 0, 10)}}).speed_mps, 10.0);
  EXPECT_DOUBLE_EQ(c.update(2, {{"me", at(3, 0, 10)}}).speed_mps, 20.0);
}

TEST(Behaviour, LaneIsClampedToTheRoad) {
  lb::BehaviourStep ot;
  ot.kind = lb::BehaviourKind::kOvertake;
  ot.target = "van";
  ot.side = -1;
  lb::BehaviourController c("me", {ot}, kLap, 3);
  EXPECT_EQ(c.update(0, {{"me", at(0, 0, 10)}, {"van", at(20, 0, 10)}}).lane, 0);
}

TEST(Phases, CountsSwapsWithHysteresis) {
  EXPECT_EQ(lb::count_order_swaps({}), 0);
  EXPECT_EQ(lb::count_order_swaps({10, 5, 0.5, -0.5, 0.4, 8}), 0);  // never beyond 1 m behind
  EXPECT_EQ(lb::count_order_swaps({10, 2, -2, -10, -3, 3, 12}), 2);
}

// The ego at s = 3000 m of Monza, the target `ahead_m` further on, `lanes` lanes to the left
// (3.3 m each), both on the track's centreline offsets.
lb::Phase phase_of(double ahead_m, int lanes, double ego_speed, double target_speed) {
  static const lb::Track track = lb::load_track("monza");
  auto actor = [&](double s, double lateral, double v) {
    lb::ActorState a;
    a.T_world_vehicle.translation().head<2>() = track.point(s, lateral);
    a.s_m = s;
    a.speed_mps = v;
    a.length_m = 4.0;
    return a;
  };
  return lb::classify_phase(track, actor(3000, -3.3, ego_speed),
                            actor(3000 + ahead_m, -3.3 + 3.3 * lanes, target_speed));
}

TEST(Phases, InLineOffsetAndPassingAreTold) {
  EXPECT_EQ(phase_of(20, 0, 11, 11), lb::Phase::kFollowing);
  EXPECT_EQ(phase_of(-20, 0, 11, 11), lb::Phase::kLeading);
  // One lane apart at equal speeds: staggered, not an overtake, however close.
  EXPECT_EQ(phase_of(20, 1, 11, 11), lb::Phase::kOffsetFollowing);
  EXPECT_EQ(phase_of(-20, 1, 11, 11.5), lb::Phase::kOffsetLeading);
  EXPECT_EQ(phase_of(60, 1, 12.5, 11), lb::Phase::kOffsetFollowing);  // beyond the window
  // One passing the other within 40 m: overtaking; bodies overlapping: side by side.
  EXPECT_EQ(phase_of(20, 1, 12.5, 11), lb::Phase::kOvertaking);
  EXPECT_EQ(phase_of(-20, 1, 11, 13), lb::Phase::kOvertaking);
  EXPECT_EQ(phase_of(2, 1, 11, 11), lb::Phase::kSideBySide);
  EXPECT_STREQ(lb::to_string(lb::Phase::kOffsetFollowing), "offset_following");
  EXPECT_STREQ(lb::to_string(lb::Phase::kOffsetLeading), "offset_leading");
}

}  // namespace
