#pragma once
// The geometric detector (the paper's Sec. IV): ground plane fitting, a 0.3 m occupancy grid
// on the ground plane, opening and closing, connected components (SAUF), one axis-aligned box
// per component; tracked across frames. geometric_lshape (beyond the paper) fits an oriented
// box per cluster by L-shape fitting and carries the box size on the track.
#include <cstdint>
#include <lb/core/types.hpp>
#include <lb/detectors/detector.hpp>
#include <lb/detectors/grid_ops.hpp>
#include <lb/detectors/ground.hpp>
#include <lb/detectors/lshape.hpp>
#include <lb/detectors/occupancy.hpp>
#include <lb/detectors/tracker.hpp>
#include <memory>
#include <string>
#include <vector>

namespace lb {

struct GeometricConfig {
  GroundConfig ground;
  GridConfig grid;
  TrackerConfig tracker;
  LShapeConfig lshape;
  bool tracking = true;             // track across frames; obstacles carry track ids
  bool output_unconfirmed = false;  // also output tentative tracks (tracking on)
  bool use_lshape = false;          // geometric_lshape: oriented boxes by L-shape fitting
  bool roi_track = false;  // `roi: track`: drop points outside the frame's drivable area before
                           // the grid (beyond the paper; off in its configuration)
};

// One connected component of the occupancy grid.
struct GeometricCluster {
  Eigen::Vector2d centre_xy = Eigen::Vector2d::Zero();  // [m] centre of the grid rectangle
  double length_m = 0.0;                                // [m] rectangle extent along x
  double width_m = 0.0;                                 // [m] rectangle extent along y
  double height_m = 0.0;                                // [m] highest point above ground
  double ground_z_m = 0.0;                              // [m] ground plane z under the centre
  int cells = 0;                                        // [cells] component area
  std::vector<std::uint32_t> point_indices;             // into LidarFrame::points
  std::vector<Eigen::Vector2f> points_xy;               // [m] on the ground plane
};

struct GeometricFrontEnd {
  std::vector<GeometricCluster> clusters;
  std::vector<GroundPlane> ground_planes;          // per segment along x
  std::vector<std::uint32_t> above_ground_points;  // frame indices counted into the grid
  std::size_t points_in_range = 0;                 // [points] inside the grid's square
  std::size_t ground_points = 0;                   // [points] removed as ground
  std::vector<StageTiming> timings;                // ground, grid, morphology, components
};

// The buffers the front end reuses frame after frame (the detector holds one), so that a frame
// allocates little once they have grown (issue 20).
struct GeometricWorkspace {
  OccupancyGrid grid;
  GridScratch grid_scratch;
  std::vector<Eigen::Vector3f> points;     // [m] the frame's points in the grid's square
  std::vector<std::uint32_t> point_index;  // their frame indices
  GroundSegmentation ground;               // of `points`
  GroundScratch ground_scratch;
  std::vector<Eigen::Vector2f> xy;         // [m] above-ground points on their ground plane
  std::vector<float> height;               // [m] their height above it
  std::vector<std::uint32_t> frame_index;  // their frame indices
  std::vector<int> cell_of_point;          // their grid cells (-1 outside)
};

// The single-frame front end shared by both variants (stateless but for the buffers).
GeometricFrontEnd run_geometric_front_end(const LidarFrame& frame, const GeometricConfig& config,
                                          GeometricWorkspace& workspace);
// The same with a workspace of its own around `grid`.
GeometricFrontEnd run_geometric_front_end(const LidarFrame& frame, const GeometricConfig& config,
                                          OccupancyGrid& grid);

class GeometricDetector : public Detector {
 public:
  explicit GeometricDetector(const GeometricConfig& config);
  DetectionResult detect(const LidarFrame& frame) override;
  void reset() override;
  std::string name() const override;
  bool carries_state() const override { return config_.tracking; }
  const GeometricConfig& config() const { return config_; }

 private:
  GeometricConfig config_;
  GeometricWorkspace workspace_;
  Tracker tracker_;
};

// Config from the flat parameter map; throws std::invalid_argument("key: why") for an unknown
// key or a bad value. lshape selects the geometric_lshape defaults (carry_box_size on).
GeometricConfig parse_geometric_params(const DetectorParams& params, bool lshape);

// Every key parse_geometric_params accepts.
std::vector<std::string> geometric_param_keys(bool lshape);

std::unique_ptr<Detector> make_geometric_detector(const DetectorParams& params);
std::unique_ptr<Detector> make_geometric_lshape_detector(const DetectorParams& params);

}  // namespace lb
