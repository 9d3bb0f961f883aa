#pragma once
// Mesh export for viewing (MeshLab, Blender, CloudCompare) and re-import. Both writers are
// atomic: a reader never sees a half-written file. They throw RuntimeError naming the path
// when it cannot be written.
#include <Eigen/Core>
#include <cstdint>
#include <lb/sim/mesh.hpp>
#include <string>
#include <vector>

namespace lb {

// A named run of triangles [first_triangle, end_triangle): one `o`/`g` of an OBJ.
struct MeshGroup {
  std::string name;
  std::uint32_t first_triangle = 0, end_triangle = 0;
};

// The display colour of a material (sRGB 0..255) used by both formats.
Eigen::Vector3i material_colour(Material m);

// Wavefront OBJ: one `usemtl <material name>` group per material, and a .mtl next to the .obj
// (same stem) with each material's colour; the .obj names it with `mtllib`.
// With `groups`: each group is an object and group of its own (`o NAME` and `g NAME`, so a 3D
// tool lists and picks it), its faces by material inside; triangles in no group come last as
// `o other`.
void write_obj(const TriangleMesh& mesh, const std::string& path,
               const std::vector<MeshGroup>& groups = {});

// Stanford PLY, binary little-endian (or ASCII): float x y z per vertex; per face a uchar list
// of int indices, a uchar `material` (the Material id) and uchar red/green/blue.
void write_ply(const TriangleMesh& mesh, const std::string& path, bool binary = true);

// Reads an OBJ written by write_obj (or any triangle/polygon OBJ; polygons are fanned, `usemtl`
// names map back to materials, unknown names to kUnknown). Throws ConfigError (file, line,
// field) on malformed input.
TriangleMesh read_obj(const std::string& path);

// Writes OBJ or PLY by the extension of `path` (.obj or .ply); throws ConfigError otherwise.
// `groups` go to OBJ only (PLY has a material per face and no groups).
void write_mesh(const TriangleMesh& mesh, const std::string& path,
                const std::vector<MeshGroup>& groups = {});

}  // namespace lb
