// The Embree scene with hand-made meshes: exact ranges, labels, instance moves and motion.
#include <gtest/gtest.h>

#include <cmath>
#include <lb/core/error.hpp>
#include <lb/core/pose.hpp>
#include <lb/sim/ray_scene.hpp>
#include <lb/sim/vehicle_mesh.hpp>
#include <memory>
#include <vector>

namespace {

using Eigen::Vector3d;
using Eigen::Vector3f;
using lb::Material;

// A 100 x 100 m road quad at z = 0 and a 1 m high barrier face at y = 7 m (x in [-50, 50]).
lb::TriangleMesh road_and_barrier() {
  lb::TriangleMesh m;
  m.add_quad(Vector3f(-50, -50, 0), Vector3f(50, -50, 0), Vector3f(50, 50, 0), Vector3f(-50, 50, 0),
             Material::kAsphalt);
  m.add_quad(Vector3f(-50, 7, 0), Vector3f(50, 7, 0), Vector3f(50, 7, 1), Vector3f(-50, 7, 1),
             Material::kMetal);
  return m;
}

class RaySceneTest : public ::testing::Test {
 protected:
  std::shared_ptr<lb::RayDevice> device = std::make_shared<lb::RayDevice>();
};

TEST_F(RaySceneTest, RayDownHitsRoadAtSensorHeight) {
  lb::RayScene scene(device, road_and_barrier());
  const auto hit = scene.cast(Vector3d(3.0, -2.0, 1.8), Vector3d(0, 0, -1), 100.0);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->range_m, 1.8, 1e-5);
  EXPECT_EQ(hit->label.material, Material::kAsphalt);
  EXPECT_EQ(hit->label.actor_id, 0u);
  EXPECT_NEAR(hit->normal_world.z(), 1.0, 1e-6);  // facing the ray origin
}

TEST_F(RaySceneTest, RaysThroughSharedEdgesNeverSlipThrough) {
  // The quad's diagonal runs (-50,-50)-(50,50): rays straight down onto it, and onto its
  // corners and outer edges, must all hit (watertight intersection).
  lb::RayScene scene(device, road_and_barrier());
  for (double x = -49.75; x < 50.0; x += 0.5) {
    const auto hit = scene.cast(Vector3d(x, x, 1.8), Vector3d(0, 0, -1), 10.0);
    ASSERT_TRUE(hit.has_value()) << x;
    EXPECT_NEAR(hit->range_m, 1.8, 1e-5);
  }
}

TEST_F(RaySceneTest, RayTowardBarrierHitsAtItsDistance) {
  lb::RayScene scene(device, road_and_barrier());
  const auto hit = scene.cast(Vector3d(0.0, 0.0, 0.5), Vector3d(0, 1, 0), 100.0);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->range_m, 7.0, 1e-5);
  EXPECT_EQ(hit->label.material, Material::kMetal);
  EXPECT_NEAR(hit->normal_world.y(), -1.0, 1e-6);
  // At 45 degrees in the horizontal plane: 7 * sqrt(2).
  const auto diag = scene.cast(Vector3d(0, 0, 0.5), Vector3d(1, 1, 0).normalized(), 100.0);
  ASSERT_TRUE(diag.has_value());
  EXPECT_NEAR(diag->range_m, 7.0 * std::sqrt(2.0), 1e-4);
}

TEST_F(RaySceneTest, SkyAndRangeLimitMiss) {
  lb::RayScene scene(device, road_and_barrier());
  EXPECT_FALSE(scene.cast(Vector3d(0, 0, 1.8), Vector3d(0, 0, 1), 100.0).has_value());
  EXPECT_FALSE(scene.cast(Vector3d(0, 0, 0.5), Vector3d(0, 1, 0), 6.9).has_value());
  EXPECT_FALSE(scene.cast(Vector3d(0, 0, 1.5), Vector3d(0, 1, 0), 100.0).has_value());  // over it
}

TEST_F(RaySceneTest, EmptyWorldMissesEverything) {
  lb::RayScene scene(device, lb::TriangleMesh{});
  for (const Vector3d& d : {Vector3d(0, 0, -1), Vector3d(1, 0, 0), Vector3d(0, 0, 1)})
    EXPECT_FALSE(scene.cast(Vector3d(0, 0, 1.8), d, 1000.0).has_value());
  scene.add_actor(3, lb::TriangleMesh{});  // an empty actor is legal and invisible
  scene.set_actor_pose(3, lb::planar_pose(5, 0, 0, 0));
  scene.commit();
  EXPECT_FALSE(scene.cast(Vector3d(0, 0, 1.0), Vector3d(1, 0, 0), 1000.0).has_value());
}

TEST_F(RaySceneTest, VanInstanceIsLabelledAndMoves) {
  lb::RayScene scene(device, road_and_barrier());
  const lb::VehicleDims van;  // 5.0 x 2.0 x 2.5
  scene.add_actor(7, lb::make_van_mesh(van));
  EXPECT_TRUE(scene.has_actor(7));
  EXPECT_THROW(scene.add_actor(7, lb::make_van_mesh(van)), lb::RuntimeError);
  // Van centre 20 m ahead, facing +x: its rear face (x = -L/2) is at x = 17.5.
  scene.set_actor_pose(7, lb::planar_pose(20, 0, 0, 0));
  scene.commit();
  const Vector3d origin(0, 0.6, 1.2), ahead(1, 0, 0);
  auto hit = scene.cast(origin, ahead, 100.0);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->range_m, 17.5, 0.01);
  EXPECT_EQ(hit->label.actor_id, 7u);
  EXPECT_EQ(hit->label.material, Material::kVehicleBody);
  EXPECT_NEAR(hit->normal_world.x(), -1.0, 1e-5);
  // Moved 10 m to the left (+y): the same ray misses, a ray 10 m further left hits.
  scene.set_actor_pose(7, lb::planar_pose(20, 10, 0, 0));
  scene.commit();
  EXPECT_FALSE(scene.cast(origin, ahead, 100.0).has_value());
  hit = scene.cast(origin + Vector3d(0, 10, 0), ahead, 100.0);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->range_m, 17.5, 0.01);
  EXPECT_EQ(hit->label.actor_id, 7u);
  // The world (its own static scene, no instance) still answers as the world: the road below
  // and the barrier beside it keep their materials.
  hit = scene.cast(Vector3d(0, 0, 1.8), Vector3d(0, 0, -1), 10.0);
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->label.actor_id, 0u);
  EXPECT_EQ(hit->label.material, Material::kAsphalt);
  hit = scene.cast(Vector3d(0, 0, 0.5), Vector3d(0, 1, 0), 10.0);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->range_m, 7.0, 1e-5);
  EXPECT_EQ(hit->label.actor_id, 0u);
  EXPECT_EQ(hit->label.material, Material::kMetal);
}

TEST_F(RaySceneTest, RetroreflectivePlateOnTheRear) {
  lb::RayScene scene(device, lb::TriangleMesh{});
  scene.add_actor(2, lb::make_van_mesh());
  scene.set_actor_pose(2, lb::planar_pose(10, 0, 0, 0));
  scene.commit();
  // The rear plate's centre is at y = 0, z = 0.3 + 0.205 m.
  const auto hit = scene.cast(Vector3d(0, 0, 0.505), Vector3d(1, 0, 0), 100.0);
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(hit->label.material, Material::kPlate);
  EXPECT_NEAR(hit->range_m, 7.5, 1e-3);
}

TEST_F(RaySceneTest, MotionTransformSeenAtBothTimes) {
  lb::RayScene scene(device, lb::TriangleMesh{});
  scene.add_actor(4, lb::make_van_mesh());
  // Facing the sensor side-on: yaw 90 deg, so the van's right side (y = -W/2) faces -x.
  // t0: centre at x = 20, t1: x = 30 -> side face at x = 19 and 29.
  scene.set_actor_motion(4, lb::planar_pose(20, 0, 0, M_PI / 2),
                         lb::planar_pose(30, 0, 0, M_PI / 2));
  scene.commit();
  const Vector3d origin(0, 0, 1.0), ahead(1, 0, 0);
  const auto h0 = scene.cast(origin, ahead, 100.0, 0.0f);
  const auto h1 = scene.cast(origin, ahead, 100.0, 1.0f);
  const auto hm = scene.cast(origin, ahead, 100.0, 0.5f);
  ASSERT_TRUE(h0 && h1 && hm);
  EXPECT_NEAR(h0->range_m, 19.0, 0.01);
  EXPECT_NEAR(h1->range_m, 29.0, 0.01);
  EXPECT_NEAR(hm->range_m, 24.0, 0.01);
  EXPECT_EQ(h1->label.actor_id, 4u);
}

TEST_F(RaySceneTest, InstanceNormalsTurnWithTheActorOverTheMotion) {
  lb::RayScene scene(device, lb::TriangleMesh{});
  scene.add_actor(5, lb::make_van_mesh());
  // Yaw 90 degrees at t0 and 180 at t1, centred at the origin: a ray from -20 m along +x meets
  // the van's left side (normal +y in the vehicle, turned to -x) at t0, 1 m (half the width)
  // from the centre, and its front (normal +x, turned to -x) at t1, 2.5 m from it.
  scene.set_actor_motion(5, lb::planar_pose(0, 0, 0, M_PI / 2), lb::planar_pose(0, 0, 0, M_PI));
  scene.commit();
  const double range_m[2] = {19.0, 17.5};
  for (const int t : {0, 1}) {
    const auto hit = scene.cast(Vector3d(-20, 0, 1.0), Vector3d(1, 0, 0), 100.0, float(t));
    ASSERT_TRUE(hit.has_value()) << t;
    EXPECT_EQ(hit->label.actor_id, 5u);
    EXPECT_NEAR(hit->range_m, range_m[t], 0.01) << t;  // the mesh's panels stand 4 mm proud
    EXPECT_NEAR((hit->normal_world - Vector3d(-1, 0, 0)).norm(), 0.0, 1e-5) << t;
  }
  // A ray from above at t0 meets the roof: the normal turns up whatever the yaw.
  const auto roof = scene.cast(Vector3d(0, 0, 10), Vector3d(0, 0, -1), 100.0, 0.0f);
  ASSERT_TRUE(roof.has_value());
  EXPECT_NEAR((roof->normal_world - Vector3d(0, 0, 1)).norm(), 0.0, 1e-5);
}

// The former single top-level scene (the world an identity instance beside the actors) and the
// split one (flat static world, actors apart) answer every ray the same, ROBUST or not.
TEST_F(RaySceneTest, SplitAndCombinedLayoutsGiveTheSameHits) {
  lb::RaySceneOptions combined;
  combined.layout = lb::SceneLayout::kCombined;
  lb::RaySceneOptions fast;
  fast.robust = false;
  std::vector<std::unique_ptr<lb::RayScene>> scenes;
  for (const auto& o : {lb::RaySceneOptions{}, combined, fast}) {
    scenes.push_back(std::make_unique<lb::RayScene>(device, road_and_barrier(), o));
    scenes.back()->add_actor(7, lb::make_van_mesh());
    scenes.back()->set_actor_motion(7, lb::planar_pose(20, 0, 0, 0),
                                    lb::planar_pose(25, 1, 0, 0.1));
    scenes.back()->commit();
  }
  EXPECT_EQ(scenes[1]->layout(), lb::SceneLayout::kCombined);
  int actor_hits = 0, world_hits = 0;
  for (int i = 0; i < 200; ++i) {
    const double a = 2 * M_PI * i / 200.0, t = (i % 5) / 4.0;
    const Vector3d dir = Vector3d(std::cos(a), std::sin(a), -0.05 * (i % 3)).normalized();
    const auto ref = scenes[0]->cast(Vector3d(0, 0.3, 1.2), dir, 100.0, float(t));
    for (size_t k = 1; k < scenes.size(); ++k) {
      const auto h = scenes[k]->cast(Vector3d(0, 0.3, 1.2), dir, 100.0, float(t));
      ASSERT_EQ(h.has_value(), ref.has_value()) << i << " layout " << k;
      if (!h) continue;
      EXPECT_NEAR(h->range_m, ref->range_m, 1e-4) << i;
      EXPECT_EQ(h->label.actor_id, ref->label.actor_id) << i;
      EXPECT_EQ(h->label.material, ref->label.material) << i;
      EXPECT_NEAR((h->normal_world - ref->normal_world).norm(), 0.0, 1e-5) << i;
    }
    if (ref) (ref->label.actor_id == 7 ? actor_hits : world_hits)++;
  }
  EXPECT_GT(actor_hits, 0);  // the van in front (time-dependent) and the world around it
  EXPECT_GT(world_hits, 0);
}

TEST_F(RaySceneTest, UnknownActorThrows) {
  lb::RayScene scene(device, lb::TriangleMesh{});
  EXPECT_THROW(scene.set_actor_pose(9, lb::Pose::Identity()), lb::RuntimeError);
}

}  // namespace
