// libsumo adapter: every call into SUMO goes through here, with SUMO's exceptions turned into
// lb::RuntimeError and its angle convention converted once.
#include "sumo_adapter.hpp"

#include <libsumo/libsumo.h>

#include <cmath>
#include <lb/core/error.hpp>
#include <lb/sim/vehicle_types.hpp>

namespace lb::sumo {
namespace {

bool g_running = false;

template <class F>
auto guarded(const char* what, F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const libsumo::TraCIException& e) {
    throw RuntimeError(std::string("SUMO: ") + what + ": " + e.what());
  } catch (const std::exception& e) {
    throw RuntimeError(std::string("SUMO: ") + what + ": " + e.what());
  }
}

}  // namespace

void start(const std::vector<std::string>& args) {
  if (g_running) throw RuntimeError("SUMO: a simulation is already running in this process");
  guarded("cannot start", [&] { return libsumo::Simulation::start(args); });
  g_running = true;
}

void close() {
  if (!g_running) return;
  g_running = false;
  try {
    libsumo::Simulation::close();
  } catch (const std::exception&) {
    // Closing a simulation that failed mid-run: nothing more to do.
  }
}

bool is_running() { return g_running; }

void step() {
  guarded("step failed", [] { libsumo::Simulation::step(); });
}

double time_s() { return libsumo::Simulation::getTime(); }

double lane_length_m(const std::string& edge_id) {
  return guarded("lane length", [&] { return libsumo::Lane::getLength(edge_id + "_0"); });
}

void set_edge_max_speed(const std::string& edge_id, double speed_mps) {
  guarded("edge speed", [&] { libsumo::Edge::setMaxSpeed(edge_id, speed_mps); });
}

void add_vehicle_type(const std::string& type_id, const VehicleType& t) {
  guarded("vehicle type", [&] {
    libsumo::VehicleType::copy("DEFAULT_VEHTYPE", type_id);
    libsumo::VehicleType::setLength(type_id, t.length_m);
    libsumo::VehicleType::setWidth(type_id, t.width_m);
    libsumo::VehicleType::setHeight(type_id, t.height_m);
    libsumo::VehicleType::setMaxSpeed(type_id, t.max_speed_mps);
    libsumo::VehicleType::setAccel(type_id, t.accel_mps2);
    libsumo::VehicleType::setDecel(type_id, t.decel_mps2);
    libsumo::VehicleType::setEmergencyDecel(type_id, std::max(9.0, t.decel_mps2));
    libsumo::VehicleType::setImperfection(type_id, 0.0);  // deterministic driver
    libsumo::VehicleType::setSpeedDeviation(type_id, 0.0);
    // A short reaction time and standstill gap: the behaviours decide the gaps; SUMO's Krauss
    // model only has to keep them collision-free (tau = 1 s would refuse close following).
    libsumo::VehicleType::setTau(type_id, 0.5);
    libsumo::VehicleType::setMinGap(type_id, 1.0);
  });
}

void add_route(const std::string& route_id, const std::vector<std::string>& edges) {
  guarded("route", [&] { libsumo::Route::add(route_id, edges); });
}

void add_vehicle(const std::string& veh_id, const std::string& route_id, const std::string& type_id,
                 int lane, double pos_m, double speed_mps) {
  guarded("add vehicle", [&] {
    libsumo::Vehicle::add(veh_id, route_id, type_id, "now", std::to_string(lane),
                          std::to_string(pos_m), std::to_string(speed_mps));
    // Speed mode 31: all checks on (safe gap, accel, decel, right of way); lane-change mode
    // 512: no lane changes of its own, TraCI requests avoid immediate collisions.
    libsumo::Vehicle::setSpeedMode(veh_id, 31);
    libsumo::Vehicle::setLaneChangeMode(veh_id, 512);
  });
}

void set_route(const std::string& veh_id, const std::vector<std::string>& edges) {
  guarded("set route", [&] { libsumo::Vehicle::setRoute(veh_id, edges); });
}

void set_speed(const std::string& veh_id, double speed_mps) {
  guarded("set speed", [&] { libsumo::Vehicle::setSpeed(veh_id, speed_mps); });
}

void change_lane(const std::string& veh_id, int lane, double duration_s) {
  guarded("change lane", [&] { libsumo::Vehicle::changeLane(veh_id, lane, duration_s); });
}

std::vector<std::string> pending_vehicles() {
  return guarded("pending", [] { return libsumo::Simulation::getPendingVehicles(); });
}

bool has_vehicle(const std::string& veh_id) {
  for (const auto& id : libsumo::Vehicle::getIDList())
    if (id == veh_id) return true;
  return false;
}

SumoVehicleState state(const std::string& veh_id) {
  return guarded("vehicle state", [&] {
    SumoVehicleState s;
    const libsumo::TraCIPosition p = libsumo::Vehicle::getPosition(veh_id);
    s.front_x_m = p.x;
    s.front_y_m = p.y;
    // SUMO: degrees from north, clockwise. Here: radians from east, counter-clockwise.
    s.yaw_rad = M_PI / 2 - libsumo::Vehicle::getAngle(veh_id) * M_PI / 180.0;
    s.speed_mps = libsumo::Vehicle::getSpeed(veh_id);
    s.lane_index = libsumo::Vehicle::getLaneIndex(veh_id);
    s.road_id = libsumo::Vehicle::getRoadID(veh_id);
    s.route_index = libsumo::Vehicle::getRouteIndex(veh_id);
    s.route_length = static_cast<int>(libsumo::Vehicle::getRoute(veh_id).size());
    return s;
  });
}

std::vector<std::pair<std::string, std::string>> collisions() {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& c : libsumo::Simulation::getCollisions()) out.emplace_back(c.collider, c.victim);
  return out;
}

}  // namespace lb::sumo
