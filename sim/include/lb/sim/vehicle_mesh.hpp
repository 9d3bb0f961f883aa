#pragma once
// Parametric vehicle meshes in the vehicle frame: x forward, y left, z up, origin at the centre
// of the footprint on the ground. Every mesh's bounding box is exactly length x width x height
// (x in [-L/2, L/2], y in [-W/2, W/2], z in [0, H]), so ground-truth boxes and meshes agree.
#include <lb/sim/mesh.hpp>
#include <string>

namespace lb {

struct VehicleDims {
  double length_m = 5.0;  // along x [m]
  double width_m = 2.0;   // along y [m]
  double height_m = 2.5;  // along z, from the ground [m]
};

// Default dimensions of each kind (van 5.0 x 2.0 x 2.5, quadricycle 2.4 x 1.4 x 1.5, ...).
VehicleDims default_dims(const std::string& kind);

// A commercial van: box body with a sloped bonnet and windscreen, glass side windows, four
// wheels, and a retroreflective plate. The rear face is a vertical plane at x = -L/2 over
// nearly its whole width and height (detectors measure it).
TriangleMesh make_van_mesh(const VehicleDims& d = default_dims("van"));
// A small electric quadricycle (L7e class): a short body with a rounded cabin.
TriangleMesh make_quadricycle_mesh(const VehicleDims& d = default_dims("quadricycle"));
// A saloon car: lower body with bonnet and boot, glass cabin on top.
TriangleMesh make_car_mesh(const VehicleDims& d = default_dims("car"));
// A rigid truck: cab at the front, cargo box behind, six wheels.
TriangleMesh make_truck_mesh(const VehicleDims& d = default_dims("truck"));
// A motorbike with its rider.
TriangleMesh make_motorbike_mesh(const VehicleDims& d = default_dims("motorbike"));
// A standing pedestrian (legs, torso, arms, head).
TriangleMesh make_pedestrian_mesh(const VehicleDims& d = default_dims("pedestrian"));

// By kind name: van, quadricycle, car, truck, motorbike, pedestrian. Throws
// std::invalid_argument for an unknown kind.
TriangleMesh make_vehicle_mesh(const std::string& kind, const VehicleDims& d);

}  // namespace lb
