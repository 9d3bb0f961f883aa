#pragma once
// One of the paper's findings set beside the run (docs/paper.md, docs/evaluation.md "The
// paper's findings"): plain data, held by RunMetrics and written to results.json.
#include <optional>
#include <string>
#include <vector>

namespace lb::eval {

// A named quantity of a finding, e.g. {"mean_m", -2.09}.
struct FindingValue {
  std::string key;              // the quantity, with its unit as a suffix (_m, _cells)
  std::optional<double> value;  // null: the run has no data for it
};

struct PaperFinding {
  std::string finding;                     // what the paper found, in one phrase
  std::string detector;                    // the detector scored ("" for a run-level finding)
  std::string source;                      // the paper's section (and table) that states it
  std::vector<FindingValue> paper, bench;  // the paper's figures; the run's, same keys
  bool reproduced = false;                 // by the finding's stated rule (docs/evaluation.md)
  std::string reason;                      // one line, from the run's own figures
};

}  // namespace lb::eval
