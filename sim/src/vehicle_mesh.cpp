// Parametric vehicle meshes (vehicle frame: x forward, y left, z up, footprint centre at the
// origin). Shapes are extruded side profiles (prisms along y) and boxes: coarse, but every
// outer surface a LiDAR sees on a real vehicle of that size is there, with its material.
#include <algorithm>
#include <cmath>
#include <lb/sim/vehicle_mesh.hpp>
#include <stdexcept>
#include <vector>

namespace lb {
namespace {

using V3 = Eigen::Vector3f;
using V2 = Eigen::Vector2f;  // (x, z) in a side profile

constexpr float kPlateStandoff_m = 0.004f;  // plates and windows sit this far out of the body

// A prism: a convex side profile in (x, z), extruded from y0 to y1. `edge_mats[i]` is the
// material of the face on profile edge i -> i+1; the two end caps get `cap_mat`.
void add_prism_y(TriangleMesh& m, const std::vector<V2>& profile, float y0, float y1,
                 const std::vector<Material>& edge_mats, Material cap_mat) {
  const size_t n = profile.size();
  for (size_t i = 0; i < n; ++i) {
    const V2& a = profile[i];
    const V2& b = profile[(i + 1) % n];
    m.add_quad(V3(a.x(), y0, a.y()), V3(b.x(), y0, b.y()), V3(b.x(), y1, b.y()),
               V3(a.x(), y1, a.y()), edge_mats[i % edge_mats.size()]);
  }
  for (size_t i = 1; i + 1 < n; ++i) {  // fan: the profile is convex
    m.add_triangle(V3(profile[0].x(), y0, profile[0].y()),
                   V3(profile[i + 1].x(), y0, profile[i + 1].y()),
                   V3(profile[i].x(), y0, profile[i].y()), cap_mat);
    m.add_triangle(V3(profile[0].x(), y1, profile[0].y()), V3(profile[i].x(), y1, profile[i].y()),
                   V3(profile[i + 1].x(), y1, profile[i + 1].y()), cap_mat);
  }
}

// A wheel: an octagonal prism along y touching the ground (a vertex at z = 0 and at x = cx ± r).
void add_wheel(TriangleMesh& m, float cx, float y0, float y1, float r) {
  std::vector<V2> oct;
  for (int k = 0; k < 8; ++k) {
    const float a = static_cast<float>(k) * static_cast<float>(M_PI) / 4.0f;
    oct.emplace_back(cx + r * std::cos(a), r + r * std::sin(a));
  }
  add_prism_y(m, oct, y0, y1, {Material::kTyre}, Material::kTyre);
}

// Four wheels whose outer faces are just inside the body sides at +-(W/2).
void add_axle_pair(TriangleMesh& m, float x, float half_w, float r, float tyre_w) {
  add_wheel(m, x, half_w - 0.01f - tyre_w, half_w - 0.01f, r);
  add_wheel(m, x, -half_w + 0.01f, -half_w + 0.01f + tyre_w, r);
}

// A vertical quad facing -x (rear) or +x (front) at x = x0.
void add_plate_x(TriangleMesh& m, float x0, float half_w, float z0, float z1, Material mat) {
  m.add_quad(V3(x0, half_w, z0), V3(x0, -half_w, z0), V3(x0, -half_w, z1), V3(x0, half_w, z1), mat);
}

// A vertical quad in a plane y = y0 (a side window).
void add_window_y(TriangleMesh& m, float y0, float x0, float x1, float z0, float z1) {
  m.add_quad(V3(x0, y0, z0), V3(x1, y0, z0), V3(x1, y0, z1), V3(x0, y0, z1),
             Material::kVehicleGlass);
}

void add_side_windows(TriangleMesh& m, float half_w, float x0, float x1, float z0, float z1) {
  add_window_y(m, half_w, x0, x1, z0, z1);
  add_window_y(m, -half_w, x0, x1, z0, z1);
}

struct Frame {  // the dimensions as floats, with the half sizes used everywhere
  float L, W, H, hl, hw;
  explicit Frame(const VehicleDims& d)
      : L(static_cast<float>(d.length_m)),
        W(static_cast<float>(d.width_m)),
        H(static_cast<float>(d.height_m)),
        hl(L / 2),
        hw(W / 2) {
    if (!(d.length_m > 0 && d.width_m > 0 && d.height_m > 0))
      throw std::invalid_argument("vehicle dimensions must be positive");
  }
};

}  // namespace

VehicleDims default_dims(const std::string& kind) {
  if (kind == "van") return {5.0, 2.0, 2.5};
  if (kind == "quadricycle") return {2.4, 1.4, 1.5};
  if (kind == "car") return {4.5, 1.8, 1.45};
  if (kind == "truck") return {8.0, 2.5, 3.6};
  if (kind == "motorbike") return {2.2, 0.8, 1.4};
  if (kind == "pedestrian") return {0.5, 0.6, 1.75};
  throw std::invalid_argument("unknown vehicle kind '" + kind + "'");
}

TriangleMesh make_van_mesh(const VehicleDims& d) {
  const Frame f(d);
  const float e = kPlateStandoff_m;
  const float r = std::min(0.36f, 0.15f * f.H);  // wheel radius
  const float zc = std::min(0.30f, 0.8f * r);    // body underside
  const float x_bonnet = f.hl - 0.18f * f.L, x_roof = x_bonnet - 0.10f * f.L;
  TriangleMesh m;
  const std::vector<V2> body = {{-f.hl + e, zc},        {f.hl - e, zc}, {f.hl - e, 0.45f * f.H},
                                {x_bonnet, 0.5f * f.H}, {x_roof, f.H},  {-f.hl + e, f.H}};
  const Material B = Material::kVehicleBody, G = Material::kVehicleGlass;
  add_prism_y(m, body, -f.hw + e, f.hw - e, {B, B, B, G, B, B}, B);
  add_side_windows(m, f.hw, x_roof - 0.18f * f.L, x_roof + 0.02f * f.L, 0.55f * f.H, 0.88f * f.H);
  add_axle_pair(m, f.hl - 0.17f * f.L, f.hw, r, 0.22f);
  add_axle_pair(m, -f.hl + 0.17f * f.L, f.hw, r, 0.22f);
  add_plate_x(m, -f.hl, 0.26f, zc + 0.15f, zc + 0.26f, Material::kPlate);
  add_plate_x(m, f.hl, 0.26f, zc + 0.10f, zc + 0.21f, Material::kPlate);
  return m;
}

TriangleMesh make_quadricycle_mesh(const VehicleDims& d) {
  const Frame f(d);
  const float e = kPlateStandoff_m;
  const float r = std::min(0.26f, 0.17f * f.H), zc = 0.75f * r;
  const float x_bonnet = f.hl - 0.22f * f.L, x_roof_f = f.hl - 0.45f * f.L;
  const float x_roof_r = -f.hl + 0.10f * f.L;
  TriangleMesh m;
  const std::vector<V2> body = {{-f.hl + e, zc},         {f.hl - e, zc},  {f.hl - e, 0.45f * f.H},
                                {x_bonnet, 0.55f * f.H}, {x_roof_f, f.H}, {x_roof_r, f.H},
                                {-f.hl + e, 0.8f * f.H}};
  const Material B = Material::kVehicleBody, G = Material::kVehicleGlass;
  add_prism_y(m, body, -f.hw + e, f.hw - e, {B, B, B, G, B, G, B}, B);
  add_side_windows(m, f.hw, x_roof_r + 0.05f * f.L, x_roof_f, 0.6f * f.H, 0.9f * f.H);
  add_axle_pair(m, f.hl - 0.16f * f.L, f.hw, r, 0.16f);
  add_axle_pair(m, -f.hl + 0.16f * f.L, f.hw, r, 0.16f);
  add_plate_x(m, -f.hl, 0.17f, zc + 0.15f, zc + 0.26f, Material::kPlate);
  return m;
}

TriangleMesh make_car_mesh(const VehicleDims& d) {
  const Frame f(d);
  const float e = kPlateStandoff_m;
  const float r = std::min(0.33f, 0.22f * f.H), zc = 0.5f * r, zb = 0.6f * f.H;
  TriangleMesh m;
  const Material B = Material::kVehicleBody, G = Material::kVehicleGlass;
  const std::vector<V2> lower = {
      {-f.hl + e, zc}, {f.hl - e, zc}, {f.hl - e, 0.45f * f.H}, {0.3f * f.L, zb}, {-f.hl + e, zb}};
  add_prism_y(m, lower, -f.hw, f.hw, {B, B, B, B, B}, B);
  const std::vector<V2> cabin = {
      {-0.36f * f.L, zb}, {0.22f * f.L, zb}, {0.0f, f.H}, {-0.27f * f.L, f.H}};
  add_prism_y(m, cabin, -f.hw + 0.08f, f.hw - 0.08f, {B, G, B, G}, G);
  add_axle_pair(m, f.hl - 0.18f * f.L, f.hw, r, 0.2f);
  add_axle_pair(m, -f.hl + 0.18f * f.L, f.hw, r, 0.2f);
  add_plate_x(m, -f.hl, 0.26f, 0.35f * f.H, 0.35f * f.H + 0.11f, Material::kPlate);
  return m;
}

TriangleMesh make_truck_mesh(const VehicleDims& d) {
  const Frame f(d);
  const float e = kPlateStandoff_m;
  const float r = std::min(0.5f, 0.14f * f.H), z_floor = 2.0f * r + 0.05f;
  const float cab_len = std::min(2.2f, 0.3f * f.L), x_cab = f.hl - cab_len;
  TriangleMesh m;
  const Material B = Material::kVehicleBody, G = Material::kVehicleGlass;
  m.add_box(V3(-f.hl + e, -f.hw, z_floor), V3(x_cab - 0.1f, f.hw, f.H), B);  // cargo box
  const std::vector<V2> cab = {{x_cab, r},
                               {f.hl - e, r},
                               {f.hl - e, 0.55f * f.H},
                               {f.hl - 0.1f * cab_len, 0.8f * f.H},
                               {x_cab + 0.2f * cab_len, 0.85f * f.H},
                               {x_cab, 0.85f * f.H}};
  add_prism_y(m, cab, -f.hw + 0.05f, f.hw - 0.05f, {B, B, B, G, B, B}, B);
  add_side_windows(m, f.hw - 0.05f + e, x_cab + 0.35f * cab_len, f.hl - 0.15f * cab_len, 0.6f * f.H,
                   0.78f * f.H);
  m.add_box(V3(-f.hl + 0.3f, -0.5f, r), V3(x_cab, 0.5f, z_floor), B);                     // chassis
  m.add_box(V3(-f.hl + e, -f.hw + 0.1f, r), V3(-f.hl + 0.3f, f.hw - 0.1f, r + 0.3f), B);  // bumper
  add_axle_pair(m, f.hl - 0.6f * cab_len, f.hw, r, 0.3f);
  add_axle_pair(m, -f.hl + 0.2f * f.L, f.hw, r, 0.3f);
  add_axle_pair(m, -f.hl + 0.2f * f.L + 2.2f * r, f.hw, r, 0.3f);
  add_plate_x(m, -f.hl, 0.26f, r + 0.1f, r + 0.21f, Material::kPlate);
  return m;
}

TriangleMesh make_motorbike_mesh(const VehicleDims& d) {
  const Frame f(d);
  const float r = std::min({0.32f, 0.23f * f.H, 0.2f * f.L});
  TriangleMesh m;
  const Material B = Material::kVehicleBody;
  add_wheel(m, f.hl - r, -0.075f, 0.075f, r);
  add_wheel(m, -f.hl + r, -0.075f, 0.075f, r);
  m.add_box(V3(-f.hl + r, -0.15f, r), V3(f.hl - r, 0.15f, 0.6f * f.H), B);  // engine, tank
  m.add_box(V3(0.2f * f.L, -f.hw, 0.68f * f.H), V3(0.24f * f.L, f.hw, 0.72f * f.H), B);    // bars
  m.add_box(V3(-0.2f * f.L, -0.2f, 0.6f * f.H), V3(0.02f * f.L, 0.2f, 0.86f * f.H), B);    // rider
  m.add_box(V3(-0.12f * f.L, -0.12f, 0.86f * f.H), V3(0.0f, 0.12f, f.H), B);               // helmet
  m.add_box(V3(-0.1f * f.L, -0.22f, 0.35f * f.H), V3(0.1f * f.L, 0.22f, 0.62f * f.H), B);  // legs
  return m;
}

TriangleMesh make_pedestrian_mesh(const VehicleDims& d) {
  const Frame f(d);
  TriangleMesh m;
  const Material B = Material::kVehicleBody;  // clothing: a diffuse reflector like paintwork
  m.add_box(V3(0.0f, 0.05f * f.W, 0.0f), V3(f.hl, 0.3f * f.W, 0.5f * f.H), B);     // leg ahead
  m.add_box(V3(-f.hl, -0.3f * f.W, 0.0f), V3(0.0f, -0.05f * f.W, 0.5f * f.H), B);  // leg behind
  m.add_box(V3(-0.3f * f.L, -0.33f * f.W, 0.48f * f.H), V3(0.3f * f.L, 0.33f * f.W, 0.82f * f.H),
            B);
  m.add_box(V3(-0.15f * f.L, 0.33f * f.W, 0.45f * f.H), V3(0.15f * f.L, f.hw, 0.8f * f.H), B);
  m.add_box(V3(-0.15f * f.L, -f.hw, 0.45f * f.H), V3(0.15f * f.L, -0.33f * f.W, 0.8f * f.H), B);
  m.add_box(V3(-0.2f * f.L, -0.15f * f.W, 0.86f * f.H), V3(0.2f * f.L, 0.15f * f.W, f.H), B);
  m.add_box(V3(-0.08f * f.L, -0.07f * f.W, 0.82f * f.H), V3(0.08f * f.L, 0.07f * f.W, 0.86f * f.H),
            B);
  return m;
}

TriangleMesh make_vehicle_mesh(const std::string& kind, const VehicleDims& d) {
  if (kind == "van") return make_van_mesh(d);
  if (kind == "quadricycle") return make_quadricycle_mesh(d);
  if (kind == "car") return make_car_mesh(d);
  if (kind == "truck") return make_truck_mesh(d);
  if (kind == "motorbike") return make_motorbike_mesh(d);
  if (kind == "pedestrian") return make_pedestrian_mesh(d);
  throw std::invalid_argument("unknown vehicle kind '" + kind + "'");
}

}  // namespace lb
