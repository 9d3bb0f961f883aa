// The geometric detector on analytic VLP-16 frames (lb/testing/synthetic_scene.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <lb/detectors/geometric.hpp>
#include <stdexcept>

#include <lb/testing/synthetic_scene.hpp>

namespace lb {
namespace {

GeometricConfig single_frame_config() {
  GeometricConfig c;
  c.tracking = false;  // one frame: raw clusters
  return c;
}

DetectionResult detect_once(const LidarFrame& f, const GeometricConfig& c) {
  GeometricDetector det(c);
  return det.detect(f);
}

struct VanCase {
  const char* name;
  double x_m, y_m, yaw_deg;
  double tolerance_m;       // centre vs visible-point centroid
  double rect_tolerance_m;  // centre vs the rectangle around the visible points
};
// The paper's centre of symmetry is that of the component's grid rectangle: within half a
// cell per axis of the visible points' own rectangle, except where a face seen at a grazing
// angle leaves sparse isolated returns that the opening removes (larger tolerances below).

class GeometricVan : public ::testing::TestWithParam<VanCase> {};

// The van is found once, its grid-rectangle centre near the centroid of its visible points
// (the rectangle spans the visible cells only, so when two faces are seen the centroid,
// weighted to the nearer face, lies up to ~1.5 m off), its height from its points.
TEST_P(GeometricVan, DetectedAtCentroidOfVisiblePoints) {
  const VanCase& vc = GetParam();
  test::SyntheticScene scene;
  scene.boxes.push_back(test::van(vc.x_m, vc.y_m, vc.yaw_deg * M_PI / 180.0));
  const LidarFrame f = test::cast_vlp16(scene);
  GeometricConfig c = single_frame_config();
  c.grid.range_m = 70.0;  // the 60 m case lies outside the default +-50 m
  const auto r = detect_once(f, c);
  ASSERT_EQ(r.obstacles.size(), 1u) << vc.name;
  const Obstacle& o = r.obstacles[0];
  const Eigen::Vector2d centroid = test::visible_centroid(f, 1);
  EXPECT_LT((o.centre.head<2>() - centroid).norm(), vc.tolerance_m) << vc.name;
  const Eigen::Vector2d rect = test::visible_rectangle_centre(f, 1);
  EXPECT_LT((o.centre.head<2>() - rect).norm(), vc.rect_tolerance_m) << vc.name;
  double top_m = 0.0;  // highest return above the flat ground
  for (const auto& p : f.points)
    if (p.actor_id == 1) top_m = std::max(top_m, p.z + 1.8);
  EXPECT_NEAR(o.height_m, top_m, 0.01) << vc.name;
  EXPECT_NEAR(o.centre.z(), -1.8 + o.height_m / 2, 0.05) << vc.name;
  EXPECT_FALSE(o.point_indices.empty());
  for (auto i : o.point_indices) EXPECT_EQ(f.points[i].actor_id, 1u);
}

INSTANTIATE_TEST_SUITE_P(Poses, GeometricVan,
                         ::testing::Values(VanCase{"behind_5m", 7.5, 0.0, 0.0, 0.3, 0.3},
                                           VanCase{"behind_20m", 22.5, 0.0, 0.0, 0.3, 0.3},
                                           VanCase{"behind_60m", 62.5, 0.0, 0.0, 0.3, 0.3},
                                           VanCase{"beside_left_5m", 0.0, 5.0, 0.0, 0.4, 0.3},
                                           VanCase{"beside_right_12m", 3.0, -12.0, 0.0, 0.4, 0.4},
                                           VanCase{"diagonal_15m", 10.0, 10.0, 0.0, 1.5, 0.3},
                                           VanCase{"diagonal_yawed_30m", 25.0, -15.0, 35.0, 1.5,
                                                   0.3},
                                           VanCase{"behind_sensor_40m", -40.0, 3.0, 0.0, 0.3, 2.5}),
                         [](const auto& info) { return std::string(info.param.name); });

// Fewer than 1 % of the road points survive ground removal on flat ground.
TEST(GeometricGround, FlatRoadRemoved) {
  test::SyntheticScene scene;
  scene.boxes.push_back(test::van(15.0, 3.0, 0.0));
  const LidarFrame f = test::cast_vlp16(scene);
  GeometricConfig c = single_frame_config();
  OccupancyGrid grid = make_occupancy_grid(c.grid);
  const auto fe = run_geometric_front_end(f, c, grid);
  std::size_t road = 0, survived = 0;
  for (const auto& p : f.points)
    road += (p.actor_id == 0 && std::abs(p.x) < 50 && std::abs(p.y) < 50) ? 1 : 0;
  for (auto i : fe.above_ground_points) survived += f.points[i].actor_id == 0 ? 1 : 0;
  ASSERT_GT(road, 10000u);
  EXPECT_LT(survived, road / 100);
  EXPECT_EQ(survived, 0u);  // exact plane, exact returns
  ASSERT_EQ(fe.ground_planes.size(), 4u);
  for (const auto& pl : fe.ground_planes) {
    EXPECT_TRUE(pl.fitted);
    EXPECT_NEAR(pl.offset, 1.8, 0.02);
    EXPECT_NEAR(pl.normal.z(), 1.0, 1e-3);
  }
}

// A banked (4 deg roll) and pitched (2 deg) road is removed too: the seeds from the LPR are a
// strip of the tilted plane and the iterations extend the fit over the whole segment.
TEST(GeometricGround, TiltedRoadRemoved) {
  test::SyntheticScene scene;
  scene.ground_normal = test::tilted_normal(4.0, 2.0);
  const LidarFrame f = test::cast_vlp16(scene);
  GeometricConfig c = single_frame_config();
  OccupancyGrid grid = make_occupancy_grid(c.grid);
  const auto fe = run_geometric_front_end(f, c, grid);
  EXPECT_LT(fe.above_ground_points.size(), 20u);  // stated bound: fewer than 20 points
  EXPECT_TRUE(fe.clusters.empty());
  for (const auto& pl : fe.ground_planes)
    EXPECT_NEAR(pl.normal.dot(scene.ground_normal), 1.0, 1e-4);
}

// Two vans side by side with a 1 m gap at 10 m stay two obstacles.
TEST(GeometricClusters, SideBySideVansNotMerged) {
  for (double gap_centre : {0.0, 0.07, 0.15, 0.22}) {  // several alignments with the grid
    test::SyntheticScene scene;
    scene.boxes.push_back(test::van(12.5, gap_centre + 1.5, 0.0, 1));
    scene.boxes.push_back(test::van(12.5, gap_centre - 1.5, 0.0, 2));
    const LidarFrame f = test::cast_vlp16(scene);
    const auto r = detect_once(f, single_frame_config());
    ASSERT_EQ(r.obstacles.size(), 2u) << "gap centre " << gap_centre;
    for (const auto& o : r.obstacles) {
      const std::uint32_t actor = f.points[o.point_indices.front()].actor_id;
      for (auto i : o.point_indices) EXPECT_EQ(f.points[i].actor_id, actor);
    }
  }
}

TEST(GeometricDegenerate, EmptyCloudGivesNothing) {
  LidarFrame f;
  for (bool tracking : {false, true}) {
    GeometricConfig c;
    c.tracking = tracking;
    const auto r = detect_once(f, c);
    EXPECT_TRUE(r.obstacles.empty());
    EXPECT_GE(r.timings.size(), 5u);
  }
}

// A resumed run replays a detector that carries state (detection_stage.cpp): the geometric
// detectors do exactly when they track.
TEST(GeometricDetector, CarriesStateOnlyWhenTracking) {
  for (const char* name : {"geometric", "geometric_lshape"}) {
    EXPECT_TRUE(detector_registry().create(name, {})->carries_state()) << name;
    EXPECT_FALSE(detector_registry().create(name, {{"tracking", "false"}})->carries_state())
        << name;
  }
}

TEST(GeometricDegenerate, GroundOnlyGivesNothing) {
  test::SyntheticScene scene;
  const LidarFrame f = test::cast_vlp16(scene);
  EXPECT_TRUE(detect_once(f, single_frame_config()).obstacles.empty());
}

TEST(GeometricDegenerate, NoGroundReturnsDoesNotCrash) {
  test::SyntheticScene scene;
  scene.has_ground = false;
  scene.boxes.push_back(test::van(10.0, 0.0, 0.0));
  const LidarFrame f = test::cast_vlp16(scene);
  // The van's lowest ring is the only plane candidate; whatever is reported, it must be
  // the van's returns.
  const auto r = detect_once(f, single_frame_config());
  for (const auto& o : r.obstacles)
    for (auto i : o.point_indices) EXPECT_EQ(f.points[i].actor_id, 1u);
}

TEST(GeometricTimings, EveryStageReported) {
  test::SyntheticScene scene;
  scene.boxes.push_back(test::van(10.0, 0.0, 0.0));
  GeometricDetector det(GeometricConfig{});
  const auto r = det.detect(test::cast_vlp16(scene));
  std::vector<std::string> stages;
  for (const auto& t : r.timings) {
    stages.push_back(t.stage);
    EXPECT_GE(t.ms, 0.0);
  }
  EXPECT_EQ(stages,
            (std::vector<std::string>{"ground", "grid", "morphology", "components", "tracking"}));
  EXPECT_TRUE(r.obstacles.empty());  // tracking on: not confirmed after one frame
}

TEST(GeometricDeterminism, SameFrameSameResult) {
  test::SyntheticScene scene;
  scene.boxes.push_back(test::van(20.0, -4.0, 0.3));
  scene.boxes.push_back(test::van(-8.0, 6.0, 1.2, 2));
  const LidarFrame f = test::cast_vlp16(scene);
  const auto a = detect_once(f, single_frame_config());
  const auto b = detect_once(f, single_frame_config());
  ASSERT_EQ(a.obstacles.size(), 2u);
  ASSERT_EQ(a.obstacles.size(), b.obstacles.size());
  for (std::size_t i = 0; i < a.obstacles.size(); ++i) {
    EXPECT_EQ(a.obstacles[i].centre, b.obstacles[i].centre);
    EXPECT_EQ(a.obstacles[i].point_indices, b.obstacles[i].point_indices);
  }
}

TEST(GeometricRegistry, BothVariantsRegistered) {
  auto& reg = detector_registry();
  ASSERT_TRUE(reg.has("geometric"));
  ASSERT_TRUE(reg.has("geometric_lshape"));
  EXPECT_EQ(reg.create("geometric", {})->name(), "geometric");
  EXPECT_EQ(reg.create("geometric_lshape", {})->name(), "geometric_lshape");
}

TEST(GeometricParams, ParsesKnownKeys) {
  const GeometricConfig c = parse_geometric_params(
      {{"cell_size_m", "0.25"}, {"tracking", "false"}, {"ground_segments", "6"}, {"seed", "42"}},
      false);
  EXPECT_DOUBLE_EQ(c.grid.cell_size_m, 0.25);
  EXPECT_FALSE(c.tracking);
  EXPECT_EQ(c.ground.segments, 6);
  EXPECT_EQ(c.ground.seed, 42u);
  const GeometricConfig l = parse_geometric_params({{"lshape_criterion", "closeness"}}, true);
  EXPECT_EQ(l.lshape.criterion, LShapeCriterion::kCloseness);
  EXPECT_TRUE(l.tracker.carry_box_size);
  EXPECT_TRUE(l.use_lshape);
}

TEST(GeometricParams, RejectsBadInput) {
  const auto expect_bad = [](const DetectorParams& p, bool lshape, const std::string& key) {
    try {
      parse_geometric_params(p, lshape);
      ADD_FAILURE() << "accepted " << p.begin()->first << "=" << p.begin()->second;
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()).rfind(key + ":", 0), 0u) << e.what();
    }
  };
  expect_bad({{"no_such_key", "1"}}, false, "no_such_key");
  expect_bad({{"cell_size_m", "abc"}}, false, "cell_size_m");
  expect_bad({{"cell_size_m", "-1"}}, false, "cell_size_m");
  expect_bad({{"ground_segments", "2.5"}}, false, "ground_segments");
  expect_bad({{"tracking", "maybe"}}, false, "tracking");
  expect_bad({{"seed", "-3"}}, false, "seed");
  expect_bad({{"lshape_criterion", "variance"}}, false, "lshape_criterion");  // lshape only
  expect_bad({{"lshape_criterion", "area"}}, true, "lshape_criterion");
  EXPECT_THROW(make_geometric_detector({{"bogus", "1"}}), std::invalid_argument);
}

TEST(GeometricParams, KeysListed) {
  const auto keys = geometric_param_keys(false);
  const auto lkeys = geometric_param_keys(true);
  EXPECT_GT(keys.size(), 25u);
  EXPECT_GT(lkeys.size(), keys.size());
  for (const auto& k : lkeys) {
    try {
      parse_geometric_params({{k, "3"}}, true);
    } catch (const std::invalid_argument& e) {  // a bad value, never an unknown key
      EXPECT_EQ(std::string(e.what()).find("unknown parameter"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace lb
