#include <algorithm>
#include <cmath>
#include <lb/core/error.hpp>
#include <lb/core/pose.hpp>
#include <lb/sim/traffic.hpp>
#include <map>

#include "sumo_adapter.hpp"

namespace lb {
namespace {

constexpr double kFreeSpeed_mps = 70.0;  // edge limit: speeds come from behaviours and profile

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

Traffic::Traffic(const Track& track, const NetworkRef& net, const TrafficConfig& cfg,
                 std::vector<VehicleSpec> vehicles)
    : track_(track),
      net_(net),
      cfg_(cfg),
      vehicles_(std::move(vehicles)),
      profile_(track, cfg.profile) {
  if (net_.edge_ids.size() < 2) throw RuntimeError("traffic: the network needs at least 2 edges");
  sumo::start({"sumo", "-n", net_.net_file, "--step-length", fmt(cfg_.step_s), "--seed",
               std::to_string(cfg_.seed), "--lanechange.duration", fmt(cfg_.lane_change_duration_s),
               "--no-step-log", "true", "--collision.action", "warn", "--time-to-teleport", "-1",
               "--default.speeddev", "0", "--begin", "0"});
  if (net_.edge_start_s_m.size() != net_.edge_ids.size())
    throw RuntimeError("traffic: the network needs the start arc length of every edge");
  for (const auto& e : net_.edge_ids) sumo::set_edge_max_speed(e, kFreeSpeed_mps);
  for (size_t i = 0; i < vehicles_.size(); ++i) insert(vehicles_[i], i);
  sumo::step();  // insertion happens in the first step
  time_s_ = sumo::time_s();
  for (const auto& id : sumo::pending_vehicles())
    throw RuntimeError("SUMO could not insert vehicle '" + id +
                       "' at its start: too close to another vehicle for its speed");
  read_states();
}

Traffic::~Traffic() { sumo::close(); }

std::vector<std::string> Traffic::lap_from(size_t edge_index) const {
  std::vector<std::string> route;
  for (size_t k = 0; k < net_.edge_ids.size(); ++k)
    route.push_back(net_.edge_ids[(edge_index + k) % net_.edge_ids.size()]);
  return route;
}

void Traffic::insert(const VehicleSpec& v, size_t index) {
  // SUMO places a vehicle by its front bumper: the centre's s plus half the length.
  const double front_s = wrap_s(v.start_s_m + 0.5 * v.type.length_m, track_.length_m());
  size_t edge = 0;
  while (edge + 1 < net_.edge_start_s_m.size() && net_.edge_start_s_m[edge + 1] <= front_s) ++edge;
  const double pos = std::max(v.type.length_m, front_s - net_.edge_start_s_m[edge]);
  const std::string type_id = "type_" + v.name, route_id = "route_" + v.name;
  sumo::add_vehicle_type(type_id, v.type);
  sumo::add_route(route_id, lap_from(edge));
  sumo::add_vehicle(v.name, route_id, type_id, v.start_lane, pos, v.start_speed_mps);
  controllers_.emplace_back(v.name, v.timeline, track_.length_m(), track_.description().lane_count);
  commanded_lane_.push_back(v.start_lane);
  last_road_.push_back("(not inserted)");
  lateral_m_.push_back(0.0);
  ActorState st;
  st.actor_id = static_cast<std::uint32_t>(index + 1);
  st.name = v.name;
  st.cls = v.type.cls;
  st.length_m = v.type.length_m;
  st.width_m = v.type.width_m;
  st.height_m = v.type.height_m;
  states_.push_back(st);
}

void Traffic::extend_route_if_needed(size_t i) {
  const SumoVehicleState st = sumo::state(vehicles_[i].name);
  // Never re-route on an internal (junction) lane; re-route one lap ahead near the route end.
  if (st.road_id.empty() || st.road_id[0] == ':' || st.route_index < st.route_length - 2) return;
  const auto it = std::find(net_.edge_ids.begin(), net_.edge_ids.end(), st.road_id);
  if (it == net_.edge_ids.end()) return;
  sumo::set_route(vehicles_[i].name, lap_from(static_cast<size_t>(it - net_.edge_ids.begin())));
}

void Traffic::read_states() {
  const double lane_w = track_.description().lane_width_m;
  const int lanes = track_.description().lane_count;
  for (size_t i = 0; i < vehicles_.size(); ++i) {
    if (!sumo::has_vehicle(vehicles_[i].name))
      throw RuntimeError("SUMO: vehicle '" + vehicles_[i].name + "' left the simulation at t = " +
                         fmt(sumo::time_s()) + " s (last on " + last_road_[i] + ", " +
                         std::to_string(sumo::pending_vehicles().size()) + " pending)");
    const SumoVehicleState s = sumo::state(vehicles_[i].name);
    last_road_[i] = s.road_id;
    ActorState& a = states_[i];
    const Eigen::Vector2d dir(std::cos(s.yaw_rad), std::sin(s.yaw_rad));
    const Eigen::Vector2d centre =
        Eigen::Vector2d(s.front_x_m, s.front_y_m) - 0.5 * a.length_m * dir;
    a.T_world_vehicle = planar_pose(centre.x(), centre.y(), 0.0, s.yaw_rad);
    a.speed_mps = s.speed_mps;
    const TrackProjection p = track_.project(centre);
    a.s_m = p.s_m;
    lateral_m_[i] = p.lateral_m;
    const double from_right = p.lateral_m + 0.5 * lanes * lane_w;
    a.lane = std::clamp(static_cast<int>(std::floor(from_right / lane_w)), 0, lanes - 1);
  }
}

void Traffic::step() {
  // 1. Everyone's kinematics, as the behaviours see them.
  std::map<std::string, Kinematics> kin;
  for (size_t i = 0; i < states_.size(); ++i) {
    const ActorState& a = states_[i];
    kin[a.name] = {a.s_m, lateral_m_[i], a.speed_mps, a.lane, a.length_m};
  }
  // 2. Behaviour commands, capped by the curvature profile ahead and the type's top speed.
  for (size_t i = 0; i < vehicles_.size(); ++i) {
    DriveCommand cmd = controllers_[i].update(time_s_, kin);
    const double ahead_m = std::max(5.0, states_[i].speed_mps * 1.0);
    const double cap =
        std::min(profile_.max_speed_mps(states_[i].s_m + ahead_m), vehicles_[i].type.max_speed_mps);
    sumo::set_speed(vehicles_[i].name, std::clamp(cmd.speed_mps, 0.0, cap));
    const SumoVehicleState st = sumo::state(vehicles_[i].name);
    if (!st.road_id.empty() && st.road_id[0] != ':' &&
        (cmd.lane != st.lane_index || cmd.lane != commanded_lane_[i])) {
      sumo::change_lane(vehicles_[i].name, cmd.lane, 1e6);  // hold the lane until told otherwise
      commanded_lane_[i] = cmd.lane;
    }
    extend_route_if_needed(i);
  }
  // 3. Advance SUMO and read the new states.
  sumo::step();
  time_s_ = sumo::time_s();
  for (auto& c : sumo::collisions()) collisions_.push_back(std::move(c));
  read_states();
}

}  // namespace lb
