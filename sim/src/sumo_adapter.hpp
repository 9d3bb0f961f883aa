#pragma once
// The one place libsumo is called (internal to lb_sim). Angles cross this boundary already
// converted: SUMO's degrees from north, clockwise -> radians from +x (east), counter-clockwise.
#include <string>
#include <utility>
#include <vector>

namespace lb {

struct VehicleType;

struct SumoVehicleState {
  double front_x_m = 0.0;  // SUMO reports the front bumper's middle
  double front_y_m = 0.0;
  double yaw_rad = 0.0;  // from +x, counter-clockwise
  double speed_mps = 0.0;
  int lane_index = 0;
  std::string road_id;  // internal (junction) lanes start with ':'
  int route_index = 0;
  int route_length = 0;
};

namespace sumo {

// Starts the one libsumo simulation of this process; throws RuntimeError naming the cause.
void start(const std::vector<std::string>& args);
void close();
bool is_running();
void step();
double time_s();
double lane_length_m(const std::string& edge_id);
void set_edge_max_speed(const std::string& edge_id, double speed_mps);
void add_vehicle_type(const std::string& type_id, const VehicleType& type);
void add_route(const std::string& route_id, const std::vector<std::string>& edges);
void add_vehicle(const std::string& veh_id, const std::string& route_id, const std::string& type_id,
                 int lane, double pos_m, double speed_mps);
void set_route(const std::string& veh_id, const std::vector<std::string>& edges);
void set_speed(const std::string& veh_id, double speed_mps);
void change_lane(const std::string& veh_id, int lane, double duration_s);
bool has_vehicle(const std::string& veh_id);
std::vector<std::string> pending_vehicles();  // added but not yet inserted
SumoVehicleState state(const std::string& veh_id);
// Pairs (collider, victim) of the collisions in the last step.
std::vector<std::pair<std::string, std::string>> collisions();

}  // namespace sumo
}  // namespace lb
