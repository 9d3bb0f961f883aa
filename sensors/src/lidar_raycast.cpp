#include <algorithm>
#include <cmath>
#include <lb/sensors/lidar_raycast.hpp>

namespace lb {
namespace {

CastHit make_hit(const EmbreeScene& scene, const CastRay& ray, float tfar, float ngx, float ngy,
                 float ngz, unsigned geom_id, unsigned prim_id, unsigned inst_id) {
  CastHit h;
  if (geom_id == RTC_INVALID_GEOMETRY_ID) return h;
  h.hit = true;
  h.range_m = tfar;
  Eigen::Vector3d n(ngx, ngy, ngz);
  // The world (an identity instance, or no instance) reports Ng in world axes; actors in
  // their object space.
  if (inst_id != RTC_INVALID_GEOMETRY_ID && inst_id != scene.world_instance_id()) {
    n = scene.normal_to_world(n, inst_id, ray.time);
  } else {
    const double len = n.norm();
    n = len > 0.0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d::UnitZ();
  }
  h.cos_incidence = static_cast<float>(std::abs(n.dot(ray.dir_world.cast<double>())));
  h.label = scene.label(geom_id, prim_id, inst_id);
  return h;
}

void cast_single(const EmbreeScene& scene, RTCIntersectContext& ctx, const CastRay& ray,
                 CastHit& out) {
  RTCRayHit rh;
  rh.ray.org_x = ray.origin_world.x();
  rh.ray.org_y = ray.origin_world.y();
  rh.ray.org_z = ray.origin_world.z();
  rh.ray.dir_x = ray.dir_world.x();
  rh.ray.dir_y = ray.dir_world.y();
  rh.ray.dir_z = ray.dir_world.z();
  rh.ray.tnear = 0.0f;
  rh.ray.tfar = ray.max_range_m;
  rh.ray.time = ray.time;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(scene.handle(), &ctx, &rh);
  out = make_hit(scene, ray, rh.ray.tfar, rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z, rh.hit.geomID,
                 rh.hit.primID, rh.hit.instID[0]);
}

void cast_packet(const EmbreeScene& scene, RTCIntersectContext& ctx, const CastRay* rays, int n,
                 CastHit* out) {
  alignas(64) RTCRayHit16 rh;
  alignas(64) int valid[16];
  for (int i = 0; i < 16; ++i) {
    const CastRay& r = rays[std::min(i, n - 1)];  // idle lanes copy a live ray, masked off
    valid[i] = i < n ? -1 : 0;
    rh.ray.org_x[i] = r.origin_world.x();
    rh.ray.org_y[i] = r.origin_world.y();
    rh.ray.org_z[i] = r.origin_world.z();
    rh.ray.dir_x[i] = r.dir_world.x();
    rh.ray.dir_y[i] = r.dir_world.y();
    rh.ray.dir_z[i] = r.dir_world.z();
    rh.ray.tnear[i] = 0.0f;
    rh.ray.tfar[i] = r.max_range_m;
    rh.ray.time[i] = r.time;
    rh.ray.mask[i] = 0xFFFFFFFFu;
    rh.ray.id[i] = static_cast<unsigned>(i);
    rh.ray.flags[i] = 0;
    rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
  }
  rtcIntersect16(valid, scene.handle(), &ctx, &rh);
  for (int i = 0; i < n; ++i)
    out[i] = make_hit(scene, rays[i], rh.ray.tfar[i], rh.hit.Ng_x[i], rh.hit.Ng_y[i],
                      rh.hit.Ng_z[i], rh.hit.geomID[i], rh.hit.primID[i], rh.hit.instID[0][i]);
}

}  // namespace

void cast_rays(const EmbreeScene& scene, RayPath path, const CastRay* rays, int n, CastHit* hits) {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  if (path == RayPath::kSingle) {
    for (int i = 0; i < n; ++i) cast_single(scene, ctx, rays[i], hits[i]);
    return;
  }
  // Rays of one firing sequence leave one point in nearly the same direction band: coherent.
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  for (int i = 0; i < n; i += 16) cast_packet(scene, ctx, rays + i, std::min(16, n - i), hits + i);
}

}  // namespace lb
