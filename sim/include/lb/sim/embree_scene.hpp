#pragma once
// The Embree scene: the static world committed once, each vehicle an instance whose transform
// (two time steps: sweep start and end, for motion during a LiDAR sweep) is updated per frame
// by committing a small scene of instances only.
//
// Layout (EmbreeSceneOptions::layout, measured in bench/lidar_bench.cpp, docs/performance.md):
// kSplit (default) keeps the world's triangles flat in a static scene of their own and the
// actors' motion-blurred instances in a second scene, so a ray through the world pays neither
// an instance transform nor a motion-blur BVH; a caster intersects the world, then the actors
// up to the world hit (cast_rays does). kCombined is the former single top-level scene (the
// world an identity instance beside the actors): one call per ray, the baseline.
#include <embree3/rtcore.h>

#include <cstdint>
#include <lb/core/types.hpp>
#include <lb/sim/mesh.hpp>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

namespace lb {

// RAII owner of an RTCDevice with an error callback that logs Embree's errors.
class EmbreeDevice {
 public:
  EmbreeDevice();
  ~EmbreeDevice();
  EmbreeDevice(const EmbreeDevice&) = delete;
  EmbreeDevice& operator=(const EmbreeDevice&) = delete;
  RTCDevice get() const { return device_; }

 private:
  RTCDevice device_;
};

// What a ray hit: the actor (0 = static world) and the surface material.
struct HitLabel {
  std::uint32_t actor_id = 0;
  Material material = Material::kUnknown;
  std::uint32_t object_id = 0;  // static world object (StaticObject::id), 0 none or an actor
};

struct RayHit {
  double range_m = 0.0;
  Eigen::Vector3d normal_world = Eigen::Vector3d::UnitZ();  // unit, facing the ray origin
  HitLabel label;
};

enum class SceneLayout : std::uint8_t { kSplit = 0, kCombined = 1 };

struct EmbreeSceneOptions {
  SceneLayout layout = SceneLayout::kSplit;
  // Watertight triangle tests (and conservative BVH bounds): a ray through an edge shared by two
  // triangles (the diagonal of every road quad, straight below the sensor) cannot slip through.
  bool robust = true;
  RTCBuildQuality world_quality = RTC_BUILD_QUALITY_HIGH;  // the static world, built once
  // The world's Material::kFence triangles (catch fences) are a geometry of their own whose
  // intersection filter lets a ray through with this probability [0..1], drawn from a hash of
  // the ray (origin, direction), the triangle and `fence_seed`: the same ray always gets the
  // same answer, in packets or one by one; otherwise the ray returns from the mesh.
  double fence_pass_probability = kDefaultFencePassProbability;
  std::uint64_t fence_seed = 0;
};

// The filter's draw for one ray and fence triangle, uniform in [0, 1).
double fence_draw(std::uint64_t seed, const float org[3], const float dir[3], unsigned prim_id);

class EmbreeScene {
 public:
  // Builds and commits the static world once.
  EmbreeScene(std::shared_ptr<EmbreeDevice> device, const TriangleMesh& world,
              EmbreeSceneOptions options = {});
  ~EmbreeScene();
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  // Adds a vehicle (mesh in its vehicle frame) as an instance; placed at the origin until moved.
  void add_actor(std::uint32_t actor_id, const TriangleMesh& mesh_vehicle);
  // Sets the instance transform at ray time 0 (start) and 1 (end); see commit().
  void set_actor_motion(std::uint32_t actor_id, const Pose& T_world_vehicle_t0,
                        const Pose& T_world_vehicle_t1);
  void set_actor_pose(std::uint32_t actor_id, const Pose& T_world_vehicle) {
    set_actor_motion(actor_id, T_world_vehicle, T_world_vehicle);
  }
  // Commits the top-level scene (the world's geometry is not rebuilt).
  void commit();

  // One ray, for tools and tests; `time` in [0, 1] across the motion interval.
  std::optional<RayHit> cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir_unit,
                             double max_range_m, float time = 0.0f) const;

  // Labels a hit from Embree's ids. inst_id RTC_INVALID_GEOMETRY_ID (a hit in world_handle())
  // or world_instance_id() (kCombined) is the world; otherwise instID[0] of an actor instance
  // (in actors_handle(), which for kCombined is handle()).
  HitLabel label(unsigned geom_id, unsigned prim_id, unsigned inst_id) const;
  // Per world triangle, its static object id (World::triangle_objects()); labels hits.
  void set_world_objects(std::vector<std::uint32_t> per_triangle) {
    world_objects_ = std::move(per_triangle);
  }
  // Embree reports Ng of instanced geometry in the instance's object space: this rotates it
  // into the world at ray time `time` and normalises it (the world instance: identity).
  Eigen::Vector3d normal_to_world(const Eigen::Vector3d& Ng, unsigned inst_id, float time) const;

  // kCombined: everything (world instance and actors); kSplit: the actors only.
  RTCScene handle() const { return top_; }
  // kSplit: the static world's triangles (no instance), null for an empty world; kCombined: null.
  RTCScene world_handle() const { return layout() == SceneLayout::kSplit ? world_ : nullptr; }
  // The scene holding the actor instances (handle() in both layouts).
  RTCScene actors_handle() const { return top_; }
  bool has_actors() const { return !actors_.empty(); }
  SceneLayout layout() const { return options_.layout; }
  // kCombined: the world's instance id in handle(); kSplit: RTC_INVALID_GEOMETRY_ID.
  unsigned world_instance_id() const { return world_inst_id_; }
  bool has_actor(std::uint32_t actor_id) const;

 private:
  struct Actor {
    std::uint32_t actor_id;
    RTCScene child;
    unsigned inst_geom_id;
    std::vector<Material> materials;
    Pose T_world_vehicle_t0 = Pose::Identity();
    Pose T_world_vehicle_t1 = Pose::Identity();
  };
  void attach_world(const TriangleMesh& world);  // world_: opaque and fence geometries
  static void filter_fence(const RTCFilterFunctionNArguments* args);
  const Actor* find_by_instance(unsigned inst_id) const;
  Actor* find(std::uint32_t actor_id);

  std::shared_ptr<EmbreeDevice> device_;
  EmbreeSceneOptions options_;
  RTCScene top_ = nullptr;
  RTCScene world_ = nullptr;                              // the static world, committed once
  unsigned world_inst_id_ = RTC_INVALID_GEOMETRY_ID;      // its instance in top_ (kCombined)
  unsigned world_geom_id_ = RTC_INVALID_GEOMETRY_ID;      // its opaque triangles in world_
  unsigned fence_geom_id_ = RTC_INVALID_GEOMETRY_ID;      // its kFence triangles (none: invalid)
  std::vector<std::uint32_t> world_prims_, fence_prims_;  // primID -> mesh triangle (if split)
  struct FenceFilter {
    double pass_probability = 0.0;
    std::uint64_t seed = 0;
  } fence_filter_;
  std::vector<Material> world_materials_;
  std::vector<std::uint32_t> world_objects_;  // empty: no object labels
  std::vector<Actor> actors_;
};

}  // namespace lb
