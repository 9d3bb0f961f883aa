#pragma once
// The ray-cast scene: the static world committed once, each vehicle an instance whose transform
// (two time steps: sweep start and end, for motion during a LiDAR sweep) is updated per frame
// by committing a small scene of instances only. Embree is its engine and stays behind this
// header (sim/src/ray_scene_impl.hpp): callers cast rays one at a time (RayScene::cast) or in
// batches (lb/sim/ray_cast.hpp).
//
// Layout (RaySceneOptions::layout, measured in bench/lidar_bench.cpp, docs/performance.md):
// kSplit (default) keeps the world's triangles flat in a static scene of their own and the
// actors' motion-blurred instances in a second scene, so a ray through the world pays neither
// an instance transform nor a motion-blur BVH; a caster intersects the world, then the actors
// up to the world hit (cast_rays does). kCombined is the former single top-level scene (the
// world an identity instance beside the actors): one call per ray, the baseline.
#include <cstdint>
#include <lb/core/types.hpp>
#include <lb/sim/mesh.hpp>
#include <memory>
#include <optional>
#include <vector>

namespace lb {

// One ray-tracing device (Embree's, single-threaded), shared by the scenes built on it; its
// errors are logged.
class RayDevice {
 public:
  RayDevice();
  ~RayDevice();
  RayDevice(const RayDevice&) = delete;
  RayDevice& operator=(const RayDevice&) = delete;

  struct Impl;
  const Impl& impl() const { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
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
// The BVH builder's quality (Embree's RTC_BUILD_QUALITY_LOW/MEDIUM/HIGH).
enum class BuildQuality : std::uint8_t { kLow = 0, kMedium = 1, kHigh = 2 };

struct RaySceneOptions {
  SceneLayout layout = SceneLayout::kSplit;
  // Watertight triangle tests (and conservative BVH bounds): a ray through an edge shared by two
  // triangles (the diagonal of every road quad, straight below the sensor) cannot slip through.
  bool robust = true;
  BuildQuality world_quality = BuildQuality::kHigh;  // the static world, built once
  // The world's Material::kFence triangles (catch fences) are a geometry of their own whose
  // intersection filter lets a ray through with this probability [0..1], drawn from a hash of
  // the ray (origin, direction), the triangle and `fence_seed`: the same ray always gets the
  // same answer, in packets or one by one; otherwise the ray returns from the mesh.
  double fence_pass_probability = kDefaultFencePassProbability;
  std::uint64_t fence_seed = 0;
};

// The filter's draw for one ray and fence triangle, uniform in [0, 1).
double fence_draw(std::uint64_t seed, const float org[3], const float dir[3], unsigned prim_id);

class RayScene {
 public:
  // Builds and commits the static world once.
  RayScene(std::shared_ptr<RayDevice> device, const TriangleMesh& world,
           RaySceneOptions options = {});
  ~RayScene();
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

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

  // Per world triangle, its static object id (World::triangle_objects()); labels hits.
  void set_world_objects(std::vector<std::uint32_t> per_triangle);
  bool has_actor(std::uint32_t actor_id) const;
  SceneLayout layout() const;

  struct Impl;
  const Impl& impl() const { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace lb
