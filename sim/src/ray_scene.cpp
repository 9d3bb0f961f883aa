#include <spdlog/spdlog.h>

#include <cmath>
#include <cstring>
#include <lb/core/error.hpp>
#include <lb/core/pose.hpp>
#include "ray_scene_impl.hpp"

namespace lb {
namespace {

void error_callback(void*, RTCError code, const char* message) {
  spdlog::error("embree error {}: {}", static_cast<int>(code), message ? message : "");
}

// Uploads a mesh (only the triangles listed in `subset`, when given) as a committed triangle
// geometry of `scene`; returns its geometry id.
unsigned attach_mesh(RTCDevice device, RTCScene scene, const TriangleMesh& mesh,
                     const std::vector<std::uint32_t>* subset = nullptr,
                     RTCFilterFunctionN filter = nullptr, void* user = nullptr) {
  RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.vertices.size()));
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    v[3 * i + 0] = mesh.vertices[i].x();
    v[3 * i + 1] = mesh.vertices[i].y();
    v[3 * i + 2] = mesh.vertices[i].z();
  }
  const size_t n = subset ? subset->size() : mesh.triangles.size();
  auto* t = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), n));
  for (size_t i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k)
      t[3 * i + k] = static_cast<unsigned>(mesh.triangles[subset ? (*subset)[i] : i][k]);
  if (filter) {
    rtcSetGeometryUserData(geom, user);
    rtcSetGeometryIntersectFilterFunction(geom, filter);
  }
  rtcCommitGeometry(geom);
  const unsigned id = rtcAttachGeometry(scene, geom);
  rtcReleaseGeometry(geom);
  return id;
}

void to_embree(const Pose& T, float out[12]) {  // RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR
  const Eigen::Matrix<double, 3, 4> M = T.matrix().topRows<3>();
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 3; ++r) out[3 * c + r] = static_cast<float>(M(r, c));
}

std::uint64_t mix64(std::uint64_t z) {  // splitmix64's finaliser
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

std::uint64_t bits(float f) {
  std::uint32_t u = 0;
  std::memcpy(&u, &f, sizeof u);
  return u;
}

}  // namespace
double fence_draw(std::uint64_t seed, const float org[3], const float dir[3], unsigned prim_id) {
  std::uint64_t h = mix64(seed ^ 0x6A09E667F3BCC909ull);
  for (int k = 0; k < 3; ++k) h = mix64(h ^ (bits(org[k]) << 32 | bits(dir[k])));
  h = mix64(h ^ prim_id);
  return double(h >> 11) * 0x1.0p-53;
}

namespace {

// Rejects the candidate hits on the fence that the ray passes (valid[i] = 0: Embree goes on
// to whatever lies behind).
void filter_fence(const RTCFilterFunctionNArguments* args) {
  const auto* p = static_cast<const RayScene::Impl::FenceFilter*>(args->geometryUserPtr);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    const float org[3] = {RTCRayN_org_x(args->ray, args->N, i),
                          RTCRayN_org_y(args->ray, args->N, i),
                          RTCRayN_org_z(args->ray, args->N, i)};
    const float dir[3] = {RTCRayN_dir_x(args->ray, args->N, i),
                          RTCRayN_dir_y(args->ray, args->N, i),
                          RTCRayN_dir_z(args->ray, args->N, i)};
    if (fence_draw(p->seed, org, dir, RTCHitN_primID(args->hit, args->N, i)) < p->pass_probability)
      args->valid[i] = 0;
  }
}

RTCBuildQuality to_embree(BuildQuality q) {
  switch (q) {
    case BuildQuality::kLow:
      return RTC_BUILD_QUALITY_LOW;
    case BuildQuality::kMedium:
      return RTC_BUILD_QUALITY_MEDIUM;
    case BuildQuality::kHigh:
      break;
  }
  return RTC_BUILD_QUALITY_HIGH;
}

RTCSceneFlags robust_flag(const RaySceneOptions& o) {
  return o.robust ? RTC_SCENE_FLAG_ROBUST : RTC_SCENE_FLAG_NONE;
}

// The world's triangles as one geometry, or two when it has catch fences: the opaque ones and
// the kFence ones with their pass filter (primID -> mesh triangle in world_prims, fence_prims).
void attach_world(RTCDevice device, const TriangleMesh& world, RayScene::Impl& s) {
  for (std::uint32_t i = 0; i < world.triangles.size(); ++i)
    (world.materials[i] == Material::kFence ? s.fence_prims : s.world_prims).push_back(i);
  if (s.fence_prims.empty()) {  // one geometry, primID = triangle
    s.world_prims.clear();
    s.world_geom_id = attach_mesh(device, s.world, world);
    return;
  }
  s.fence_filter = {s.options.fence_pass_probability, s.options.fence_seed};
  if (!s.world_prims.empty()) s.world_geom_id = attach_mesh(device, s.world, world, &s.world_prims);
  s.fence_geom_id =
      attach_mesh(device, s.world, world, &s.fence_prims,
                  s.fence_filter.pass_probability > 0.0 ? filter_fence : nullptr, &s.fence_filter);
}

// The actor of that id in `s` (a RayScene::Impl, const or not), or null.
template <class Scene>
auto* find(Scene& s, std::uint32_t actor_id) {
  decltype(&s.actors.front()) found = nullptr;
  for (auto& a : s.actors)
    if (a.actor_id == actor_id) found = &a;
  return found;
}

// The actor's box at both time steps, added to `into`.
void extend(const RayScene::Impl::Actor& a, Eigen::AlignedBox3f& into) {
  if (a.box_vehicle.isEmpty()) return;
  for (const Pose* T : {&a.T_world_vehicle_t0, &a.T_world_vehicle_t1}) {
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3d corner_vehicle =
          a.box_vehicle.corner(Eigen::AlignedBox3f::CornerType(c)).cast<double>();
      into.extend(Eigen::Vector3f((*T * corner_vehicle).cast<float>()));
    }
  }
}

}  // namespace

RayDevice::RayDevice() : impl_(std::make_unique<Impl>()) {
  impl_->device = rtcNewDevice("threads=1");
  if (!impl_->device) throw RuntimeError("embree: cannot create a device");
  rtcSetDeviceErrorFunction(impl_->device, error_callback, nullptr);
}

RayDevice::~RayDevice() { rtcReleaseDevice(impl_->device); }

RayScene::RayScene(std::shared_ptr<RayDevice> device, const TriangleMesh& world,
                   RaySceneOptions options)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.device = std::move(device);
  s.options = options;
  s.world_materials = world.materials;
  const RTCDevice dev = s.device->impl().device;
  s.top = rtcNewScene(dev);
  rtcSetSceneFlags(s.top, RTCSceneFlags(RTC_SCENE_FLAG_DYNAMIC | robust_flag(options)));
  rtcSetSceneBuildQuality(s.top, RTC_BUILD_QUALITY_LOW);  // a few instances, rebuilt per frame
  if (!world.empty()) {
    // The world is its own scene, built once: a per-frame commit of top then rebuilds a BVH
    // over a handful of instances, not the world.
    s.world = rtcNewScene(dev);
    rtcSetSceneFlags(s.world, robust_flag(options));
    rtcSetSceneBuildQuality(s.world, to_embree(options.world_quality));
    attach_world(dev, world, s);
    rtcCommitScene(s.world);
    if (options.layout == SceneLayout::kCombined) {  // the world as an identity instance
      RTCGeometry inst = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_INSTANCE);
      rtcSetGeometryInstancedScene(inst, s.world);
      float xfm[12];
      to_embree(Pose::Identity(), xfm);
      rtcSetGeometryTransform(inst, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, xfm);
      rtcCommitGeometry(inst);
      s.world_inst_id = rtcAttachGeometry(s.top, inst);
      rtcReleaseGeometry(inst);
    }
  }
  rtcCommitScene(s.top);
}

RayScene::~RayScene() {
  for (auto& a : impl_->actors) rtcReleaseScene(a.child);
  rtcReleaseScene(impl_->top);
  if (impl_->world) rtcReleaseScene(impl_->world);
}

void RayScene::add_actor(std::uint32_t actor_id, const TriangleMesh& mesh_vehicle) {
  if (has_actor(actor_id)) throw RuntimeError("embree: actor added twice");
  Impl& s = *impl_;
  const RTCDevice dev = s.device->impl().device;
  Impl::Actor a{actor_id, rtcNewScene(dev), RTC_INVALID_GEOMETRY_ID, mesh_vehicle.materials, {}};
  for (const auto& v : mesh_vehicle.vertices) a.box_vehicle.extend(v);
  rtcSetSceneFlags(a.child, robust_flag(s.options));
  if (!mesh_vehicle.empty()) attach_mesh(dev, a.child, mesh_vehicle);
  rtcCommitScene(a.child);
  RTCGeometry inst = rtcNewGeometry(dev, RTC_GEOMETRY_TYPE_INSTANCE);
  rtcSetGeometryInstancedScene(inst, a.child);
  rtcSetGeometryTimeStepCount(inst, 2);
  a.inst_geom_id = rtcAttachGeometry(s.top, inst);
  rtcReleaseGeometry(inst);
  s.actors.push_back(a);
  set_actor_pose(actor_id, Pose::Identity());
}

void RayScene::set_actor_motion(std::uint32_t actor_id, const Pose& T_world_vehicle_t0,
                                const Pose& T_world_vehicle_t1) {
  Impl::Actor* a = find(*impl_, actor_id);
  if (!a) throw RuntimeError("embree: unknown actor " + std::to_string(actor_id));
  RTCGeometry inst = rtcGetGeometry(impl_->top, a->inst_geom_id);
  float xfm[12];
  to_embree(T_world_vehicle_t0, xfm);
  rtcSetGeometryTransform(inst, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, xfm);
  to_embree(T_world_vehicle_t1, xfm);
  rtcSetGeometryTransform(inst, 1, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, xfm);
  rtcCommitGeometry(inst);
  a->T_world_vehicle_t0 = T_world_vehicle_t0;
  a->T_world_vehicle_t1 = T_world_vehicle_t1;
}

void RayScene::commit() {
  rtcCommitScene(impl_->top);
  impl_->actor_bounds.setEmpty();
  for (const auto& a : impl_->actors) extend(a, impl_->actor_bounds);
}

void RayScene::set_world_objects(std::vector<std::uint32_t> per_triangle) {
  impl_->world_objects = std::move(per_triangle);
}

bool RayScene::has_actor(std::uint32_t actor_id) const { return find(*impl_, actor_id) != nullptr; }

SceneLayout RayScene::layout() const { return impl_->options.layout; }

Eigen::Vector3d RayScene::Impl::normal_to_world(const Eigen::Vector3d& Ng, unsigned inst_id,
                                                float time) const {
  Eigen::Vector3d n = Ng;
  if (inst_id != RTC_INVALID_GEOMETRY_ID) {
    if (const Actor* a = find_by_instance(inst_id))
      n = interpolate(a->T_world_vehicle_t0, a->T_world_vehicle_t1, time).linear() * Ng;
  }
  const double len = n.norm();
  return len > 0.0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d::UnitZ();
}

std::optional<RayHit> RayScene::cast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir_unit,
                                     double max_range_m, float time) const {
  const Impl& s = *impl_;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh{};
  rh.ray.org_x = static_cast<float>(origin.x());
  rh.ray.org_y = static_cast<float>(origin.y());
  rh.ray.org_z = static_cast<float>(origin.z());
  rh.ray.dir_x = static_cast<float>(dir_unit.x());
  rh.ray.dir_y = static_cast<float>(dir_unit.y());
  rh.ray.dir_z = static_cast<float>(dir_unit.z());
  rh.ray.tnear = 0.0f;
  rh.ray.tfar = static_cast<float>(max_range_m);
  rh.ray.time = time;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  s.intersect1(ctx, rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  RayHit hit;
  hit.range_m = rh.ray.tfar;
  hit.normal_world = s.normal_to_world(Eigen::Vector3d(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z),
                                       rh.hit.instID[0], time);
  if (hit.normal_world.dot(dir_unit) > 0) hit.normal_world = -hit.normal_world;
  hit.label = s.label(rh.hit.geomID, rh.hit.primID, rh.hit.instID[0]);
  return hit;
}

}  // namespace lb
