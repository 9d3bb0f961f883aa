#pragma once
// The beam-return model shared by the scanner (docs/lidar.md, "Returns").
#include <cstdint>
#include <lb/sensors/lidar_spec.hpp>
#include <lb/sim/ray_scene.hpp>
#include <vector>

namespace lb::detail {

// One sub-ray's hit.
struct SubHit {
  float range_m = 0.0f;
  float cos_incidence = 1.0f;  // |cos| of the angle between ray and surface normal
  HitLabel label;
};

// One echo of a beam: sub-ray hits closer together than the receiver can separate.
struct Echo {
  double range_m = 0.0;    // power-weighted mean of its sub-rays [m]
  double power = 0.0;      // rho_eff * cos(theta) / r^2, averaged over the beam's sub-rays [1/m^2]
  double intensity = 0.0;  // VLP-16 calibrated reflectivity 0..255
  HitLabel label;          // of its strongest sub-ray
  float cos_incidence = 1.0f;  // of its strongest sub-ray (the wet road's Fresnel terms)
};

// A selected echo and the return index it is reported with (0 strongest/only, 1 last).
struct SelectedEcho {
  Echo echo;
  std::uint8_t return_index = 0;
};

// Received power of a hit, relative: rho_eff * cos(theta) / r^2 [1/m^2].
double return_power(const SubHit& h);
// Calibrated reflectivity: 0..100 diffuse, 101..255 retroreflective; `coverage` = fraction of
// the beam's sub-rays on the surface.
double return_intensity(const SubHit& h, double coverage);

// The echo of a beam cast as one ray (no divergence): what select_echoes reports in every mode.
Echo single_ray_echo(const SubHit& h);

// Groups a beam's sub-ray hits (any order; sorted in place) into echoes and picks the reported
// ones for `mode`. `sub_ray_count` >= 1 is how many sub-rays the beam had (hits or not).
void select_echoes(std::vector<SubHit>& hits, int sub_ray_count, ReturnMode mode,
                   std::vector<SelectedEcho>& out);

}  // namespace lb::detail
