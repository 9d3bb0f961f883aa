#pragma once
// Batches of rays through an EmbreeScene: 16-wide packets (rtcIntersect16 with a valid mask)
// or one rtcIntersect1 per ray. Results carry what the return model needs.
#include <Eigen/Core>
#include <cstdint>
#include <lb/sim/embree_scene.hpp>

namespace lb {

// How rays are handed to Embree. bench/lidar_bench.cpp measures both; packets are the default.
enum class RayPath : std::uint8_t { kPacket16 = 0, kSingle = 1 };

struct CastRay {
  Eigen::Vector3f origin_world = Eigen::Vector3f::Zero();  // [m]
  Eigen::Vector3f dir_world = Eigen::Vector3f::UnitX();    // unit
  float max_range_m = 100.0f;
  float time = 0.0f;  // Embree ray time in [0, 1] across the sweep
};

struct CastHit {
  bool hit = false;
  float range_m = 0.0f;
  float cos_incidence = 1.0f;  // |cos| of the angle between the ray and the surface normal
  HitLabel label;
};

// Casts rays[0..n) and writes hits[0..n).
void cast_rays(const EmbreeScene& scene, RayPath path, const CastRay* rays, int n, CastHit* hits);

}  // namespace lb
