// DetectorParams (flat string map) -> GeometricConfig.
#include <cmath>
#include <lb/core/limits.hpp>
#include <lb/detectors/detector_params.hpp>
#include <lb/detectors/geometric.hpp>
#include <lb/detectors/roi_filter.hpp>
#include <stdexcept>

namespace lb {
namespace {

// The parameters of geometric (and, with lshape, geometric_lshape), each into its config field
// (whose value before parsing is the default).
std::vector<ParamSpec> specs(GeometricConfig& c, bool lshape, std::string& roi) {
  auto& g = c.ground;
  auto& r = c.grid;
  auto& t = c.tracker;
  std::vector<ParamSpec> s = {
      {"ground_segments", &g.segments, 1, 1000},
      {"ground_lpr_count", &g.lpr_count, 1, 1e6},
      {"ground_seed_threshold_m", &g.seed_threshold_m, 0, 100},
      {"ground_distance_threshold_m", &g.distance_threshold_m, 1e-4, 100},
      {"ground_iterations", &g.iterations, 1, 100},
      {"ground_ransac_max_iterations", &g.ransac_max_iterations, 1, 1e6},
      {"ground_ransac_probability", &g.ransac_probability, 1e-6, 1},
      {"ground_max_tilt_deg", &g.max_tilt_deg, 0, 90},
      {"ground_min_segment_points", &g.min_segment_points, 3, 1e9},
      {"ground_max_step_m", &g.max_step_m, 0, 100},
      {"seed", &g.seed},
      {"cell_size_m", &r.cell_size_m, 0.01, 100},
      {"grid_range_m", &r.range_m, 1, 1000},
      {"min_height_m", &r.min_height_m, 0, 100},
      {"max_height_m", &r.max_height_m, 0, 1000},
      {"cell_points_at_ref", &r.cell_points_at_ref, 0, 65535},
      {"cell_ref_range_m", &r.cell_ref_range_m, 0.01, 1000},
      {"cell_density_exponent", &r.cell_density_exponent, 0, 10},
      {"cell_min_points", &r.cell_min_points, 1, 65535},
      {"opening_size_cells", &r.opening_size_cells, 0, 50},
      {"closing_size_cells", &r.closing_size_cells, 0, 50},
      {"cluster_min_points", &r.cluster_min_points, 0, 1e9},
      {"cluster_min_cells", &r.cluster_min_cells, 0, 1e9},
      {"tracking", &c.tracking},
      {"output_unconfirmed", &c.output_unconfirmed},
      {"track_gate_m", &t.gate_m, 0, 1000},
      {"track_accel_std_mps2", &t.accel_std_mps2, 0, 1000},
      {"track_measurement_std_m", &t.measurement_std_m, 1e-4, 100},
      {"track_initial_velocity_std_mps", &t.initial_velocity_std_mps, 1e-4, 1000},
      {"track_confirm_hits", &t.confirm_hits, 1, 1000},
      {"track_max_misses", &t.max_misses, 0, 1000},
      {"roi", &roi},  // a word (roi_filter.hpp), parsed after the table
  };
  if (lshape) {
    s.push_back({"carry_box_size", &t.carry_box_size});
    s.push_back({"track_heading_min_speed_mps", &t.heading_min_speed_mps, 0, 1000});
    s.push_back({"lshape_angle_step_deg", &c.lshape.angle_step_deg, 0.01, 45});
    s.push_back({"lshape_refine_step_deg", &c.lshape.refine_step_deg, 0, 45});
    s.push_back(param_choice(
        "lshape_criterion", &c.lshape.criterion,
        {{"variance", LShapeCriterion::kVariance}, {"closeness", LShapeCriterion::kCloseness}}));
    s.push_back({"lshape_coarse_max_points", &c.lshape.coarse_max_points, 2, 1e9});
    s.push_back({"lshape_closeness_d0_m", &c.lshape.closeness_min_distance_m, 1e-6, 10});
  }
  return s;
}

// The occupancy grid's per-cell arrays (counts, threshold, occupied, labels: 9 bytes) and the
// morphology's scratch copies: 16 bytes a cell, bounded by one buffer's budget. Each of
// cell_size_m and grid_range_m is in range alone; 0.01 m over 300 m asked for 3.6e9 cells.
constexpr double kGridBytesPerCell = 16.0;

void check_grid_size(const GridConfig& g) {
  const double side = 2.0 * std::ceil(g.range_m / g.cell_size_m - 0.5) + 1.0;
  const double bytes = side * side * kGridBytesPerCell;
  if (bytes > double(kBufferBudgetBytes))
    throw std::invalid_argument(
        "cell_size_m: " + std::to_string(g.cell_size_m) + " m over grid_range_m " +
        std::to_string(g.range_m) + " m is " + std::to_string(static_cast<long long>(side)) +
        " x " + std::to_string(static_cast<long long>(side)) + " cells, over the " +
        std::to_string(kBufferBudgetBytes >> 20) + " MiB budget of one buffer (at most " +
        std::to_string(static_cast<long long>(std::sqrt(kBufferBudgetBytes / kGridBytesPerCell))) +
        " cells a side)");
}

}  // namespace

GeometricConfig parse_geometric_params(const DetectorParams& params, bool lshape) {
  GeometricConfig config;
  config.use_lshape = lshape;
  config.tracker.carry_box_size = lshape;
  std::string roi;
  apply_params(specs(config, lshape, roi), params);
  if (params.count("roi")) config.roi_track = parse_roi_param(roi);
  if (config.grid.max_height_m <= config.grid.min_height_m)
    throw std::invalid_argument("max_height_m: must exceed min_height_m");
  check_grid_size(config.grid);
  return config;
}

std::vector<std::string> geometric_param_keys(bool lshape) {
  GeometricConfig scratch;
  std::string roi;
  return param_keys(specs(scratch, lshape, roi));
}

int confirmation_sweeps(const std::string& name, const DetectorParams& params) {
  if (name != "geometric" && name != "geometric_lshape") return 0;
  const GeometricConfig g = parse_geometric_params(params, name == "geometric_lshape");
  if (!g.tracking) return 0;
  return g.output_unconfirmed ? 1 : g.tracker.confirm_hits;
}

}  // namespace lb
