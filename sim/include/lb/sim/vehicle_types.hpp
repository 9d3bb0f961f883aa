#pragma once
// Vehicle types: dimensions and driving limits, with the paper's two vehicles as presets.
#include <lb/core/types.hpp>
#include <string>

namespace lb {

struct VehicleType {
  std::string name = "van";
  ObjectClass cls = ObjectClass::kBigMotor;
  double length_m = 5.0;
  double width_m = 2.0;
  double height_m = 2.5;
  double max_speed_mps = 40.0;
  double accel_mps2 = 2.0;  // maximum acceleration
  double decel_mps2 = 6.0;  // comfortable maximum deceleration
};

// The ego: an electric quadricycle of the 6 kW class (about 80 km/h top speed).
VehicleType quadricycle_type();
// The target: a 5.0 x 2.0 m commercial van.
VehicleType van_type();
VehicleType car_type();
VehicleType truck_type();
// Preset by name (quadricycle, van, car, truck); throws std::invalid_argument when unknown.
VehicleType vehicle_type_preset(const std::string& name);

}  // namespace lb
