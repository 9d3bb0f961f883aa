#include <array>
#include <lb/sim/mesh.hpp>

namespace lb {

const MaterialInfo& material_info(Material m) {
  // Reflectivities at 903 nm: asphalt ~0.1, grass 0.3-0.5, paint 0.6-0.8 (DEVELOPERS.md, issue 2).
  static const std::array<MaterialInfo, static_cast<size_t>(Material::kCount)> table = {{
      {"unknown", 0.2, false},
      {"asphalt", 0.10, false},
      {"paint", 0.70, false},
      {"kerb", 0.55, false},
      {"grass", 0.40, false},
      {"gravel", 0.30, false},
      {"concrete", 0.35, false},
      {"metal", 0.50, false},
      {"sign", 0.90, true},
      {"vegetation", 0.45, false},
      {"building", 0.30, false},
      {"vehicle_body", 0.60, false},
      {"vehicle_glass", 0.05, false},
      {"tyre", 0.04, false},
      {"plate", 0.90, true},
      // Galvanised wire (~0.5) covering part of the footprint of a beam that returns from it.
      {"fence", 0.25, false},
  }};
  const auto i = static_cast<size_t>(m);
  return table[i < table.size() ? i : 0];
}

void TriangleMesh::append(const TriangleMesh& other) {
  const int base = static_cast<int>(vertices.size());
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  for (const auto& t : other.triangles) triangles.emplace_back(t.array() + base);
  materials.insert(materials.end(), other.materials.begin(), other.materials.end());
}

void TriangleMesh::add_triangle(const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                                const Eigen::Vector3f& c, Material m) {
  const int base = static_cast<int>(vertices.size());
  vertices.push_back(a);
  vertices.push_back(b);
  vertices.push_back(c);
  triangles.emplace_back(base, base + 1, base + 2);
  materials.push_back(m);
}

void TriangleMesh::add_quad(const Eigen::Vector3f& a, const Eigen::Vector3f& b,
                            const Eigen::Vector3f& c, const Eigen::Vector3f& d, Material m) {
  const int base = static_cast<int>(vertices.size());
  vertices.insert(vertices.end(), {a, b, c, d});
  triangles.emplace_back(base, base + 1, base + 2);
  triangles.emplace_back(base, base + 2, base + 3);
  materials.push_back(m);
  materials.push_back(m);
}

void TriangleMesh::add_box(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi, Material m) {
  auto v = [&](int i) {
    return Eigen::Vector3f(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(),
                           i & 4 ? hi.z() : lo.z());
  };
  add_quad(v(0), v(2), v(3), v(1), m);  // bottom
  add_quad(v(4), v(5), v(7), v(6), m);  // top
  add_quad(v(0), v(1), v(5), v(4), m);  // -y
  add_quad(v(2), v(6), v(7), v(3), m);  // +y
  add_quad(v(0), v(4), v(6), v(2), m);  // -x
  add_quad(v(1), v(3), v(7), v(5), m);  // +x
}

}  // namespace lb
