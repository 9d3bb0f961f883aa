#include <lb/sim/vehicle_types.hpp>
#include <stdexcept>

namespace lb {

VehicleType quadricycle_type() {
  // A 6 kW electric quadricycle (e.g. the Renault Twizy class): 2.4 x 1.4 x 1.5 m, 80 km/h.
  return {"quadricycle", ObjectClass::kSmallMotor, 2.4, 1.4, 1.5, 80.0 / 3.6, 1.2, 4.5};
}

VehicleType van_type() { return {"van", ObjectClass::kBigMotor, 5.0, 2.0, 2.5, 40.0, 2.0, 6.0}; }

VehicleType car_type() { return {"car", ObjectClass::kSmallMotor, 4.3, 1.8, 1.5, 50.0, 3.0, 7.0}; }

VehicleType truck_type() {
  return {"truck", ObjectClass::kBigMotor, 9.0, 2.5, 3.5, 25.0, 1.0, 5.0};
}

VehicleType vehicle_type_preset(const std::string& name) {
  if (name == "quadricycle") return quadricycle_type();
  if (name == "van") return van_type();
  if (name == "car") return car_type();
  if (name == "truck") return truck_type();
  throw std::invalid_argument("unknown vehicle type '" + name + "' (quadricycle, van, car, truck)");
}

}  // namespace lb
