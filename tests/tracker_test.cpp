// Tracker: constant-velocity Kalman filter, association, track life cycle; and the geometric
// detector keeping one track id through an overtake on analytic VLP-16 frames.
#include <gtest/gtest.h>

#include <cmath>
#include <lb/core/pose.hpp>
#include <lb/detectors/geometric.hpp>
#include <lb/detectors/tracker.hpp>
#include <map>
#include <random>

#include <lb/testing/synthetic_scene.hpp>

namespace lb {
namespace {

TrackMeasurement at(double x, double y) {
  TrackMeasurement m;
  m.centre_xy = {x, y};
  m.length_m = 4.0;
  m.width_m = 2.0;
  return m;
}

// A target at constant velocity (10, 5) m/s measured at 10 Hz with 0.1 m noise (seeded): the
// filter's velocity converges to within 0.3 m/s and the id never changes.
TEST(Tracker, ConstantVelocityEstimate) {
  Tracker tracker;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.1);
  int id = -1;
  for (int k = 0; k < 40; ++k) {
    const double t = 0.1 * k;
    const auto& tracks =
        tracker.update({at(2.0 + 10.0 * t + noise(rng), -3.0 + 5.0 * t + noise(rng))}, t);
    ASSERT_EQ(tracks.size(), 1u);
    if (k == 0) id = tracks[0].id;
    EXPECT_EQ(tracks[0].id, id);
    EXPECT_EQ(tracks[0].confirmed, k >= 2);  // confirm_hits = 3
  }
  const TrackedObject& tr = tracker.tracks()[0];
  EXPECT_NEAR(tr.velocity().x(), 10.0, 0.3);
  EXPECT_NEAR(tr.velocity().y(), 5.0, 0.3);
  EXPECT_NEAR(tr.position().x(), 2.0 + 10.0 * 3.9, 0.2);
  EXPECT_NEAR(tr.position().y(), -3.0 + 5.0 * 3.9, 0.2);
}

TEST(Tracker, NoiseFreeVelocityIsExact) {
  Tracker tracker;
  for (int k = 0; k < 60; ++k) tracker.update({at(-4.0 * 0.1 * k, 1.0)}, 0.1 * k);
  EXPECT_NEAR(tracker.tracks()[0].velocity().x(), -4.0, 1e-3);
  EXPECT_NEAR(tracker.tracks()[0].velocity().y(), 0.0, 1e-6);
}

TEST(Tracker, TwoTargetsKeepDistinctIds) {
  Tracker tracker;
  std::map<int, double> lane_of_id;
  for (int k = 0; k < 30; ++k) {
    const double t = 0.1 * k;
    // Listed in alternating order so ids cannot follow the measurement index.
    std::vector<TrackMeasurement> m = {at(20.0 * t, 0.0), at(5.0 + 15.0 * t, 3.5)};
    if (k % 2) std::swap(m[0], m[1]);
    for (const auto& tr : tracker.update(m, t)) {
      const double lane = tr.position().y();
      if (lane_of_id.count(tr.id)) {
        EXPECT_NEAR(lane_of_id[tr.id], lane, 0.5);
      }
      lane_of_id[tr.id] = lane;
    }
  }
  EXPECT_EQ(lane_of_id.size(), 2u);
}

TEST(Tracker, LifeCycle) {
  TrackerConfig cfg;
  cfg.confirm_hits = 3;
  cfg.max_misses = 2;
  Tracker tracker(cfg);
  tracker.update({at(0, 0)}, 0.0);
  EXPECT_EQ(tracker.tracks().size(), 1u);
  tracker.update({}, 0.1);  // tentative: deleted on its first miss
  EXPECT_TRUE(tracker.tracks().empty());
  for (int k = 2; k < 5; ++k) tracker.update({at(0, 0)}, 0.1 * k);
  ASSERT_EQ(tracker.tracks().size(), 1u);
  EXPECT_TRUE(tracker.tracks()[0].confirmed);
  const int id = tracker.tracks()[0].id;
  EXPECT_EQ(id, 2);  // ids are never reused
  tracker.update({}, 0.5);
  tracker.update({}, 0.6);
  ASSERT_EQ(tracker.tracks().size(), 1u);  // coasting through two misses
  EXPECT_EQ(tracker.tracks()[0].measurement, -1);
  tracker.update({at(0, 0)}, 0.7);
  ASSERT_EQ(tracker.tracks().size(), 1u);
  EXPECT_EQ(tracker.tracks()[0].id, id);
  for (int k = 8; k < 11; ++k) tracker.update({}, 0.1 * k);
  EXPECT_TRUE(tracker.tracks().empty());  // third consecutive miss
  tracker.update({at(50, 50)}, 1.1);
  tracker.reset();
  EXPECT_TRUE(tracker.tracks().empty());
}

TEST(Tracker, EmptyInputAndGate) {
  Tracker tracker;
  EXPECT_TRUE(tracker.update({}, 0.0).empty());
  tracker.update({at(0, 0)}, 0.1);
  tracker.update({at(10, 0)}, 0.2);  // beyond the 3 m gate: a second track, first dies
  ASSERT_EQ(tracker.tracks().size(), 1u);
  EXPECT_EQ(tracker.tracks()[0].id, 2);
}

// The ego drives at 20 m/s along world x; the van at 30 m/s in the lane to the left passes
// from 25 m behind to 25 m ahead. The geometric detector (tracking on) reports it under one
// id in (all but at most one of) the frames once confirmed, with its speed over ground in the
// sensor axes.
TEST(TrackerOvertake, OneIdThroughTheOvertake) {
  GeometricDetector det(GeometricConfig{});
  std::map<int, int> frames_of_id;
  int frames_reported = 0, frames = 0;
  double speed_sum = 0.0;
  for (int k = 0; k < 50; ++k) {
    const double t = 0.1 * (k + 1);
    const double ego_x = 20.0 * t, van_rel_x = -25.0 + 10.0 * t;
    test::SyntheticScene scene;
    scene.boxes.push_back(test::van(van_rel_x, 3.5, 0.0));
    const Pose T_world_sensor = planar_pose(ego_x, 100.0, 1.8, 0.0);
    const auto r = det.detect(test::cast_vlp16(scene, k, t, T_world_sensor));
    if (k < 2) {
      EXPECT_TRUE(r.obstacles.empty());  // not yet confirmed
      continue;
    }
    ++frames;
    for (const auto& o : r.obstacles) {
      if ((o.centre.head<2>() - Eigen::Vector2d(van_rel_x, 3.5)).norm() > 3.5) continue;
      ++frames_of_id[o.id];
      ++frames_reported;
      // The grid rectangle covers the visible faces only: its centre slides from the van's
      // front to its rear as it passes (5 m in 5 s), which biases the speed by up to ~1 m/s
      // on average and ~3 m/s while the visible length changes.
      EXPECT_NEAR(o.velocity_mps.x(), 30.0, 4.0) << "frame " << k;
      EXPECT_NEAR(o.velocity_mps.y(), 0.0, 2.0) << "frame " << k;
      speed_sum += o.velocity_mps.x();
    }
  }
  EXPECT_EQ(frames_of_id.size(), 1u);
  EXPECT_GE(frames_reported, frames - 1);  // the far, front-only view may lose one frame
  EXPECT_NEAR(speed_sum / frames_reported, 30.0, 1.5);
}

}  // namespace
}  // namespace lb
