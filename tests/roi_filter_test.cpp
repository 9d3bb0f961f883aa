// The detectors' `roi: track` filter (roi_filter.hpp); the drivable area it gets from the track
// model is tested in track_test.cpp (TrackRoi). lb::Track names both a tracker's track and the
// track model, so the two headers do not meet in one file.
#include <gtest/gtest.h>

#include <cmath>
#include <lb/core/error.hpp>
#include <lb/detectors/fcnn_detector.hpp>
#include <lb/detectors/geometric.hpp>
#include <lb/detectors/roi_filter.hpp>
#include <stdexcept>

#include <lb/testing/synthetic_scene.hpp>

namespace lb {
namespace {

TEST(RoiBitmap, SquareCoversExactlyItsCells) {
  // A 2 m x 1 m rectangle [1, 3] x [-0.5, 0.5] on 0.25 m cells: 8 x 4 cell centres inside.
  const RoiBitmap roi({{1, -0.5}, {3, -0.5}, {3, 0.5}, {1, 0.5}}, 10.0, 0.25);
  EXPECT_EQ(roi.inside_cells(), 32u);
  EXPECT_TRUE(roi.contains(2.0, 0.0));
  EXPECT_TRUE(roi.contains(1.01, 0.49));
  EXPECT_FALSE(roi.contains(0.9, 0.0));
  EXPECT_FALSE(roi.contains(2.0, 0.6));
  EXPECT_FALSE(roi.contains(50.0, 0.0));  // outside the bitmap
  // Orientation does not matter; a clockwise ring gives the same cells.
  const RoiBitmap cw({{1, 0.5}, {3, 0.5}, {3, -0.5}, {1, -0.5}}, 10.0, 0.25);
  EXPECT_EQ(cw.inside_cells(), 32u);
  EXPECT_EQ(RoiBitmap({}, 10.0, 0.25).inside_cells(), 0u);  // no polygon: nothing inside
}

TEST(RoiBitmap, ConcaveBandKeepsItsHole) {
  // A U shape: the notch between the arms is outside.
  const RoiBitmap u({{0, 0}, {6, 0}, {6, 6}, {4, 6}, {4, 2}, {2, 2}, {2, 6}, {0, 6}}, 10.0, 0.5);
  EXPECT_TRUE(u.contains(1.0, 5.0));
  EXPECT_TRUE(u.contains(5.0, 5.0));
  EXPECT_FALSE(u.contains(3.0, 4.0));
  EXPECT_TRUE(u.contains(3.0, 1.0));
}

TEST(RoiParam, Values) {
  EXPECT_TRUE(parse_roi_param("track"));
  EXPECT_FALSE(parse_roi_param("none"));
  EXPECT_THROW(parse_roi_param("map"), std::invalid_argument);
  EXPECT_TRUE(parse_geometric_params({{"roi", "track"}}, false).roi_track);
  EXPECT_FALSE(parse_geometric_params({}, true).roi_track);  // the paper's configuration
  EXPECT_TRUE(parse_fcnn_params({{"roi", "track"}}).roi_track);
  EXPECT_FALSE(parse_fcnn_params({}).roi_track);
  try {
    parse_fcnn_params({{"roi", "yes"}});
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "roi: 'yes' is not 'track' or 'none'");
  }
}

TEST(RoiFilter, GeometricDropsObjectsOutsideTheDrivableArea) {
  // A van on the road ahead and one 12 m to the left, off a 10 m wide road along x.
  test::SyntheticScene scene;
  scene.boxes.push_back(test::van(15.0, 0.0, 0.0, 1));
  scene.boxes.push_back(test::van(15.0, 12.0, 0.0, 2));
  LidarFrame f = test::cast_vlp16(scene);
  GeometricConfig c;
  c.tracking = false;
  EXPECT_EQ(GeometricDetector(c).detect(f).obstacles.size(), 2u);  // filter off
  c.roi_track = true;
  EXPECT_THROW(GeometricDetector(c).detect(f), RuntimeError);  // no map with the frame
  f.drivable_area = {{-60, -5}, {60, -5}, {60, 5}, {-60, 5}};
  const DetectionResult r = GeometricDetector(c).detect(f);
  ASSERT_EQ(r.obstacles.size(), 1u);
  EXPECT_EQ(f.points[r.obstacles[0].point_indices.front()].actor_id, 1u);
  bool timed = false;
  for (const StageTiming& t : r.timings) timed = timed || t.stage == "roi";
  EXPECT_TRUE(timed);
}

TEST(RoiFilter, PointsInDrivableArea) {
  LidarFrame f;
  f.points.resize(3);
  f.points[0].x = 1;
  f.points[1].x = 1;
  f.points[1].y = 8;
  f.points[2].x = -3;
  EXPECT_THROW(points_in_drivable_area(f, 20), RuntimeError);
  f.drivable_area = {{-5, -2}, {5, -2}, {5, 2}, {-5, 2}};
  EXPECT_EQ(points_in_drivable_area(f, 20), (std::vector<std::uint32_t>{0, 2}));
}

}  // namespace
}  // namespace lb
