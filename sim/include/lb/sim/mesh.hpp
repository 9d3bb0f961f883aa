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
  kCount
};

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
