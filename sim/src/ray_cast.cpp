#include <algorithm>
#include <cmath>
#include <lb/sim/ray_cast.hpp>

#include "ray_scene_impl.hpp"

namespace lb {
namespace {

// Ray i of the batch, its Embree result read back into h. Written in place, field by field:
// a CastHit built on the stack and copied out costs a store-forwarding stall per ray.
inline void read_hit(const RayScene::Impl& scene, const RayBatch& ray, std::size_t i, float tfar,
                     float ngx, float ngy, float ngz, unsigned geom_id, unsigned prim_id,
                     unsigned inst_id, CastHit& h) {
  if (geom_id == RTC_INVALID_GEOMETRY_ID) {
    h = CastHit{};
    return;
  }
  h.hit = true;
  h.range_m = tfar;
  // The world (no instance, or an identity one) reports Ng in world axes; actors in their
  // object space. |cos| = |Ng . d| / |Ng| for the unit ray direction d, in float for the world.
  if (!scene.is_world(inst_id)) {
    const Eigen::Vector3d n =
        scene.normal_to_world(Eigen::Vector3d(ngx, ngy, ngz), inst_id, ray.time[i]);
    const Eigen::Vector3d d(ray.dir_x[i], ray.dir_y[i], ray.dir_z[i]);
    h.cos_incidence = static_cast<float>(std::abs(n.dot(d)));
  } else {
    const float len2 = ngx * ngx + ngy * ngy + ngz * ngz;
    const float dot = ngx * ray.dir_x[i] + ngy * ray.dir_y[i] + ngz * ray.dir_z[i];
    h.cos_incidence = len2 > 0.0f ? std::min(1.0f, std::abs(dot) / std::sqrt(len2)) : 1.0f;
  }
  h.label = scene.label(geom_id, prim_id, inst_id);
}

// Whether the segment org + t dir, t in [0, tfar], can meet the box. Conservative: the box is
// padded (by far more than float rounding over a LiDAR's range) and a NaN slab (dir 0 on the
// box's face) counts as a meeting.
bool may_meet(const Eigen::AlignedBox3f& box, float ox, float oy, float oz, float dx, float dy,
              float dz, float tfar) {
  constexpr float kPadM = 0.05f;
  if (box.isEmpty()) return false;  // no actor has a triangle
  const float o[3] = {ox, oy, oz}, d[3] = {dx, dy, dz};
  float t0 = 0.0f, t1 = tfar;
  for (int k = 0; k < 3; ++k) {
    const float inv = 1.0f / d[k];
    float a = (box.min()[k] - kPadM - o[k]) * inv, b = (box.max()[k] + kPadM - o[k]) * inv;
    if (a > b) std::swap(a, b);
    if (a > t0) t0 = a;  // NaN compares false: the slab does not narrow [t0, t1]
    if (b < t1) t1 = b;
  }
  return t0 <= t1;
}

void intersect16(const RayScene::Impl& scene, RTCIntersectContext& ctx, const int* valid,
                 RTCRayHit16& rh) {
  if (RTCScene world = scene.world_handle()) rtcIntersect16(valid, world, &ctx, &rh);
  if (!scene.cast_top()) return;
  bool any = scene.options.layout == SceneLayout::kCombined;
  const RTCRay16& r = rh.ray;
  for (int i = 0; i < 16 && !any; ++i)
    any = valid[i] && may_meet(scene.actor_bounds, r.org_x[i], r.org_y[i], r.org_z[i], r.dir_x[i],
                               r.dir_y[i], r.dir_z[i], r.tfar[i]);
  if (any) rtcIntersect16(valid, scene.top, &ctx, &rh);
}

void cast_single(const RayScene::Impl& scene, RTCIntersectContext& ctx, const RayBatch& rays,
                 std::size_t i, CastHit& out) {
  RTCRayHit rh;
  rh.ray.org_x = rays.org_x[i];
  rh.ray.org_y = rays.org_y[i];
  rh.ray.org_z = rays.org_z[i];
  rh.ray.dir_x = rays.dir_x[i];
  rh.ray.dir_y = rays.dir_y[i];
  rh.ray.dir_z = rays.dir_z[i];
  rh.ray.tnear = 0.0f;
  rh.ray.tfar = rays.max_range_m[i];
  rh.ray.time = rays.time[i];
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  scene.intersect1(ctx, rh);
  read_hit(scene, rays, i, rh.ray.tfar, rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z, rh.hit.geomID,
           rh.hit.primID, rh.hit.instID[0], out);
}

// Lanes [0, n) of the packet starting at ray `first`; idle lanes are masked off.
void cast_packet(const RayScene::Impl& scene, RTCIntersectContext& ctx, const RayBatch& rays,
                 std::size_t first, int n, CastHit* out) {
  alignas(64) RTCRayHit16 rh;
  alignas(64) int valid[16];
  const auto lanes = [&](const std::vector<float>& from, float* to) {
    std::copy_n(from.data() + first, n, to);
    std::fill(to + n, to + 16, from[first]);  // a live ray's value, never traced
  };
  lanes(rays.org_x, rh.ray.org_x);
  lanes(rays.org_y, rh.ray.org_y);
  lanes(rays.org_z, rh.ray.org_z);
  lanes(rays.dir_x, rh.ray.dir_x);
  lanes(rays.dir_y, rh.ray.dir_y);
  lanes(rays.dir_z, rh.ray.dir_z);
  lanes(rays.max_range_m, rh.ray.tfar);
  lanes(rays.time, rh.ray.time);
  for (int i = 0; i < 16; ++i) {
    valid[i] = i < n ? -1 : 0;
    rh.ray.tnear[i] = 0.0f;
    rh.ray.mask[i] = 0xFFFFFFFFu;
    rh.ray.id[i] = static_cast<unsigned>(i);
    rh.ray.flags[i] = 0;
    rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
  }
  intersect16(scene, ctx, valid, rh);
  for (int i = 0; i < n; ++i)
    read_hit(scene, rays, first + i, rh.ray.tfar[i], rh.hit.Ng_x[i], rh.hit.Ng_y[i], rh.hit.Ng_z[i],
             rh.hit.geomID[i], rh.hit.primID[i], rh.hit.instID[0][i], out[i]);
}

}  // namespace

void RayScene::Impl::intersect1(RTCIntersectContext& ctx, RTCRayHit& rh) const {
  if (RTCScene w = world_handle()) rtcIntersect1(w, &ctx, &rh);
  if (!cast_top()) return;
  const RTCRay& r = rh.ray;
  if (options.layout == SceneLayout::kSplit &&
      !may_meet(actor_bounds, r.org_x, r.org_y, r.org_z, r.dir_x, r.dir_y, r.dir_z, r.tfar))
    return;
  rtcIntersect1(top, &ctx, &rh);
}

void RayBatch::resize(std::size_t n) {
  for (auto* v : {&org_x, &org_y, &org_z, &dir_x, &dir_y, &dir_z, &max_range_m, &time})
    v->resize(n);
}

void cast_rays(const RayScene& rayscene, RayPath path, const RayBatch& rays, int n, CastHit* hits) {
  const RayScene::Impl& scene = rayscene.impl();
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  if (path == RayPath::kSingle) {
    for (int i = 0; i < n; ++i) cast_single(scene, ctx, rays, std::size_t(i), hits[i]);
    return;
  }
  // The scanner hands packets of one laser over consecutive firings: rays from nearly one
  // point, a fraction of a degree apart (LidarConfig::block_sequences).
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  for (int i = 0; i < n; i += 16)
    cast_packet(scene, ctx, rays, std::size_t(i), std::min(16, n - i), hits + i);
}

}  // namespace lb
