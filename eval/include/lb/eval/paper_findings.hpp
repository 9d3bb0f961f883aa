#pragma once
// The paper's findings (its Sec. III, V, VI and Table I) computed from a run's own metrics: one
// row per finding and detector, with the paper's figures as data, the run's figures, whether
// the finding is reproduced by a stated rule and the measured reason (docs/evaluation.md, "The
// paper's findings"; the reconstruction of the experiment: docs/paper.md).
#include <lb/eval/metrics.hpp>
#include <lb/eval/paper_finding.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace lb::eval {

// What a finding needs to know of a detector beyond its metrics (the runner fills it from the
// detector's configuration).
struct PaperDetectorInfo {
  std::string name;               // as in RunMetrics::detectors
  std::optional<int> grid_cells;  // FCNN: cells per side of the BEV input grid
  std::optional<int> channels;    // FCNN: feature channels of the input
  std::optional<double> range_m;  // FCNN: the grid covers [-range, range) [m]
};

struct PaperFindingsConfig {
  // The acceptance bounds of issue 19 for "no FCNN detections while following in line": the
  // in-line availability below blind_max, the other phases' at least seen_min [0..1].
  double blind_max_availability = 0.3;
  double seen_min_availability = 0.7;
  // The paper gives the antenna's place to a tenth of a metre (1.2 m, 1.3 m): RTK - exact x
  // agrees with it within half that digit [m].
  double lever_arm_tolerance_m = 0.05;
};

struct PaperFindingsInput {
  std::vector<PaperDetectorInfo> detectors;  // those without an entry have no grid facts
  PaperFindingsConfig config;
};

// Detectors are matched to the paper's two by name prefix: `geometric*` and `fcnn*` (so
// `fcnn_apollo` is scored beside `fcnn`). Offsets, sizes and spreads come from the RTK block
// (the paper's ground truth), availability from the exact one (was the van detected at all).
std::vector<PaperFinding> paper_findings(const RunMetrics& m, const PaperFindingsInput& in = {});

// [{"finding", "detector", "source", "paper": {KEY: V}, "bench": {KEY: V}, "reproduced",
//   "reason"}]; a value without data is null.
nlohmann::json to_json(const std::vector<PaperFinding>& findings);

}  // namespace lb::eval
