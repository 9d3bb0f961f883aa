#pragma once
// Embree's side of RayScene and RayDevice, private to sim/: the scene handles and the id maps
// that turn Embree's (geomID, primID, instID) into a HitLabel. ray_scene.cpp builds it,
// ray_cast.cpp casts through it.
#include <embree3/rtcore.h>

#include <Eigen/Geometry>
#include <lb/core/pose.hpp>
#include <lb/sim/ray_scene.hpp>
#include <vector>

namespace lb {

struct RayDevice::Impl {
  RTCDevice device = nullptr;
};

struct RayScene::Impl {
  struct Actor {
    std::uint32_t actor_id;
    RTCScene child;
    unsigned inst_geom_id;
    std::vector<Material> materials;
    Eigen::AlignedBox3f box_vehicle;  // the mesh's box in its vehicle frame (empty: no mesh)
    Pose T_world_vehicle_t0 = Pose::Identity();
    Pose T_world_vehicle_t1 = Pose::Identity();
  };
  struct FenceFilter {
    double pass_probability = 0.0;
    std::uint64_t seed = 0;
  };

  std::shared_ptr<RayDevice> device;
  RaySceneOptions options;
  RTCScene top = nullptr;
  RTCScene world = nullptr;                             // the static world, committed once
  unsigned world_inst_id = RTC_INVALID_GEOMETRY_ID;     // its instance in top (kCombined)
  unsigned world_geom_id = RTC_INVALID_GEOMETRY_ID;     // its opaque triangles in world
  unsigned fence_geom_id = RTC_INVALID_GEOMETRY_ID;     // its kFence triangles (none: invalid)
  std::vector<std::uint32_t> world_prims, fence_prims;  // primID -> mesh triangle (if split)
  FenceFilter fence_filter;
  std::vector<Material> world_materials;
  std::vector<std::uint32_t> world_objects;  // empty: no object labels
  std::vector<Actor> actors;
  // The world box all actors cover over the motion interval, as of the last commit(): the
  // union of each mesh's box at both time steps holds it at every ray time (Embree interpolates
  // the transforms linearly, so every vertex moves on the segment between its end positions).
  Eigen::AlignedBox3f actor_bounds;

  // kSplit: the static world's triangles (no instance), null for an empty world; kCombined: null.
  RTCScene world_handle() const { return options.layout == SceneLayout::kSplit ? world : nullptr; }
  // Whether a caster must intersect `top` after the world: the actors' scene (kSplit) or
  // everything (kCombined).
  bool cast_top() const { return !actors.empty() || options.layout == SceneLayout::kCombined; }
  const Actor* find_by_instance(unsigned inst_id) const {
    for (const auto& a : actors)
      if (a.inst_geom_id == inst_id) return &a;
    return nullptr;
  }
  // Whether inst_id is the world: no instance (kSplit) or its identity instance (kCombined).
  bool is_world(unsigned inst_id) const {
    return inst_id == RTC_INVALID_GEOMETRY_ID || inst_id == world_inst_id;
  }
  // One ray (ray_cast.cpp): kSplit, the static world first, then the actors nearer than its
  // hit (tfar) unless the ray cannot reach their box; kCombined, one call.
  void intersect1(RTCIntersectContext& ctx, RTCRayHit& rh) const;
  // Labels a hit from Embree's ids (inline: once per hit of every cast).
  HitLabel label(unsigned geom_id, unsigned prim_id, unsigned inst_id) const;
  // Embree reports Ng of instanced geometry in the instance's object space: this rotates it
  // into the world at ray time `time` and normalises it (the world: only normalised).
  Eigen::Vector3d normal_to_world(const Eigen::Vector3d& Ng, unsigned inst_id, float time) const;
};

inline HitLabel RayScene::Impl::label(unsigned geom_id, unsigned prim_id, unsigned inst_id) const {
  if (is_world(inst_id)) {
    std::size_t tri = world_materials.size();  // none
    if (geom_id == world_geom_id)
      tri = world_prims.empty()            ? prim_id
            : prim_id < world_prims.size() ? world_prims[prim_id]
                                           : tri;
    else if (geom_id == fence_geom_id && prim_id < fence_prims.size())
      tri = fence_prims[prim_id];
    if (tri >= world_materials.size()) return {};
    return {0, world_materials[tri], tri < world_objects.size() ? world_objects[tri] : 0u};
  }
  const Actor* a = find_by_instance(inst_id);
  if (!a) return {};
  return {a->actor_id, prim_id < a->materials.size() ? a->materials[prim_id] : Material::kUnknown};
}

}  // namespace lb
