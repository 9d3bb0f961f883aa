// OBJ and PLY export of triangle meshes with per-face materials (and OBJ re-import).
#include <algorithm>
#include <array>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <lb/core/atomic_file.hpp>
#include <lb/core/error.hpp>
#include <lb/sim/mesh_io.hpp>
#include <sstream>

namespace lb {
namespace {

constexpr size_t kMaterialCount = static_cast<size_t>(Material::kCount);

// Triangle indices grouped by material, in material order (one `usemtl` per group), of the
// triangles `take` accepts (all by default).
template <class Take>
std::array<std::vector<size_t>, kMaterialCount> faces_by_material(const TriangleMesh& mesh,
                                                                  Take take) {
  std::array<std::vector<size_t>, kMaterialCount> groups;
  for (size_t i = 0; i < mesh.triangles.size(); ++i) {
    if (!take(i)) continue;
    const auto m = i < mesh.materials.size() ? static_cast<size_t>(mesh.materials[i]) : 0;
    groups[m < kMaterialCount ? m : 0].push_back(i);
  }
  return groups;
}

std::string mtl_text() {
  std::ostringstream out;
  out << "# lidarbench materials (colours for display; reflectivity in docs/world.md)\n";
  for (size_t i = 0; i < kMaterialCount; ++i) {
    const auto m = static_cast<Material>(i);
    const Eigen::Vector3i c = material_colour(m);
    out << "newmtl " << material_info(m).name << "\nKd " << c.x() / 255.0 << ' ' << c.y() / 255.0
        << ' ' << c.z() / 255.0 << "\nKa 0 0 0\nd 1\nillum 1\n\n";
  }
  return out.str();
}

void write_ply_header(std::ostream& out, const TriangleMesh& mesh, bool binary) {
  out << "ply\nformat " << (binary ? "binary_little_endian" : "ascii") << " 1.0\n"
      << "comment lidarbench mesh; material = lb::Material id\n"
      << "element vertex " << mesh.vertices.size() << "\n"
      << "property float x\nproperty float y\nproperty float z\n"
      << "element face " << mesh.triangles.size() << "\n"
      << "property list uchar int vertex_indices\nproperty uchar material\n"
      << "property uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n";
}

template <typename T>
void put(std::ostream& out, T v) {  // little-endian hosts only (x86-64, aarch64)
  char bytes[sizeof(T)];
  std::memcpy(bytes, &v, sizeof(T));
  out.write(bytes, sizeof(T));
}

Material material_by_name(const std::string& name) {
  for (size_t i = 0; i < kMaterialCount; ++i)
    if (name == material_info(static_cast<Material>(i)).name) return static_cast<Material>(i);
  return Material::kUnknown;
}

// One OBJ face index ("7", "7/1", "7//3", "-1") as a 0-based vertex index.
int parse_obj_index(const std::string& tok, size_t vertex_count, const std::string& path,
                    int line_no) {
  try {
    const int i = std::stoi(tok.substr(0, tok.find('/')));
    const long idx = i > 0 ? i - 1L : static_cast<long>(vertex_count) + i;
    if (i == 0 || idx < 0 || idx >= static_cast<long>(vertex_count)) throw std::out_of_range("");
    return static_cast<int>(idx);
  } catch (const std::exception&) {
    throw ConfigError(path, line_no, "f", "bad vertex index '" + tok + "'");
  }
}

}  // namespace

Eigen::Vector3i material_colour(Material m) {
  static const std::array<std::array<int, 3>, kMaterialCount> colours = {{
      {255, 0, 255},    // unknown: magenta, so it stands out
      {70, 70, 75},     // asphalt
      {245, 245, 245},  // paint
      {210, 30, 30},    // kerb (red; the white stripes are paint)
      {70, 150, 60},    // grass
      {190, 170, 130},  // gravel
      {170, 170, 165},  // concrete
      {150, 160, 175},  // metal
      {255, 220, 0},    // sign
      {30, 100, 40},    // vegetation
      {140, 110, 90},   // building
      {230, 230, 235},  // vehicle body
      {40, 60, 90},     // vehicle glass
      {20, 20, 20},     // tyre
      {255, 255, 200},  // plate
      {120, 125, 130},  // fence
  }};
  const auto i = static_cast<size_t>(m);
  const auto& c = colours[i < kMaterialCount ? i : 0];
  return {c[0], c[1], c[2]};
}

namespace {

template <class Take>
void write_faces(std::ostream& out, const TriangleMesh& mesh, Take take) {
  const auto groups = faces_by_material(mesh, take);
  for (size_t m = 0; m < kMaterialCount; ++m) {
    if (groups[m].empty()) continue;
    out << "usemtl " << material_info(static_cast<Material>(m)).name << "\n";
    for (size_t i : groups[m]) {
      const auto& t = mesh.triangles[i];
      out << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << "\n";
    }
  }
}

}  // namespace

void write_obj(const TriangleMesh& mesh, const std::string& path,
               const std::vector<MeshGroup>& groups) {
  const std::filesystem::path obj(path);
  std::filesystem::path mtl = obj;
  mtl.replace_extension(".mtl");
  write_file_atomic(mtl, mtl_text());
  AtomicOfstream file(obj);
  std::ostream& out = file.stream();
  out << "# lidarbench mesh: " << mesh.vertices.size() << " vertices, " << mesh.triangles.size()
      << " triangles; x east, y north, z up [m]\nmtllib " << mtl.filename().string() << "\n";
  char buf[96];
  for (const auto& v : mesh.vertices) {
    std::snprintf(buf, sizeof(buf), "v %.4f %.4f %.4f\n", v.x(), v.y(), v.z());
    out << buf;
  }
  if (groups.empty()) {
    write_faces(out, mesh, [](size_t) { return true; });
  } else {
    std::vector<char> grouped(mesh.triangles.size(), 0);
    for (const MeshGroup& g : groups) {
      out << "o " << g.name << "\ng " << g.name << "\n";
      const size_t end = std::min<size_t>(g.end_triangle, mesh.triangles.size());
      for (size_t i = g.first_triangle; i < end; ++i) grouped[i] = 1;
      write_faces(out, mesh, [&](size_t i) { return i >= g.first_triangle && i < end; });
    }
    if (std::find(grouped.begin(), grouped.end(), 0) != grouped.end()) {
      out << "o other\ng other\n";
      write_faces(out, mesh, [&](size_t i) { return !grouped[i]; });
    }
  }
  if (!out) throw RuntimeError("cannot write " + path);
  file.commit();
}

void write_ply(const TriangleMesh& mesh, const std::string& path, bool binary) {
  AtomicOfstream file(path, binary);
  std::ostream& out = file.stream();
  write_ply_header(out, mesh, binary);
  for (const auto& v : mesh.vertices) {
    if (binary) {
      put(out, v.x()), put(out, v.y()), put(out, v.z());
    } else {
      out << v.x() << ' ' << v.y() << ' ' << v.z() << "\n";
    }
  }
  for (size_t i = 0; i < mesh.triangles.size(); ++i) {
    const Material m = i < mesh.materials.size() ? mesh.materials[i] : Material::kUnknown;
    const Eigen::Vector3i c = material_colour(m);
    const auto& t = mesh.triangles[i];
    if (binary) {
      put<std::uint8_t>(out, 3);
      for (int k = 0; k < 3; ++k) put<std::int32_t>(out, t[k]);
      put(out, static_cast<std::uint8_t>(m));
      for (int k = 0; k < 3; ++k) put(out, static_cast<std::uint8_t>(c[k]));
    } else {
      out << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << ' ' << static_cast<int>(m) << ' ' << c[0]
          << ' ' << c[1] << ' ' << c[2] << "\n";
    }
  }
  if (!out) throw RuntimeError("cannot write " + path);
  file.commit();
}

TriangleMesh read_obj(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path, 0, "", "cannot open the mesh file");
  TriangleMesh mesh;
  Material current = Material::kUnknown;
  std::string line;
  for (int line_no = 1; std::getline(in, line); ++line_no) {
    std::istringstream ls(line);
    std::string key;
    ls >> key;
    if (key == "v") {
      Eigen::Vector3f v;
      if (!(ls >> v.x() >> v.y() >> v.z())) throw ConfigError(path, line_no, "v", "needs x y z");
      mesh.vertices.push_back(v);
    } else if (key == "usemtl") {
      std::string name;
      ls >> name;
      current = material_by_name(name);
    } else if (key == "f") {
      std::vector<int> idx;
      for (std::string tok; ls >> tok;)
        idx.push_back(parse_obj_index(tok, mesh.vertices.size(), path, line_no));
      if (idx.size() < 3) throw ConfigError(path, line_no, "f", "a face needs 3 vertices");
      for (size_t k = 1; k + 1 < idx.size(); ++k) {
        mesh.triangles.emplace_back(idx[0], idx[k], idx[k + 1]);
        mesh.materials.push_back(current);
      }
    }
  }
  return mesh;
}

void write_mesh(const TriangleMesh& mesh, const std::string& path,
                const std::vector<MeshGroup>& groups) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".obj" || ext == ".OBJ") return write_obj(mesh, path, groups);
  if (ext == ".ply" || ext == ".PLY") return write_ply(mesh, path, true);
  throw ConfigError(path, 0, "extension", "a mesh file must end in .obj or .ply");
}

}  // namespace lb
