#pragma once
// A sweep folder's own files (docs/sweeps.md): DIR/sweep.json names the study's grid, so that
// `sweep merge DIR` needs nothing else; points/NNNN/point.json names one point's values.
#include <filesystem>
#include <lb/sweeps/study.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace lb {

inline constexpr const char* kSweepManifest = "sweep.json";
inline constexpr const char* kSweepPointJson = "point.json";
inline constexpr const char* kSweepCostJson = "cost.json";      // host, wall, CPU, memory
inline constexpr const char* kSweepFailureTxt = "failure.txt";  // why a .failed point failed
inline constexpr const char* kSweepLog = "sweep.log";           // the point's run output

struct SweepPointResult;
// FOLDER/cost.json of an ended point: {"host", "exit_code", "wall_s", "cpu_s", "max_rss_mb"}.
void write_point_cost(const std::filesystem::path& folder, const SweepPointResult& r);

// {"name", "study", "base", "axes": [{"path", "values"}], "overrides": [{"path", "value"}],
//  "metrics", "points"}.
nlohmann::json sweep_manifest(const Study& s);

// Writes DIR/sweep.json; ConfigError when DIR already holds a different grid (name, base,
// axes, overrides or point count; the metrics may change between runs).
void write_sweep_manifest(const std::filesystem::path& dir, const Study& s);

// The grid read back from DIR/sweep.json (axes, metrics, name); ConfigError when absent/bad.
struct SweepManifest {
  std::string name;
  std::vector<StudyAxis> axes;
  std::vector<std::string> metrics;
  std::size_t points = 0;
};
SweepManifest read_sweep_manifest(const std::filesystem::path& dir);

// {"index", "values": [...], "target": NAME} of point I.
nlohmann::json point_json(const Study& s, std::size_t index, const std::string& target);

// One row of sweep.csv: a point and one of its detectors.
struct SweepRow {
  std::size_t index = 0;
  std::vector<std::string> values;  // one per axis
  std::string detector;
  std::vector<std::optional<double>> metrics;  // one per manifest metric; none when absent
};

// The point folders' rows (complete points only, index order; `missing` gets the others).
std::vector<SweepRow> sweep_rows(const std::filesystem::path& dir, const SweepManifest& m,
                                 std::vector<std::size_t>& missing);

// DIR/report.html and DIR/plots/*.png (gnuplot; the report says so when it is missing).
std::filesystem::path write_sweep_report(const std::filesystem::path& dir, const SweepManifest& m,
                                         const std::vector<SweepRow>& rows);

}  // namespace lb
