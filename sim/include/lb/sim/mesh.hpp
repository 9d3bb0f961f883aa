#pragma once
// Triangle meshes with a material per triangle: the world and vehicles the LiDAR sees.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace lb {

// Surface materials. Reflectivity is the diffuse (Lambertian) albedo at 903 nm used by the
// LiDAR intensity model; retroreflective surfaces return far more than a diffuse one.
enum class Material : std::uint8_t {
  kUnknown = 0,
  kAsphalt,
  kPaint,  // lane markings
  kKerb,   // painted kerbs
  kGrass,
  kGravel,      // run-off areas
  kConcrete,    // walls, overpass
  kMetal,       // guardrails
  kSign,        // retroreflective signs
  kVegetation,  // trees
  kBuilding,    // grandstands, buildings
  kVehicleBody,
  kVehicleGlass,
  kTyre,
  kPlate,  // retroreflective licence plate
  kFence,  // catch fences: wire mesh that passes part of the beam (RaySceneOptions)
  kCount
};

// The chance that a ray passes a catch fence's wire mesh instead of returning from it. A 50 mm
// mesh of 4 mm wire blocks 1 - (46/50)^2 = 15% of its area, but a VLP-16 beam (12.7 mm exit,
// 3 mrad) is 25-40 mm wide at 5-10 m and always covers wire: the wire's echo (15% of the beam
// on rho 0.5) and the echo of what lies behind are then of the same order, so which one is
// the strongest is about even. A what-if parameter (world.catch_fences.pass_probability), not
// a measurement.
inline constexpr double kDefaultFencePassProbability = 0.5;

struct MaterialInfo {
  const char* name;
  double reflectivity;   // diffuse albedo, 0..1
  bool retroreflective;  // reports 101..255 on a VLP-16
};
const MaterialInfo& material_info(Material m);

struct TriangleMesh {
  std::vector<Eigen::Vector3f> vertices;   // [m]
  std::vector<Eigen::Vector3i> triangles;  // indices into vertices
  std::vector<Material> materials;         // one per triangle

  void append(const TriangleMesh& other);
  void add_triangle(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c,
                    Material m);
  // A quad a-b-c-d (counter-clockwise seen from the side it faces) as two triangles.
  void add_quad(const Eigen::Vector3f& a, const Eigen::Vector3f& b, const Eigen::Vector3f& c,
                const Eigen::Vector3f& d, Material m);
  // An axis-aligned box [lo, hi], all six faces.
  void add_box(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, Material m);
  bool empty() const { return triangles.empty(); }
};

}  // namespace lb
