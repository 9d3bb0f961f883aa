#include <spdlog/spdlog.h>

#include <cmath>
#include <cstring>
#include <lb/core/error.hpp>
#include <lb/core/pose.hpp>
#include <lb/sim/embree_scene.hpp>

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

// Rejects the candidate hits on the fence that the ray passes (valid[i] = 0: Embree goes on
// to whatever lies behind).
void EmbreeScene::filter_fence(const RTCFilterFunctionNArguments* args) {
  const auto* p = static_cast<const FenceFilter*>(args->geometryUserPtr);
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

EmbreeDevice::EmbreeDevice() : device_(rtcNewDevice("threads=1")) {
  if (!device_) throw RuntimeError("embree: cannot create a device");
  rtcSetDeviceErrorFunction(device_, error_callback, nullptr);
}

EmbreeDevice::~EmbreeDevice() { rtcReleaseDevice(device_); }

EmbreeScene::EmbreeScene(std::shared_ptr<EmbreeDevice> device, const TriangleMesh& world,
                         EmbreeSceneOptions options)
    : device_(std::move(device)), options_(options), world_materials_(world.materials) {
  const RTCSceneFlags robust = options_.robust ? RTC_SCENE_FLAG_ROBUST : RTC_SCENE_FLAG_NONE;
  top_ = rtcNewScene(device_->get());
  rtcSetSceneFlags(top_, RTCSceneFlags(RTC_SCENE_FLAG_DYNAMIC | robust));
  rtcSetSceneBuildQuality(top_, RTC_BUILD_QUALITY_LOW);  // a few instances, rebuilt per frame
  if (!world.empty()) {
    // The world is its own scene, built once: a per-frame commit of top_ then rebuilds a BVH
    // over a handful of instances, not the world.
    world_ = rtcNewScene(device_->get());
    rtcSetSceneFlags(world_, robust);
    rtcSetSceneBuildQuality(world_, options_.world_quality);
    attach_world(world);
    rtcCommitScene(world_);
    if (options_.layout == SceneLayout::kCombined) {  // the world as an identity instance
      RTCGeometry inst = rtcNewGeometry(device_->get(), RTC_GEOMETRY_TYPE_INSTANCE);
      rtcSetGeometryInstancedScene(inst, world_);
      float xfm[12];
      to_embree(Pose::Identity(), xfm);
      rtcSetGeometryTransform(inst, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, xfm);
      rtcCommitGeometry(inst);
      world_inst_id_ = rtcAttachGeometry(top_, inst);
      rtcReleaseGeometry(inst);
    }
  }
  rtcCommitScene(top_);
}

void EmbreeScene::attach_world(const TriangleMesh& world) {
  for (std::uint32_t i = 0; i < world.triangles.size(); ++i)
    (world.materials[i] == Material::kFence ? fence_prims_ : world_prims_).push_back(i);
  if (fence_prims_.empty()) {  // one geometry, primID = triangle
    world_prims_.clear();
    world_geom_id_ = attach_mesh(device_->get(), world_, world);
    return;
  }
  fence_filter_ = {options_.fence_pass_probability, options_.fence_seed};
  if (!world_prims_.empty())
    world_geom_id_ = attach_mesh(device_->get(), world_, world, &world_prims_);
  fence_geom_id_ =
      attach_mesh(device_->get(), world_, world, &fence_prims_,
                  fence_filter_.pass_probability > 0.0 ? filter_fence : nullptr, &fence_filter_);
}

EmbreeScene::~EmbreeScene() {
  for (auto& a : actors_) rtcReleaseScene(a.child);
  rtcReleaseScene(top_);
  if (world_) rtcReleaseScene(world_);
}

void EmbreeScene::add_actor(std::uint32_t actor_id, const TriangleMesh& mesh_vehicle) {
  if (has_actor(actor_id)) throw RuntimeError("embree: actor added twice");
  Actor a{actor_id, rtcNewScene(device_->get()), RTC_INVALID_GEOMETRY_ID, mesh_vehicle.materials};
  rtcSetSceneFlags(a.child, options_.robust ? RTC_SCENE_FLAG_ROBUST : RTC_SCENE_FLAG_NONE);
  if (!mesh_vehicle.empty()) attach_mesh(device_->get(), a.child, mesh_vehicle);
  rtcCommitScene(a.child);
  RTCGeometry inst = rtcNewGeometry(device_->get(), RTC_GEOMETRY_TYPE_INSTANCE);
  rtcSetGeometryInstancedScene(inst, a.child);
  rtcSetGeometryTimeStepCount(inst, 2);
  a.inst_geom_id = rtcAttachGeometry(top_, inst);
  rtcReleaseGeometry(inst);
  actors_.push_back(a);
  set_actor_pose(actor_id, Pose::Identity());
}

void EmbreeScene::set_actor_motion(std::uint32_t actor_id, const Pose& T_world_vehicle_t0,
                                   const Pose& T_world_vehicle_t1) {
  Actor* a = find(actor_id);
  if (!a) throw RuntimeError("embree: unknown actor " + std::to_string(actor_id));
  RTCGeometry inst = rtcGetGeometry(top_, a->inst_geom_id);
  float xfm[12];
  to_embree(T_world_vehicle_t0, xfm);
  rtcSetGeometryTransform(inst, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, xfm);
  to_embree(T_world_vehicle_t1, xfm);
  rtcSetGeometryTransform(inst, 1, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, xfm);
  rtcCommitGeometry(inst);
  a->T_world_vehicle_t0 = T_world_vehicle_t0;
  a->T_world_vehicle_t1 = T_world_vehicle_t1;
}

void EmbreeScene::commit() { rtcCommitScene(top_); }

bool EmbreeScene::has_actor(std::uint32_t actor_id) const {
  for (const auto& a : actors_)
    if (a.actor_id == actor_id) return true;
  return false;
}

EmbreeScene::Actor* EmbreeScene::find(std::uint32_t actor_id) {
  for (auto& a : actors_)
    if (a.actor_id == actor_id) return &a;
  return nullptr;
}

const EmbreeScene::Actor* EmbreeScene::find_by_instance(unsigned inst_id) const {
  for (const auto& a : actors_)
    if (a.inst_geom_id == inst_id) return &a;
  return nullptr;
}

HitLabel EmbreeScene::label(unsigned geom_id, unsigned prim_id, unsigned inst_id) const {
  if (inst_id == RTC_INVALID_GEOMETRY_ID || inst_id == world_inst_id_) {
    std::size_t tri = world_materials_.size();  // none
    if (geom_id == world_geom_id_)
      tri = world_prims_.empty()            ? prim_id
            : prim_id < world_prims_.size() ? world_prims_[prim_id]
                                            : tri;
    else if (geom_id == fence_geom_id_ && prim_id < fence_prims_.size())
      tri = fence_prims_[prim_id];
    if (tri >= world_materials_.size()) return {};
    return {0, world_materials_[tri], tri < world_objects_.size() ? world_objects_[tri] : 0u};
  }
  const Actor* a = find_by_instance(inst_id);
  if (!a) return {};
  return {a->actor_id, prim_id < a->materials.size() ? a->materials[prim_id] : Material::kUnknown};
}

Eigen::Vector3d EmbreeScene::normal_to_world(const Eigen::Vector3d& Ng, unsigned inst_id,
                                             float time) const {
  Eigen::Vector3d n = Ng;
  if (inst_id != RTC_INVALID_GEOMETRY_ID) {
    if (const Actor* a = find_by_instance(inst_id))
      n = interpolate(a->T_world_vehicle_t0, a->T_world_vehicle_t1, time).linear() * Ng;
  }
  const double len = n.norm();
  return len > 0.0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d::UnitZ();
}

std::optional<RayHit> EmbreeScene::cast(const Eigen::Vector3d& origin,
                                        const Eigen::Vector3d& dir_unit, double max_range_m,
                                        float time) const {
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
  if (world_handle()) rtcIntersect1(world_handle(), &ctx, &rh);
  if (!actors_.empty() || options_.layout == SceneLayout::kCombined) {
    rtcIntersect1(top_, &ctx, &rh);  // kSplit: only nearer than the world hit (tfar)
  }
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  RayHit hit;
  hit.range_m = rh.ray.tfar;
  hit.normal_world = normal_to_world(Eigen::Vector3d(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z),
                                     rh.hit.instID[0], time);
  if (hit.normal_world.dot(dir_unit) > 0) hit.normal_world = -hit.normal_world;
  hit.label = label(rh.hit.geomID, rh.hit.primID, rh.hit.instID[0]);
  return hit;
}

}  // namespace lb
