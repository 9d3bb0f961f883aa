#pragma once
// Weather in the LiDAR model (issue 25, item 2): fog as extinction plus backscatter returns after
// Hahner et al. 2021, rain as extinction (Goodin et al. 2019) plus drop returns (Kilic et al.
// 2021), the wet road, and spray behind vehicles. docs/lidar.md, "Weather", has the formulas and
// sources.
#include <lb/sensors/lidar_drops.hpp>
#include <lb/sensors/lidar_returns.hpp>
#include <lb/sensors/lidar_spec.hpp>
#include <optional>
#include <vector>

namespace lb {

// The atmosphere the LiDAR sees (a scenario's top-level `weather` block). Default: clear and dry.
struct Weather {
  std::optional<double> visibility_m;  // meteorological optical range of fog; none = no fog [m]
  double rain_rate_mmph = 0.0;         // rain rate; 0 = dry [mm/h]
  bool wet_road = false;               // a water film on the road surfaces (asphalt, paint, kerbs)
  SprayConfig spray;                   // drops thrown up behind vehicles (needs wet_road); off

  bool clear() const {
    return !visibility_m && rain_rate_mmph == 0.0 && !wet_road && !spray.enabled;
  }
};

// Koschmieder: the distance at which contrast falls to 5 %, so alpha = -ln(0.05) / V ~ 3.0 / V
// [1/m] (Hahner et al. 2021, section 3: alpha = ln(20) / MOR).
double fog_extinction_per_m(double visibility_m);
// Hahner et al. 2021's fog backscatter coefficient beta = 0.046 / MOR [1/(m sr)].
double fog_backscatter_per_m_sr(double visibility_m);
// alpha = 0.01 R^0.6 [1/m], R in mm/h (Goodin et al. 2019; their simulator MAVS uses it per m).
double rain_extinction_per_m(double rain_rate_mmph);

// The fog's strongest backscatter in front of a hard target at r0 (Hahner et al. 2021, section 3,
// their P_R,fog^soft and its lookup table): the maximum over R <= r0 of the integral
//   I(R) = int_0^{2 tau_H} sin^2(pi t / (2 tau_H)) exp(-2 alpha R') xi(R') / R'^2 dt,
//   R' = R - c t / 2, and the range it is reported at, argmax - c tau_H / 2.
struct FogPeak {
  double range_m = 0.0;            // where the fog return is reported [m]
  double integral_s_per_m2 = 0.0;  // I at the maximum [s/m^2]; 0 = no fog return
};

// What the scanner applies to every beam: extinction, and the fog return table (fog only).
struct Atmosphere {
  double alpha_per_m = 0.0;         // extinction of fog and rain together [1/m]
  double beta_per_m_sr = 0.0;       // fog backscatter [1/(m sr)]; 0 = no fog returns
  double rain_range_noise_m = 0.0;  // half-width of the uniform range error in rain [m]
  double table_step_m = 0.01;       // FogPeak table: entry i for r0 = i * step
  std::vector<FogPeak> peaks;       // running maximum of I over R <= r0; the last one beyond

  bool wet_road = false;                  // road returns x wet_surface_return_ratio
  double wet_internal_reflectance = 0.0;  // r_int of diffuse light under the film (Lekner-Dorf)

  DropOptics optics;  // the beam and threshold that decide whether one drop is seen
  DropPath rain;      // visible rain drops from the minimum to the maximum range; empty if dry
  SprayConfig spray;  // the spray volumes' model (off: no volumes)

  bool active() const { return alpha_per_m > 0.0 || wet_road; }
  // Drop returns to draw (rain, or spray volumes when the scan has emitters).
  bool has_drops() const { return !rain.expected.empty() || spray.enabled; }
  FogPeak fog_peak(double r0_m) const;
};

// `optics` sets the beam and threshold for drop returns (LidarScanner fills it from its config).
Atmosphere make_atmosphere(const Weather& weather, const DropOptics& optics = {});

// A wet road (docs/lidar.md, "Weather"): a flat water film (n = 1.33) over a Lambertian surface
// of albedo A. Fresnel reflectance of unpolarised light at the air-water interface:
double water_fresnel_reflectance(double cos_incidence);
// r_int = 1 - (1 - r_e) / n^2, the share of the diffuse light under the film that the interface
// sends back down (r_e: the hemispherical average of the Fresnel reflectance; Lekner and Dorf
// 1988).
double water_internal_reflectance();
// Backscatter of the wet surface over the dry one towards the sensor:
// (1 - R(theta))^2 / (n^2 (1 - A r_int)).
double wet_surface_return_ratio(double cos_incidence, double albedo, double internal_reflectance);
bool is_road_surface(Material m);  // asphalt, paint, kerbs

// Two-way extinction exp(-2 alpha r) of a return from r [m].
double two_way_transmission(double alpha_per_m, double range_m);

namespace detail {
// Applies the atmosphere to the echoes select_echoes picked for one beam: every echo's power and
// intensity x exp(-2 alpha r); with fog, the fog return replaces the strongest echo when it is
// stronger (strongest, dual) as Hahner et al. decide; last return keeps the hard target.
void apply_atmosphere(const Atmosphere& a, ReturnMode mode, std::vector<SelectedEcho>& echoes);
// Then the drops (Kilic et al. 2021) on the beam's path, the beam running through `spans` of
// spray: hard echoes x the spray's two-way transmission; rain drops drawn in front of the first
// echo (on the whole range when there is none) and spray drops inside each span; the strongest
// drop replaces the strongest echo when it is stronger (strongest; dual: the hard target stays
// the last), in last mode the furthest drop stands in only for a missing or too weak target.
// Draws from `rng` only where drops can be seen.
void apply_drops(const Atmosphere& a, ReturnMode mode, const std::vector<SpraySpan>& spans,
                 std::mt19937_64& rng, std::vector<SelectedEcho>& echoes);
}  // namespace detail

}  // namespace lb
