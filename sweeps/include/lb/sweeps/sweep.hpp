#pragma once
// Parameter sweeps (docs/sweeps.md): every point of a study run as its own `run` process
// (libsumo allows one simulation per process) into DIR/points/NNNN/, resumable, shardable
// (Slurm job arrays, Kubernetes Indexed Jobs), then one table DIR/sweep.csv and a report.
#include <cstddef>
#include <filesystem>
#include <lb/sweeps/study.hpp>
#include <optional>
#include <string>
#include <vector>

namespace lb {

struct SweepShard {
  std::size_t k = 0;  // this shard runs the points with I % n == k
  std::size_t n = 1;  // shards in all
};

struct SweepOptions {
  std::filesystem::path out_dir;       // DIR: sweep.json, points/NNNN/, sweep.csv, report.html
  int jobs = 2;                        // [processes] points run at a time
  std::optional<std::size_t> point;    // run only this point (no combined table)
  std::optional<SweepShard> shard;     // run only this shard's points (no combined table)
  std::string exe = "/proc/self/exe";  // run as `EXE run SCENARIO --out FOLDER`
  double timeout_s = 0.0;              // [s] per point, killed after it; 0 = no limit
  bool progress = true;  // per-point lines on stdout, a progress line on stderr (docs/sweeps.md)
};

struct SweepPointResult {
  std::size_t index = 0;
  bool skipped = false;     // already complete (resume)
  bool ok = false;          // complete now
  int exit_code = 0;        // of the run process; 128+N when killed by signal N
  double wall_s = 0.0;      // [s] of this attempt
  double cpu_s = 0.0;       // [s] user + system CPU of the run process
  double max_rss_mb = 0.0;  // [MiB] its peak resident memory
  std::string failure;      // why it failed, "" when ok
};

struct SweepReport {
  std::vector<SweepPointResult> points;  // the selected points, in index order
  bool table_written = false;            // sweep.csv and report.html (a full, all-ok run)
  std::size_t failed = 0;
};

// "K/N" -> shard; ConfigError (field "--shard") unless 0 <= K < N.
SweepShard parse_sweep_shard(const std::string& text);

// The indices a run selects, in order (all, one point, or a shard's).
std::vector<std::size_t> sweep_selected_points(std::size_t count, const SweepOptions& opt);

// Writes DIR/sweep.json (ConfigError when DIR holds another study), runs the selected points
// that are not complete, and after a full run with every point complete, the table and report.
SweepReport run_sweep(const Study& study, const SweepOptions& opt);

// "points/NNNN" for point I.
std::string sweep_point_folder(std::size_t index);

// True when DIR/points/NNNN holds a finished run (results.json, run.json "complete").
bool sweep_point_complete(const std::filesystem::path& dir, std::size_t index);

// What the complete points cost (their cost.json), summed.
struct SweepCosts {
  std::size_t points = 0;     // points with a cost.json
  double wall_s = 0.0;        // [s] sum of the points' wall times
  double cpu_s = 0.0;         // [s] sum of their CPU times
  double max_rss_mb = 0.0;    // [MiB] the largest peak memory of one point
  std::filesystem::path csv;  // DIR/costs.csv
};

struct SweepMerge {
  std::vector<std::size_t> missing;  // points without a complete folder
  std::size_t rows = 0;              // rows of sweep.csv
  std::filesystem::path csv, report;
  SweepCosts costs;  // costs.csv
};

// sweep.csv from the point folders alone (the same bytes however the points were run): one row
// per point and detector; ConfigError when DIR has no sweep.json.
std::string sweep_csv(const std::filesystem::path& dir,
                      std::vector<std::size_t>* missing = nullptr);

// Writes DIR/sweep.csv, DIR/costs.csv and DIR/report.html (gnuplot PNGs in DIR/plots/).
// RuntimeError naming the missing points unless allow_partial.
SweepMerge merge_sweep(const std::filesystem::path& dir, bool allow_partial = false);

// A point of the grid without a complete folder, and why (from what its folder holds).
struct SweepMissingPoint {
  std::size_t index = 0;
  std::string reason;  // "failed: exit code 1; ...", "incomplete: ...", "never ran (...)"
};

// Every point of DIR's grid (sweep.json) that is not complete, in index order, with the reason:
// points/NNNN.tmp (interrupted, cancelled or still running: its run.json status),
// points/NNNN.failed (its failure.txt) or no folder at all (never started).
std::vector<SweepMissingPoint> sweep_missing_points(const std::filesystem::path& dir);

// Indices as ranges in Slurm's --array syntax: {0, 1, 2, 5, 7, 8} -> "0-2,5,7-8"; "" when none.
std::string index_ranges(const std::vector<std::size_t>& indices);

// DIR/costs.csv (index, host, wall_s, cpu_s, max_rss_mb; complete points only) and the sums.
SweepCosts write_sweep_costs(const std::filesystem::path& dir);

// One line: mean wall and CPU per point, peak memory, core-hours, projected for 1,000 points.
std::string sweep_costs_summary(const SweepCosts& c);

}  // namespace lb
