#pragma once
// Batches of rays through a RayScene: 16-wide packets (Embree's rtcIntersect16 with a valid
// mask) or one rtcIntersect1 per ray, both in sim/src/ray_cast.cpp. Results carry what a
// return model needs (the LiDAR's, sensors/).
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <lb/sim/ray_scene.hpp>
#include <vector>

namespace lb {

// How rays are handed to Embree. bench/lidar_bench.cpp measures both; packets are the default.
enum class RayPath : std::uint8_t { kPacket16 = 0, kSingle = 1 };

// Rays in structure-of-arrays order, the layout of Embree's 16-wide packets: ray i is lane
// i % 16 of packet i / 16, so a packet is sixteen contiguous floats of every field.
struct RayBatch {
  std::vector<float> org_x, org_y, org_z;  // origin in the world [m]
  std::vector<float> dir_x, dir_y, dir_z;  // unit direction in the world
  std::vector<float> max_range_m;          // [m]
  std::vector<float> time;                 // Embree ray time in [0, 1] across the sweep

  void resize(std::size_t n);
  std::size_t size() const { return org_x.size(); }
  void set(std::size_t i, const Eigen::Vector3f& origin_world, const Eigen::Vector3f& dir_world,
           float max_range, float ray_time) {
    org_x[i] = origin_world.x();
    org_y[i] = origin_world.y();
    org_z[i] = origin_world.z();
    dir_x[i] = dir_world.x();
    dir_y[i] = dir_world.y();
    dir_z[i] = dir_world.z();
    max_range_m[i] = max_range;
    time[i] = ray_time;
  }
};

struct CastHit {
  bool hit = false;
  float range_m = 0.0f;
  float cos_incidence = 1.0f;  // |cos| of the angle between the ray and the surface normal
  HitLabel label;
};

// Casts rays[0..n) (n <= rays.size()) and writes hits[0..n).
void cast_rays(const RayScene& scene, RayPath path, const RayBatch& rays, int n, CastHit* hits);

}  // namespace lb
