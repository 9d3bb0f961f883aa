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
  double height_m = 0.0;  // WGS84 ellipsoidal height of local z = 0 [m]
};

// What a track file says (filled and validated by the YAML loader in scenarios/).
struct TrackDescription {
  std::string name;
  std::vector<Eigen::Vector2d> polyline;  // control points of the closed centreline [m], local
  int lane_count = 2;
  double lane_width_m = 4.0;
  double verge_left_m = 2.0;  // grass beyond the road edge, left in the driving direction
  double verge_right_m = 2.0;
  double runoff_left_m = 6.0;  // gravel / asphalt run-off beyond the verge at corners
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

// A C2 periodic cubic spline through the control points of a closed curve, parameterised by
// cumulative chord length t in [0, period) (the closing chord included), so that position,
// tangent and second derivative are continuous everywhere, across the closure included.
class PeriodicSpline2d {
 public:
  struct Eval {
    Eigen::Vector2d r = Eigen::Vector2d::Zero();   // position [m]
    Eigen::Vector2d d1 = Eigen::Vector2d::Zero();  // dr/dt [m/m]
    Eigen::Vector2d d2 = Eigen::Vector2d::Zero();  // d2r/dt2 [1/m]
  };
  PeriodicSpline2d() = default;
  // Needs at least 3 distinct consecutive points (throws std::invalid_argument otherwise).
  explicit PeriodicSpline2d(const std::vector<Eigen::Vector2d>& points);
  double period() const { return knots_t_.empty() ? 0.0 : knots_t_.back(); }
  size_t size() const { return points_.size(); }
  double knot_t(size_t i) const { return knots_t_[i]; }  // i in [0, size()]
  Eval eval(double t) const;                             // t wrapped into [0, period)

 private:
  std::vector<Eigen::Vector2d> points_;
  std::vector<Eigen::Vector2d> second_;  // d2r/dt2 at each knot
  std::vector<double> knots_t_;          // size()+1 cumulative chord lengths, [0] = 0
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
  // Implementation detail: a periodic spline through the control points, tabulated every
  // table_ds_m_ (= length / N, about 0.5 m) with the spline parameter of each entry, so at(s)
  // interpolates the parameter (cubic Hermite in s) and evaluates the spline exactly.
  PeriodicSpline2d spline_;
  std::vector<TrackSample> table_;
  std::vector<double> table_t_;     // spline parameter of table_[i]
  std::vector<double> table_dtds_;  // dt/ds at table_[i] (1 / speed of the parameter)
  double table_ds_m_ = 0.5;
  // Uniform grid over the table positions for project(): cell -> table indices (CSR).
  Eigen::Vector2d grid_lo_ = Eigen::Vector2d::Zero();
  double grid_cell_m_ = 5.0;
  int grid_nx_ = 0, grid_ny_ = 0;
  std::vector<int> grid_start_, grid_items_;

  TrackSample sample_at_t(double t, double s_m) const;
  void build_table();
  void build_grid();
  size_t nearest_table_index(const Eigen::Vector2d& p) const;
};

double wrap_s(double s_m, double length_m);

}  // namespace lb
