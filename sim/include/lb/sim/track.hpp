#pragma once
// The track model: a closed centreline (from a project-owned description file under
// sim/tracks/), sampled by arc length s, with lanes, verges and named sections.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace lb {

struct TrackSection {
  std::string name;
  double s_from_m = 0.0;
  double s_to_m = 0.0;
};

// Georeference: local x east, y north, origin at a UTM grid point.
struct GeoOrigin {
  int utm_zone = 32;
  bool northern = true;
  double easting_m = 0.0;
  double northing_m = 0.0;
};

// What a track file says (filled and validated by the YAML loader in scenarios/).
struct TrackDescription {
  std::string name;
  std::vector<Eigen::Vector2d> polyline;  // control points of the closed centreline [m], local
  int lane_count = 2;
  double lane_width_m = 4.0;
  double verge_left_m = 2.0;    // grass beyond the road edge, left in the driving direction
  double verge_right_m = 2.0;
  double runoff_left_m = 6.0;   // gravel / asphalt run-off beyond the verge at corners
  double runoff_right_m = 6.0;
  double barrier_offset_m = 3.0;  // barrier distance beyond road edge + verge on straights
  std::vector<TrackSection> sections;
  GeoOrigin origin;
};

// A point on the centreline.
struct TrackSample {
  double s_m = 0.0;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();  // [m], local world frame
  double heading_rad = 0.0;                            // direction of travel, from +x, CCW
  double curvature_1pm = 0.0;                          // signed, + = turning left
};

// Where a world point lies relative to the centreline.
struct TrackProjection {
  double s_m = 0.0;
  double lateral_m = 0.0;  // + = left of the centreline in the driving direction
};

class Track {
 public:
  explicit Track(TrackDescription desc);

  const TrackDescription& description() const { return desc_; }
  double length_m() const { return length_m_; }
  double road_width_m() const { return desc_.lane_count * desc_.lane_width_m; }
  // Lateral offset [m] of a lane's centre; lane 0 is the rightmost.
  double lane_offset_m(int lane) const;

  // Centreline sample at arc length s (wrapped into [0, length)).
  TrackSample at(double s_m) const;
  // A world point at arc length s and lateral offset (left positive).
  Eigen::Vector2d point(double s_m, double lateral_m) const;
  // Nearest centreline point to a world position.
  TrackProjection project(const Eigen::Vector2d& p) const;
  // Samples every ds_m (the last one before the end; the loop closes on the first).
  std::vector<TrackSample> sample(double ds_m) const;

  // Section containing s, or nullptr; lookup by name (nullptr when absent).
  const TrackSection* section_at(double s_m) const;
  const TrackSection* find_section(const std::string& name) const;
  // +1 when the loop runs counter-clockwise, -1 clockwise (sign of the enclosed area).
  int orientation() const;

 private:
  TrackDescription desc_;
  double length_m_ = 0.0;
  // Implementation detail: a periodic spline through the control points, tabulated.
  std::vector<TrackSample> table_;
  double table_ds_m_ = 0.5;
};

double wrap_s(double s_m, double length_m);

}  // namespace lb
