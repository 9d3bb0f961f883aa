#pragma once
// `lidarbench bench`: Google Benchmark JSON (--benchmark_format=json) parsed into entries, the
// headline figures extracted by benchmark name (docs/performance.md), and the table printed.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace lb {

// One row of a Google Benchmark JSON "benchmarks" array.
struct BenchEntry {
  std::string name;                        // e.g. "BM_FcnnStages/1/672/min_time:2.000/real_time"
  std::string run_type = "iteration";      // "iteration" or "aggregate"
  std::int64_t iterations = 0;             // iterations measured
  double real_time_ms = 0.0;               // wall time per iteration [ms]
  double cpu_time_ms = 0.0;                // CPU time per iteration [ms]
  std::map<std::string, double> counters;  // user counters (every other numeric field)
  std::string label;                       // state.SetLabel
  std::string error_message;               // non-empty when the benchmark reported an error
};

// One suite's output: its entries and the machine it ran on.
struct BenchSuite {
  std::string source;        // where the JSON came from (a file or binary name), for messages
  int num_cpus = 0;          // context.num_cpus
  double mhz_per_cpu = 0.0;  // context.mhz_per_cpu [MHz]
  std::vector<BenchEntry> entries;
};

// Parses Google Benchmark JSON text. Throws RuntimeError naming `source` when the text is not
// JSON or lacks a "benchmarks" array. Time units ns/us/ms/s are converted to ms.
BenchSuite parse_benchmark_json(const std::string& text, const std::string& source);

// The first "iteration" entry whose name is `name` or starts with `name` + "/" (so "BM_Geometric"
// does not match "BM_GeometricLShape"); nullptr when absent.
const BenchEntry* find_bench(const BenchSuite& suite, const std::string& name);

// What one child run of `lidarbench run` cost.
struct ScenarioRunCost {
  std::string scenario;         // scenario name, e.g. "monza_serraglio_parabolica"
  double wall_s = 0.0;          // wall time of the child process [s]
  double peak_rss_mib = 0.0;    // the child's maximum resident set size [MiB]
  std::optional<double> sim_s;  // simulated duration (run.json sim_time_s) [s]
  // Where the wall time went (run.json stage_wall_s): setup, traffic, lidar, gnss,
  // detector:NAME for each detector, evaluation, writing [s].
  std::map<std::string, double> stage_s;
};

// `cost` with sim_s and stage_s from the text of the run's run.json. Throws RuntimeError
// naming `source` when the text is not a JSON object.
ScenarioRunCost with_run_info(ScenarioRunCost cost, const std::string& run_json_text,
                              const std::string& source);

// The suites' outputs; a suite not run stays empty and its figures are left out.
struct BenchInputs {
  BenchSuite lidar;      // bench/lidar_bench.cpp
  BenchSuite geometric;  // bench/geometric_bench.cpp
  BenchSuite fcnn;       // bench/fcnn_bench.cpp
  BenchSuite sim;        // bench/sim_bench.cpp
  std::optional<ScenarioRunCost> run;
};

// One figure of the table and of the JSON.
struct BenchFigure {
  std::string key;          // JSON key, e.g. "geometric_hz"
  double value = 0.0;       // in `unit`
  std::string unit;         // e.g. "Hz", "ms", "x"
  std::string what;         // one-line description for the table
  std::string target;       // e.g. ">= 200", "" when no target
  std::optional<bool> met;  // whether the target is met; empty when there is none
};

struct BenchFigures {
  std::vector<BenchFigure> figures;      // headline figures and ratios, table order
  std::vector<BenchFigure> fcnn_stages;  // per-stage FCNN split (fcnn_<variant>_<stage>_ms)
  std::vector<BenchFigure> run_stages;   // the default run's wall split (key: the stage)
  std::vector<std::string> missing;      // figures whose benchmark was absent or errored
};

// Extracts every figure named in docs/performance.md from the suites (exact names below).
BenchFigures extract_bench_figures(const BenchInputs& in);

// The figures as a fixed-width text table (one line per figure, then the FCNN stage split).
std::string format_bench_table(const BenchFigures& f);

// The figures as a JSON object text: every figure's key with its numeric value, plus `extra`
// string fields (e.g. "run_default_scenario"), pretty-printed.
std::string bench_figures_json(const BenchFigures& f,
                               const std::map<std::string, std::string>& extra);

}  // namespace lb
