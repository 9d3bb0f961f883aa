#pragma once
// Scenario CI (docs/scenario_ci.md): runs a suite of scenario files in parallel processes (one
// simulation per process: libsumo allows one per process), checks each run's assertions and
// writes a combined JUnit XML report. The `lidarbench ci` command is a thin layer over this.
#include <filesystem>
#include <lb/scenarios/assertions.hpp>
#include <lb/scenarios/junit.hpp>
#include <string>
#include <vector>

namespace lb {

struct CiOptions {
  std::vector<std::string> inputs;           // scenario files, or folders (their *.yaml, sorted)
  int jobs = 2;                              // [processes] at most this many runs at a time
  std::filesystem::path out_dir = "out/ci";  // runs in out_dir/NAME/, combined junit.xml
  std::string exe = "/proc/self/exe";        // the binary run as `EXE run FILE --out DIR`
  double timeout_s = 0.0;                    // [s] per run, killed after it; 0 = no limit
  bool progress = true;  // per-run lines on stdout, a progress line on stderr (docs/sweeps.md)
};

struct CiScenario {
  std::string file;
  std::string name;  // the scenario's `name` (its run folder)
  std::vector<Assertion> assertions;
};

struct CiRunResult {
  CiScenario scenario;
  int exit_code = -1;  // of the run process; 128+N when killed by signal N
  bool timed_out = false;
  double wall_s = 0.0;       // [s]
  bool has_results = false;  // results.json was readable
  std::vector<AssertionResult> assertions;
  bool run_ok = false;   // finished (exit 0, or 1 explained by a failed assertion)
  bool passed = false;   // run_ok and every assertion passed
  std::string failure;   // why the run failed, "" when run_ok
  std::string log_tail;  // last lines of OUT/NAME/ci.log
};

struct CiReport {
  std::vector<CiRunResult> runs;  // in input order
  int exit_code = 0;              // 0 all passed, 1 otherwise
};

// Expands folders, loads and validates every scenario (ConfigError, exit 2, for a bad file,
// a duplicate scenario name or no scenarios at all) and reads its assertions.
std::vector<CiScenario> collect_ci_scenarios(const std::vector<std::string>& inputs);

// Runs the scenarios (already collected) and writes out_dir/junit.xml: one <testsuite> per
// scenario with a "run" case and one case per assertion.
CiReport run_ci_suite(const std::vector<CiScenario>& scenarios, const CiOptions& options);

// One row per scenario: status, name, assertions passed/total, wall time, reason.
std::string ci_summary_table(const CiReport& report);

// The combined report's suites (exposed for tests).
std::vector<JunitSuite> ci_junit_suites(const CiReport& report);

}  // namespace lb
