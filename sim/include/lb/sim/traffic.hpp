#pragma once
// SUMO-driven traffic (libsumo, in-process, headless): vehicles on the track's network, each
// with a behaviour timeline, a curvature speed profile and one-lap routes that are extended as
// the vehicle goes (SUMO 1.15 crashes on routes that repeat edges).
#include <lb/core/types.hpp>
#include <lb/sim/behaviour.hpp>
#include <lb/sim/speed_profile.hpp>
#include <lb/sim/track.hpp>
#include <lb/sim/vehicle_types.hpp>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace lb {

struct TrafficConfig {
  double step_s = 0.05;                 // SUMO step length (20 Hz)
  std::uint64_t seed = 1;               // SUMO's --seed
  double lane_change_duration_s = 3.0;  // smooth lane changes (--lanechange.duration)
  SpeedProfileConfig profile;           // curvature speed limits
};

struct VehicleSpec {
  std::string name;  // unique: "ego", "van", ...
  VehicleType type;
  double start_s_m = 0.0;  // arc length of the vehicle's centre at the start
  int start_lane = 0;      // 0 = rightmost
  double start_speed_mps = 0.0;
  std::vector<BehaviourStep> timeline;
};

// The network the vehicles drive on: a netconvert output whose coordinates are track
// coordinates, with its edges in driving order around the loop.
struct NetworkRef {
  std::string net_file;
  std::vector<std::string> edge_ids;
  std::vector<double> edge_start_s_m;  // track arc length where each edge starts
};

class Traffic {
 public:
  // Starts SUMO (one simulation per process) and inserts the vehicles; throws RuntimeError
  // naming the cause when SUMO cannot start.
  Traffic(const Track& track, const NetworkRef& net, const TrafficConfig& cfg,
          std::vector<VehicleSpec> vehicles);
  ~Traffic();
  Traffic(const Traffic&) = delete;
  Traffic& operator=(const Traffic&) = delete;

  // One tick: behaviours -> speed and lane commands -> SUMO step -> new states.
  void step();
  double time_s() const { return time_s_; }
  // Exact states after the last step, in the order the vehicles were given (actor ids 1..n).
  const std::vector<ActorState>& states() const { return states_; }
  // Every collision SUMO reported so far (collider, victim).
  const std::vector<std::pair<std::string, std::string>>& collisions() const { return collisions_; }
  const BehaviourController& controller(size_t i) const { return controllers_[i]; }

 private:
  void insert(const VehicleSpec& v, size_t index);
  void extend_route_if_needed(size_t i);
  void read_states();
  std::vector<std::string> lap_from(size_t edge_index) const;

  const Track& track_;
  NetworkRef net_;
  TrafficConfig cfg_;
  std::vector<VehicleSpec> vehicles_;
  SpeedProfile profile_;
  std::vector<BehaviourController> controllers_;
  std::vector<ActorState> states_;
  std::vector<int> commanded_lane_;
  std::vector<std::string> last_road_;  // for error messages
  std::vector<double> lateral_m_;       // left of the centreline, from the last projection
  std::vector<std::pair<std::string, std::string>> collisions_;
  double time_s_ = 0.0;
};

}  // namespace lb
