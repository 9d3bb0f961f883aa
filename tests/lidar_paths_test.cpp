// The LiDAR's speed paths (bench/lidar_bench.cpp, docs/performance.md) against each other: how
// rays are grouped for Embree and the scene layout must not change what the scanner reports.
#include <gtest/gtest.h>

#include <cmath>

#include <lb/testing/lidar_scenes.hpp>

namespace {

using namespace lb_test;  // NOLINT: test helpers

// How rays are grouped for Embree (packets of one laser over 16 firings, one packet per firing,
// single rays) and the scene layout change only the speed: the frames are the same, point for
// point, with noise, dropouts, divergence sub-rays, a moving sensor and a moving van.
TEST(LidarScanner, RayGroupingAndSceneLayoutDoNotChangeTheFrame) {
  lb::RaySceneOptions combined;
  combined.layout = lb::SceneLayout::kCombined;
  lb::TriangleMesh world = ground();
  world.append(wall(25.0f, 50.0f, -1.0f, 4.0f));
  lb::RayScene split_scene(device(), world), combined_scene(device(), world, combined);
  for (lb::RayScene* s : {&split_scene, &combined_scene}) {
    s->add_actor(3, van_mesh());
    s->set_actor_motion(3, lb::planar_pose(12, -3, 0, 0.3), lb::planar_pose(14, -3, 0, 0.35));
    s->commit();
  }
  lb::LidarConfig cfg;  // spec noise on
  cfg.dropout_probability = 0.05;
  cfg.seed = 9;
  const lb::Pose start = at(0, 0, 1.8), end = lb::planar_pose(2.0, 0.1, 1.8, 0.05);
  for (int subs : {0, 5}) {
    cfg.divergence_rays = subs;
    cfg.block_sequences = 16;
    const lb::LidarFrame ref = lb::LidarScanner(cfg).scan(split_scene, start, end, 0.3, 3);
    ASSERT_GT(ref.points.size(), 5000u);
    int van = 0;
    for (const auto& p : ref.points) van += p.actor_id == 3;
    EXPECT_GT(van, 50);
    struct Variant {
      int block;
      lb::RayPath path;
      const lb::RayScene* scene;
    };
    for (const Variant& v : {Variant{1, lb::RayPath::kPacket16, &combined_scene},
                             Variant{7, lb::RayPath::kPacket16, &split_scene},
                             Variant{16, lb::RayPath::kSingle, &split_scene},
                             Variant{16, lb::RayPath::kPacket16, &combined_scene}}) {
      cfg.block_sequences = v.block;
      cfg.ray_path = v.path;
      const lb::LidarFrame f = lb::LidarScanner(cfg).scan(*v.scene, start, end, 0.3, 3);
      ASSERT_EQ(f.points.size(), ref.points.size()) << "block " << v.block;
      size_t requantised = 0;  // float rounding moved the range across a 2 mm quantum
      for (size_t i = 0; i < f.points.size(); ++i) {
        const lb::LidarPoint &a = f.points[i], &b = ref.points[i];
        ASSERT_EQ(a.ring, b.ring) << i;
        ASSERT_EQ(a.actor_id, b.actor_id) << i;
        EXPECT_EQ(a.time_s, b.time_s);
        const double d = std::sqrt((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) +
                                   (a.z - b.z) * (a.z - b.z));
        EXPECT_LT(d, 0.0021) << i;
        requantised += d > 1e-4;
        EXPECT_NEAR(a.intensity, b.intensity, 1.0) << i;
      }
      EXPECT_LT(requantised, ref.points.size() / 100) << "block " << v.block;
    }
    cfg.ray_path = lb::RayPath::kPacket16;
  }
}

}  // namespace
