// The world's families (issue 25): the park's trees and bushes, catch fences (a partially
// transmissive mesh), the pit wall and lane, marshal posts and parked service vehicles; each
// family's switch; OBJ groups per family; and what a VLP-16 sees of it on two straights.
#include <gtest/gtest.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <lb/core/pose.hpp>
#include <lb/scenarios/scenario_yaml.hpp>
#include <lb/scenarios/track_yaml.hpp>
#include <lb/sensors/lidar_scanner.hpp>
#include <lb/sim/mesh_io.hpp>
#include <lb/sim/ray_cast.hpp>
#include <lb/sim/ray_scene.hpp>
#include <lb/sim/world.hpp>
#include <map>
#include <string>

namespace {

using lb::Material;
using lb::StaticClass;

const lb::Track& monza() {
  static const lb::Track t = lb::load_track("monza");
  return t;
}
const lb::World& default_world() {
  static const lb::World w = lb::build_world(monza());
  return w;
}

std::map<StaticClass, std::size_t> class_counts(const lb::World& w) {
  std::map<StaticClass, std::size_t> n;
  for (const lb::StaticObject& o : w.objects) ++n[o.cls];
  return n;
}

TEST(WorldFamilies, RangesCoverTheMeshOnceInOrder) {
  const lb::World& w = default_world();
  ASSERT_FALSE(w.families.empty());
  std::uint32_t next = 0;
  for (const lb::FamilyRange& f : w.families) {
    EXPECT_EQ(f.first_triangle, next) << lb::to_string(f.family);
    EXPECT_LT(f.first_triangle, f.end_triangle) << lb::to_string(f.family);
    next = f.end_triangle;
  }
  EXPECT_EQ(next, w.mesh.triangles.size());
  EXPECT_EQ(w.families.size(), 14u);  // every family has triangles at Monza
  EXPECT_STREQ(lb::to_string(w.families.front().family), "road");
}

// The park: vegetation stands behind the barriers of whatever part of the track is nearest,
// none beside the main grandstand, and the Serraglio's tree lines hold at least half the
// nominal count (2 sides x rows x length / spacing; rejections near the overpass and corners).
TEST(WorldFamilies, TreeLinesStandBehindTheBarriersInThePark) {
  const lb::World& w = default_world();
  const lb::Track& t = monza();
  const lb::TrackDescription& d = t.description();
  const double barrier_back = 0.5 * t.road_width_m() + d.verge_left_m + d.barrier_offset_m + 0.3;
  const lb::WorldConfig cfg;
  std::size_t serraglio = 0, grandstand = 0;
  for (const lb::StaticObject& o : w.objects) {
    if (o.cls != StaticClass::kTree && o.cls != StaticClass::kBush) continue;
    for (std::uint32_t k = o.first_triangle; k < o.end_triangle; ++k)
      for (int v = 0; v < 3; ++v) {
        const auto& p = w.mesh.vertices[w.mesh.triangles[k][v]];
        ASSERT_GT(std::abs(t.project(p.head<2>().cast<double>()).lateral_m), barrier_back)
            << lb::to_string(o.cls) << " " << o.id;
      }
    if (o.cls != StaticClass::kTree) continue;
    const lb::TrackProjection q = t.project(o.box_world.centre.head<2>());
    serraglio += q.s_m >= 3383.0 && q.s_m < 3937.0;
    grandstand += q.s_m >= 40.0 && q.s_m < 260.0 && q.lateral_m > 0.0;
  }
  const double nominal =
      2.0 * cfg.vegetation.tree_rows * (3937.0 - 3383.0) / cfg.vegetation.tree_spacing_m;
  EXPECT_GE(double(serraglio), 0.5 * nominal);
  EXPECT_EQ(grandstand, 0u);
}

// Each switch removes its family and leaves the others' random draws as they were.
TEST(WorldFamilies, SwitchesRemoveOneFamilyEach) {
  const auto all = class_counts(default_world());
  for (StaticClass c :
       {StaticClass::kTree, StaticClass::kBush, StaticClass::kCatchFence, StaticClass::kMarshalPost,
        StaticClass::kParkedVehicle, StaticClass::kPitWall, StaticClass::kPole, StaticClass::kSign})
    EXPECT_GT(all.count(c) ? all.at(c) : 0u, 0u) << lb::to_string(c);
  lb::WorldConfig off;
  off.vegetation.bushes = false;
  off.catch_fences.enabled = false;
  off.pit.enabled = false;
  off.marshals.parked_vehicles = 0;
  const lb::World w = lb::build_world(monza(), off);
  const auto n = class_counts(w);
  for (StaticClass c : {StaticClass::kBush, StaticClass::kCatchFence, StaticClass::kPitWall,
                        StaticClass::kParkedVehicle})
    EXPECT_EQ(n.count(c), 0u) << lb::to_string(c);
  EXPECT_EQ(n.at(StaticClass::kTree), all.at(StaticClass::kTree));
  EXPECT_EQ(n.at(StaticClass::kMarshalPost), all.at(StaticClass::kMarshalPost));
  for (const lb::StaticObject& o : w.objects) EXPECT_NE(o.cls, StaticClass::kPitWall);
  lb::WorldConfig bare;
  bare.vegetation.trees = bare.vegetation.bushes = false;
  bare.buildings_enabled = bare.marshals.enabled = bare.poles = bare.signs = false;
  for (Material m : lb::build_world(monza(), bare).mesh.materials)
    EXPECT_TRUE(m != Material::kVegetation && m != Material::kBuilding && m != Material::kSign &&
                m != Material::kVehicleBody)
        << lb::material_info(m).name;
}

TEST(WorldFamilies, ParkedVehiclesAreStaticObjectsOffTheTrack) {
  const lb::World& w = default_world();
  const lb::WorldConfig cfg;
  std::size_t n = 0;
  for (const lb::StaticObject& o : w.objects) {
    if (o.cls != StaticClass::kParkedVehicle) continue;
    ++n;
    const lb::TrackProjection q = monza().project(o.box_world.centre.head<2>());
    EXPECT_GT(std::abs(q.lateral_m) - 0.5 * o.box_world.width_m,
              0.5 * monza().road_width_m() + 3.0);
    EXPECT_GT(o.box_world.length_m, 4.0);  // car 4.5, van 5, truck 8 m
  }
  EXPECT_EQ(n, std::size_t(cfg.marshals.parked_vehicles));
}

// A fence quad at x = 10 in front of a wall at x = 20, rays along +x over a grid of origins.
struct FenceRays {
  lb::TriangleMesh mesh;
  lb::RayBatch rays;
  FenceRays() {
    mesh.add_quad({10, -50, -50}, {10, 50, -50}, {10, 50, 50}, {10, -50, 50}, Material::kFence);
    mesh.add_quad({20, -50, -50}, {20, 50, -50}, {20, 50, 50}, {20, -50, 50}, Material::kConcrete);
    rays.resize(4000);
    for (std::size_t i = 0; i < rays.size(); ++i)
      rays.set(i, {0.0f, 0.01f * float(i % 80), 0.013f * float(i / 80)}, {1.0f, 0.0f, 0.0f}, 100.0f,
               0.0f);
  }
  // Returns per material and the labels, through one ray path.
  std::vector<Material> cast(double pass, std::uint64_t seed, lb::RayPath path) const {
    lb::RaySceneOptions o;
    o.fence_pass_probability = pass;
    o.fence_seed = seed;
    lb::RayScene scene(std::make_shared<lb::RayDevice>(), mesh, o);
    std::vector<lb::CastHit> hits(rays.size());
    lb::cast_rays(scene, path, rays, int(rays.size()), hits.data());
    std::vector<Material> out;
    for (const lb::CastHit& h : hits) out.push_back(h.hit ? h.label.material : Material::kUnknown);
    return out;
  }
};

double fence_share(const std::vector<Material>& m) {
  std::size_t n = 0;
  for (Material x : m) n += x == Material::kFence;
  return double(n) / double(m.size());
}

TEST(CatchFence, PassesRaysWithItsProbabilityDeterministically) {
  const FenceRays f;
  const auto opaque = f.cast(0.0, 1, lb::RayPath::kPacket16);
  EXPECT_EQ(fence_share(opaque), 1.0);
  const auto open = f.cast(1.0, 1, lb::RayPath::kPacket16);
  EXPECT_EQ(fence_share(open), 0.0);
  for (Material m : open) EXPECT_EQ(m, Material::kConcrete);  // through to the wall behind
  for (double p : {0.25, 0.5, 0.8}) {
    const auto a = f.cast(p, 1, lb::RayPath::kPacket16);
    // Binomial, 4000 rays: sigma <= 0.008; 4 sigma.
    EXPECT_NEAR(fence_share(a), 1.0 - p, 0.032) << p;
    EXPECT_EQ(a, f.cast(p, 1, lb::RayPath::kPacket16)) << p;  // the same rays, the same answers
    EXPECT_EQ(a, f.cast(p, 1, lb::RayPath::kSingle)) << p;    // in packets or one by one
    EXPECT_NE(a, f.cast(p, 2, lb::RayPath::kPacket16)) << p;  // another seed, other draws
  }
}

TEST(CatchFence, DrawIsUniformAndDependsOnEveryInput) {
  const float org[3] = {1.0f, 2.0f, 3.0f}, dir[3] = {0.0f, 0.6f, 0.8f};
  const double d = lb::fence_draw(5, org, dir, 7);
  EXPECT_GE(d, 0.0);
  EXPECT_LT(d, 1.0);
  EXPECT_EQ(d, lb::fence_draw(5, org, dir, 7));
  EXPECT_NE(d, lb::fence_draw(6, org, dir, 7));
  EXPECT_NE(d, lb::fence_draw(5, org, dir, 8));
  const float org2[3] = {1.0f, 2.0f, 3.0001f};
  EXPECT_NE(d, lb::fence_draw(5, org2, dir, 7));
  double sum = 0.0;
  for (unsigned i = 0; i < 10000; ++i) sum += lb::fence_draw(1, org, dir, i);
  EXPECT_NEAR(sum / 10000.0, 0.5, 0.015);  // 4 sigma of a uniform mean
}

// A VLP-16 frame on lane 0 at arc length s, looking along the track.
std::array<std::size_t, std::size_t(Material::kCount)> frame_materials(const lb::RayScene& scene,
                                                                       double s) {
  const lb::TrackSample c = monza().at(s);
  const Eigen::Vector2d p = monza().point(s, monza().lane_offset_m(0));
  const lb::Pose T = lb::planar_pose(p.x(), p.y(), 1.8, c.heading_rad);
  lb::LidarConfig cfg;
  cfg.range_noise_sigma_m = 0.0;
  const lb::LidarFrame f = lb::LidarScanner(cfg).scan(scene, T, T, 0.0, 0);
  std::array<std::size_t, std::size_t(Material::kCount)> n{};
  for (const lb::LidarPoint& q : f.points) ++n[q.material];
  return n;
}

// On the Serraglio's two straights (before and after the Curva del Serraglio) the old world's
// cross-section was the same, and so were the frames' per-material counts; the park differs.
TEST(WorldFamilies, FramesOnTwoStraightsDiffer) {
  const lb::World& w = default_world();
  lb::RayScene scene(std::make_shared<lb::RayDevice>(), w.mesh);
  const auto a = frame_materials(scene, 3050.0), b = frame_materials(scene, 3750.0);
  EXPECT_NE(a, b);
  for (const auto& n : {a, b}) {
    EXPECT_GT(n[std::size_t(Material::kVegetation)], 0u);
    EXPECT_GT(n[std::size_t(Material::kAsphalt)], 0u);
  }
}

// A scenario's world block: what it sets, and the defaults (the scenario's seed) without one.
TEST(WorldBlock, SetsTheFamiliesAndDefaultsToTheFullWorld) {
  const std::string src = LB_SOURCE_DIR;
  const lb::ScenarioConfig every =
      lb::load_scenario_file(src + "/tests/data/scenario_every_block.yaml");
  EXPECT_EQ(every.world.seed, 3u);
  EXPECT_EQ(every.world.vegetation.tree_rows, 3);
  EXPECT_EQ(every.world.catch_fences.pass_probability, 0.5);
  EXPECT_EQ(every.world.marshals.parked_vehicles, 6);
  const lb::ScenarioConfig paper =
      lb::load_scenario_file(src + "/scenarios/monza_serraglio_parabolica.yaml");
  EXPECT_EQ(paper.world.seed, paper.seed);  // no block: the scenario's seed, every family on
  const lb::WorldConfig d;
  EXPECT_TRUE(paper.world.vegetation.trees && paper.world.vegetation.bushes &&
              paper.world.catch_fences.enabled && paper.world.pit.enabled &&
              paper.world.marshals.enabled && paper.world.buildings_enabled);
  EXPECT_EQ(paper.world.vegetation.tree_spacing_m, d.vegetation.tree_spacing_m);
  EXPECT_EQ(paper.world.catch_fences.pass_probability, lb::kDefaultFencePassProbability);
}

TEST(MeshIo, ObjWritesOneObjectAndGroupPerFamily) {
  lb::TriangleMesh m;
  m.add_quad({0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, Material::kAsphalt);  // 0, 1
  m.add_triangle({0, 0, 1}, {1, 0, 1}, {0, 1, 1}, Material::kVegetation);      // 2
  m.add_triangle({0, 0, 2}, {1, 0, 2}, {0, 1, 2}, Material::kFence);           // 3
  const auto dir = std::filesystem::temp_directory_path() / "lb_world_families_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "g.obj").string();
  lb::write_obj(m, path, {{"road", 0, 2}, {"trees", 2, 3}});
  std::ifstream in(path);
  std::vector<std::string> heads;
  std::map<std::string, int> faces;
  std::string current;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("o ", 0) == 0) heads.push_back(current = line.substr(2));
    if (line.rfind("f ", 0) == 0) ++faces[current];
  }
  EXPECT_EQ(heads, (std::vector<std::string>{"road", "trees", "other"}));
  EXPECT_EQ(faces["road"], 2);
  EXPECT_EQ(faces["trees"], 1);
  EXPECT_EQ(faces["other"], 1);
  const lb::TriangleMesh back = lb::read_obj(path);
  EXPECT_EQ(back.triangles.size(), 4u);
  std::map<Material, int> mats;
  for (Material x : back.materials) ++mats[x];
  EXPECT_EQ(mats[Material::kFence], 1);
  EXPECT_EQ(mats[Material::kAsphalt], 2);
}

}  // namespace
