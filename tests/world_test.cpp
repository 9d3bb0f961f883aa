// The generated Monza world, checked with rays through the Embree scene; vehicle meshes;
// OBJ/PLY export.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <lb/core/error.hpp>
#include <lb/scenarios/track_yaml.hpp>
#include <lb/sim/mesh_io.hpp>
#include <lb/sim/ray_scene.hpp>
#include <lb/sim/vehicle_mesh.hpp>
#include <lb/sim/world.hpp>
#include <map>
#include <sstream>

namespace {

using Eigen::Vector3d;
using lb::Material;

// The Monza world, built once for all tests.
struct MonzaWorld {
  lb::Track track = lb::load_track("monza");
  lb::TriangleMesh mesh = lb::build_world_mesh(track);
  std::shared_ptr<lb::RayDevice> device = std::make_shared<lb::RayDevice>();
  lb::RayScene scene{device, mesh};
};
const MonzaWorld& monza() {
  static const MonzaWorld w;
  return w;
}

Vector3d on_track(const lb::Track& t, double s, double lateral, double z) {
  const Eigen::Vector2d p = t.point(s, lateral);
  return {p.x(), p.y(), z};
}

std::map<Material, size_t> material_counts(const lb::TriangleMesh& m) {
  std::map<Material, size_t> n;
  for (Material x : m.materials) ++n[x];
  return n;
}

TEST(World, SizeIsModest) {
  const auto& w = monza();
  EXPECT_GT(w.mesh.triangles.size(), 10000u);
  EXPECT_LT(w.mesh.triangles.size(), 1000000u);
  EXPECT_EQ(w.mesh.materials.size(), w.mesh.triangles.size());
}

TEST(World, RayDownFromSensorHeightHitsTheRoad) {
  const auto& w = monza();
  for (double s = 0.0; s < w.track.length_m(); s += 7.3) {
    for (double lat : {0.0, -3.3, 3.3}) {
      const auto hit = w.scene.cast(on_track(w.track, s, lat, 1.8), Vector3d(0, 0, -1), 10.0);
      ASSERT_TRUE(hit.has_value()) << "s=" << s << " lat=" << lat;
      const Material m = hit->label.material;
      EXPECT_TRUE(m == Material::kAsphalt || m == Material::kPaint) << "s=" << s << " lat=" << lat;
      const double expected = m == Material::kPaint ? 1.795 : 1.8;
      EXPECT_NEAR(hit->range_m, expected, 2e-3) << "s=" << s << " lat=" << lat;
      EXPECT_EQ(hit->label.actor_id, 0u);
    }
  }
}

TEST(World, SidewaysRaysHitABarrierOrWall) {
  const auto& w = monza();
  const double edge = 0.5 * w.track.road_width_m();
  for (double s = 0.0; s < w.track.length_m(); s += 5.0) {
    const lb::TrackSample c = w.track.at(s);
    const Vector3d left(-std::sin(c.heading_rad), std::cos(c.heading_rad), 0.0);
    for (double sign : {1.0, -1.0}) {
      const auto hit = w.scene.cast(on_track(w.track, s, 0.0, 0.5), sign * left, 100.0);
      ASSERT_TRUE(hit.has_value()) << "s=" << s << " side=" << sign;
      const Material m = hit->label.material;
      EXPECT_TRUE(m == Material::kMetal || m == Material::kConcrete)
          << "s=" << s << " side=" << sign << " material " << lb::material_info(m).name;
      EXPECT_GT(hit->range_m, edge) << "s=" << s << " side=" << sign;
      EXPECT_LT(hit->range_m, 30.0) << "s=" << s << " side=" << sign;
    }
  }
}

TEST(World, OverpassDeckOverTheSerraglioStraight) {
  const auto& w = monza();
  const auto hit = w.scene.cast(on_track(w.track, 3610.0, 0.0, 0.5), Vector3d(0, 0, 1), 100.0);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->range_m, 6.0 - 0.5, 0.01);
  EXPECT_EQ(hit->label.material, Material::kConcrete);
  for (double lat : {-4.0, 4.0})  // spans the whole road
    EXPECT_TRUE(w.scene.cast(on_track(w.track, 3610.0, lat, 0.5), Vector3d(0, 0, 1), 100.0));
  EXPECT_FALSE(w.scene.cast(on_track(w.track, 3000.0, 0.0, 0.5), Vector3d(0, 0, 1), 1000.0));
}

TEST(World, DrivingAreaIsClear) {
  // Nothing but road, paint and kerbs between the road edges below the overpass deck.
  const auto& w = monza();
  const double edge = 0.5 * w.track.road_width_m();
  for (size_t i = 0; i < w.mesh.triangles.size(); ++i) {
    const Material m = w.mesh.materials[i];
    if (m == Material::kAsphalt || m == Material::kPaint || m == Material::kKerb) continue;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3f& v = w.mesh.vertices[w.mesh.triangles[i][k]];
      if (v.z() <= 0.0f || v.z() >= 5.9f) continue;  // ground below the road, the deck above
      const lb::TrackProjection p = w.track.project(v.head<2>().cast<double>());
      ASSERT_GT(std::abs(p.lateral_m), edge + 0.5)
          << lb::material_info(m).name << " at s=" << p.s_m << " lateral=" << p.lateral_m;
    }
  }
}

TEST(World, HasEveryKindOfSurface) {
  const auto n = material_counts(monza().mesh);
  for (Material m :
       {Material::kAsphalt, Material::kPaint, Material::kKerb, Material::kGrass, Material::kGravel,
        Material::kConcrete, Material::kMetal, Material::kSign, Material::kVegetation,
        Material::kBuilding, Material::kFence, Material::kVehicleBody})
    EXPECT_GT(n.count(m) ? n.at(m) : 0u, 0u) << lb::material_info(m).name;
  EXPECT_EQ(n.count(Material::kUnknown), 0u);
}

TEST(World, SameSeedSameWorldOtherSeedOtherTrees) {
  const auto& w = monza();
  EXPECT_EQ(lb::build_world_mesh(w.track).vertices, w.mesh.vertices);
  lb::WorldConfig other;
  other.seed = 99;
  EXPECT_NE(lb::build_world_mesh(w.track, other).vertices, w.mesh.vertices);
}

// The world with its static objects, and a scene that labels hits with them.
struct MonzaObjects {
  lb::Track track = lb::load_track("monza");
  lb::World world = lb::build_world(track);
  std::shared_ptr<lb::RayDevice> device = std::make_shared<lb::RayDevice>();
  lb::RayScene scene{device, world.mesh};
  MonzaObjects() { scene.set_world_objects(world.triangle_objects()); }
};
const MonzaObjects& monza_objects() {
  static const MonzaObjects w;
  return w;
}

bool box_contains(const lb::Box3& b, const Eigen::Vector3d& p, double slack_m) {
  const Eigen::Vector3d d = p - b.centre;
  const double c = std::cos(b.yaw_rad), s = std::sin(b.yaw_rad);
  return std::abs(c * d.x() + s * d.y()) <= 0.5 * b.length_m + slack_m &&
         std::abs(-s * d.x() + c * d.y()) <= 0.5 * b.width_m + slack_m &&
         std::abs(d.z()) <= 0.5 * b.height_m + slack_m;
}

TEST(World, StaticObjectsHaveIdsClassesAndTightBoxes) {
  const auto& w = monza_objects();
  const auto& objs = w.world.objects;
  ASSERT_GT(objs.size(), 1000u);
  EXPECT_EQ(w.world.mesh.vertices, monza().mesh.vertices);  // the same mesh as before
  std::map<std::string, size_t> per_class;
  std::uint32_t end = 0;
  for (size_t k = 0; k < objs.size(); ++k) {
    const lb::StaticObject& o = objs[k];
    ASSERT_EQ(o.id, k + 1);
    ASSERT_GE(o.first_triangle, end);  // in mesh order, disjoint
    ASSERT_LT(o.first_triangle, o.end_triangle);
    end = o.end_triangle;
    ++per_class[lb::to_string(o.cls)];
    for (std::uint32_t t = o.first_triangle; t < o.end_triangle; ++t)
      for (int v = 0; v < 3; ++v)
        ASSERT_TRUE(box_contains(
            o.box_world, w.world.mesh.vertices[w.world.mesh.triangles[t][v]].cast<double>(), 0.01))
            << lb::to_string(o.cls) << " " << o.id;
  }
  EXPECT_LE(end, w.world.mesh.triangles.size());
  for (const char* c : {"barrier", "wall", "pole", "sign", "tree", "building", "overpass_support",
                        "bush", "catch_fence", "marshal_post", "parked_vehicle", "pit_wall"})
    EXPECT_GT(per_class[c], 0u) << c;
  // One object per barrier segment, not a whole run of them: about a station step long (5 m
  // on straights; a few segments where the layout clamps offsets reach 10 m).
  std::size_t long_ones = 0;
  for (const lb::StaticObject& o : objs) {
    if (o.cls != lb::StaticClass::kBarrier) continue;
    EXPECT_LT(o.box_world.length_m, 12.0) << o.id;
    long_ones += o.box_world.length_m > 6.0 ? 1 : 0;
  }
  EXPECT_LT(long_ones, per_class["barrier"] / 100);
  const auto tri = w.world.triangle_objects();
  ASSERT_EQ(tri.size(), w.world.mesh.triangles.size());
  EXPECT_EQ(tri[objs[7].first_triangle], objs[7].id);
  EXPECT_EQ(tri[0], 0u);  // the road comes first and is no object
}

TEST(World, SidewaysHitsAreLabelledWithTheObjectHit) {
  const auto& w = monza_objects();
  for (double s = 0.0; s < w.track.length_m(); s += 50.0) {
    const lb::TrackSample c = w.track.at(s);
    const Vector3d left(-std::sin(c.heading_rad), std::cos(c.heading_rad), 0.0);
    const Vector3d origin = on_track(w.track, s, 0.0, 0.5);
    const auto hit = w.scene.cast(origin, left, 100.0);
    ASSERT_TRUE(hit.has_value()) << "s=" << s;
    ASSERT_GT(hit->label.object_id, 0u) << "s=" << s;
    const lb::StaticObject& o = w.world.objects.at(hit->label.object_id - 1);
    EXPECT_TRUE(o.cls == lb::StaticClass::kBarrier || o.cls == lb::StaticClass::kWall ||
                o.cls == lb::StaticClass::kPitWall)
        << s;
    EXPECT_TRUE(box_contains(o.box_world, origin + hit->range_m * left, 0.02)) << "s=" << s;
  }
  // The road below is no object.
  const auto down = w.scene.cast(on_track(w.track, 100.0, 0.0, 1.8), Vector3d(0, 0, -1), 10.0);
  ASSERT_TRUE(down.has_value());
  EXPECT_EQ(down->label.object_id, 0u);
}

TEST(VehicleMesh, BoundingBoxesMatchTheDimensions) {
  for (const std::string kind : {"van", "quadricycle", "car", "truck", "motorbike", "pedestrian"}) {
    for (const lb::VehicleDims d : {lb::default_dims(kind), lb::VehicleDims{4.1, 1.9, 2.2}}) {
      const lb::TriangleMesh m = lb::make_vehicle_mesh(kind, d);
      ASSERT_FALSE(m.empty()) << kind;
      Eigen::Vector3f lo = m.vertices[0], hi = lo;
      for (const auto& v : m.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
      EXPECT_NEAR(lo.x(), -d.length_m / 2, 0.01) << kind;
      EXPECT_NEAR(hi.x(), d.length_m / 2, 0.01) << kind;
      EXPECT_NEAR(lo.y(), -d.width_m / 2, 0.01) << kind;
      EXPECT_NEAR(hi.y(), d.width_m / 2, 0.01) << kind;
      EXPECT_NEAR(lo.z(), 0.0, 0.01) << kind;
      EXPECT_NEAR(hi.z(), d.height_m, 0.01) << kind;
    }
  }
  EXPECT_THROW(lb::make_vehicle_mesh("tank", {}), std::invalid_argument);
  EXPECT_THROW(lb::make_van_mesh({0.0, 2.0, 2.5}), std::invalid_argument);
}

TEST(VehicleMesh, VanRearFaceFillsItsBox) {
  // Rays along +x from behind, over a grid covering 80% of the width and the body's height,
  // all hit the rear face at x = -L/2 (within the plates' 4 mm stand-off).
  auto device = std::make_shared<lb::RayDevice>();
  lb::RayScene scene(device, lb::TriangleMesh{});
  scene.add_actor(1, lb::make_van_mesh());
  scene.commit();
  for (double y = -0.8; y <= 0.8; y += 0.1)
    for (double z = 0.4; z <= 2.45; z += 0.1) {
      const auto hit = scene.cast(Vector3d(-10.0, y, z), Vector3d(1, 0, 0), 100.0);
      ASSERT_TRUE(hit.has_value()) << y << " " << z;
      EXPECT_NEAR(hit->range_m, 10.0 - 2.5, 0.005) << y << " " << z;
    }
}

std::filesystem::path temp_dir() {
  const auto dir = std::filesystem::temp_directory_path() / "lb_world_test";
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(MeshIo, ObjRoundTripsWithMaterials) {
  const lb::TriangleMesh van = lb::make_van_mesh();
  const auto path = temp_dir() / "van.obj";
  lb::write_obj(van, path.string());
  EXPECT_TRUE(std::filesystem::exists(temp_dir() / "van.mtl"));
  std::ifstream in(path);
  size_t v = 0, f = 0;
  for (std::string line; std::getline(in, line);) {
    v += line.rfind("v ", 0) == 0;
    f += line.rfind("f ", 0) == 0;
  }
  EXPECT_EQ(v, van.vertices.size());
  EXPECT_EQ(f, van.triangles.size());
  const lb::TriangleMesh back = lb::read_obj(path.string());
  ASSERT_EQ(back.triangles.size(), van.triangles.size());
  EXPECT_EQ(material_counts(back), material_counts(van));
}

TEST(MeshIo, WorldPlyHeaderAndSizeAgree) {
  const auto& w = monza();
  const auto path = temp_dir() / "monza.ply";
  lb::write_mesh(w.mesh, path.string());
  std::ifstream in(path, std::ios::binary);
  size_t nv = 0, nf = 0;
  std::string line;
  while (std::getline(in, line) && line != "end_header") {
    std::istringstream ls(line);
    std::string a, b;
    size_t n = 0;
    if (ls >> a >> b >> n && a == "element") (b == "vertex" ? nv : nf) = n;
  }
  EXPECT_EQ(nv, w.mesh.vertices.size());
  EXPECT_EQ(nf, w.mesh.triangles.size());
  const auto body = std::filesystem::file_size(path) - static_cast<size_t>(in.tellg());
  EXPECT_EQ(body, nv * 12 + nf * (1 + 12 + 4));
}

TEST(MeshIo, BadInputIsAConfigError) {
  EXPECT_THROW(lb::write_mesh(lb::TriangleMesh{}, (temp_dir() / "x.stl").string()),
               lb::ConfigError);
  EXPECT_THROW(lb::read_obj((temp_dir() / "missing.obj").string()), lb::ConfigError);
  const auto bad = temp_dir() / "bad.obj";
  std::ofstream(bad) << "v 0 0 0\nv 1 0 0\nf 1 2 9\n";
  EXPECT_THROW(lb::read_obj(bad.string()), lb::ConfigError);
  const lb::TriangleMesh empty = lb::read_obj([&] {
    const auto p = temp_dir() / "empty.obj";
    lb::write_obj(lb::TriangleMesh{}, p.string());
    return p.string();
  }());
  EXPECT_TRUE(empty.empty());
}

}  // namespace
