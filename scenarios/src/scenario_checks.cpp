#include "scenario_checks.hpp"

#include <cmath>
#include <lb/core/folder_name.hpp>
#include <sstream>
#include <tuple>

namespace lb {
namespace {

// Road vehicles on a circuit; a day of simulated time.
constexpr double kMaxDuration_s = 86400.0;  // [s]
constexpr double kMinStep_s = 0.001;        // [s] SUMO's smallest step length
constexpr double kMaxSpeed_mps = 150.0;     // [m/s] 540 km/h, above any road vehicle
constexpr double kMaxAccel_mps2 = 50.0;     // [m/s^2] 5 g
constexpr double kMaxGap_s = 60.0;          // [s] time gaps, lane-change durations
constexpr double kMaxDistance_m = 1000.0;   // [m] gaps and clearances

std::string number(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

// v in [0, hi] (`positive`: (0, hi]); the message says which side was crossed.
void check_bound(const Fields& f, const std::string& key, double v, double hi, const char* unit,
                 bool positive = false) {
  if (positive ? !(v > 0) : !(v >= 0))
    f.fail(key, positive ? "must be positive" : "must not be negative");
  if (!(v <= hi)) f.fail(key, "must be at most " + number(hi) + " " + unit);
}

}  // namespace

void check_top_level(const Fields& f, const ScenarioConfig& cfg) {
  if (const std::string why = folder_name_problem(cfg.name); !why.empty()) f.fail("name", why);
  check_bound(f, "duration_s", cfg.duration_s, kMaxDuration_s, "s (a day)", true);
  if (!(cfg.traffic.step_s >= kMinStep_s && cfg.traffic.step_s <= 1.0))
    f.fail("step_s", "must be in [0.001, 1] s (SUMO's step length)");
  check_bound(f, "lane_change_duration_s", cfg.traffic.lane_change_duration_s, kMaxGap_s, "s",
              true);
  check_bound(f, "lateral_accel_mps2", cfg.traffic.profile.lateral_accel_mps2, kMaxAccel_mps2,
              "m/s^2", true);
  if (cfg.target == cfg.ego) f.fail("target", "must not be the ego ('" + cfg.ego + "')");
}

void check_vehicle_type(const Fields& f, const VehicleType& t) {
  const std::tuple<const char*, double, double, const char*> checks[] = {
      {"length_m", t.length_m, 50.0, "m"},
      {"width_m", t.width_m, 10.0, "m"},
      {"height_m", t.height_m, 10.0, "m"},
      {"max_speed_mps", t.max_speed_mps, kMaxSpeed_mps, "m/s"},
      {"accel_mps2", t.accel_mps2, kMaxAccel_mps2, "m/s^2"},
      {"decel_mps2", t.decel_mps2, kMaxAccel_mps2, "m/s^2"}};
  for (const auto& [key, v, hi, unit] : checks)
    if (f.has(key)) check_bound(f, key, v, hi, unit, true);  // the presets are in range
}

void check_start(const Fields& start, double speed_mps, double offset_m, double lap_m) {
  check_bound(start, "speed_mps", speed_mps, kMaxSpeed_mps, "m/s");
  if (!(std::abs(offset_m) <= lap_m))
    start.fail("offset_m", "more than one lap (" + number(lap_m) + " m)");
}

void check_trigger(const Fields& at, const Trigger& t, double lap_m) {
  switch (t.kind) {
    case Trigger::Kind::kTime:
      check_bound(at, "t_s", t.value, kMaxDuration_s, "s");
      break;
    case Trigger::Kind::kArcLength:
      if (!(t.value >= 0 && t.value < lap_m))
        at.fail("s_m", "outside the lap [0, " + number(lap_m) + ")");
      break;
    case Trigger::Kind::kGapBelow:
    case Trigger::Kind::kGapAbove:
      if (!(std::abs(t.value) <= lap_m))
        at.fail(t.kind == Trigger::Kind::kGapBelow ? "gap_below_m" : "gap_above_m",
                "larger than the lap (" + number(lap_m) + " m)");
      break;
  }
}

void check_step_ranges(const Fields& f, const BehaviourStep& b, int lane_count) {
  check_bound(f, "speed_mps", b.speed_mps, kMaxSpeed_mps, "m/s");
  check_bound(f, "time_gap_s", b.time_gap_s, kMaxGap_s, "s");
  check_bound(f, "distance_gap_m", b.distance_gap_m, kMaxDistance_m, "m");
  check_bound(f, "speed_delta_mps", b.speed_delta_mps, kMaxSpeed_mps, "m/s");
  check_bound(f, "clearance_m", b.clearance_m, kMaxDistance_m, "m");
  if (b.lane < -1 || b.lane >= lane_count)
    f.fail("lane", "must be -1 (keep) or in [0, " + std::to_string(lane_count - 1) +
                       "]: the track has " + std::to_string(lane_count) + " lanes");
}

}  // namespace lb
