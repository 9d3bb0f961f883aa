// Scenario CI: a pool of `run` processes (fork/exec), then assertions and a JUnit report.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <lb/ci/ci_suite.hpp>
#include <lb/core/child_process.hpp>
#include <lb/core/error.hpp>
#include <lb/core/progress.hpp>
#include <lb/eval/results.hpp>
#include <lb/scenarios/scenario_yaml.hpp>
#include <map>
#include <sstream>

namespace lb {
namespace fs = std::filesystem;
namespace {

std::vector<std::string> expand_inputs(const std::vector<std::string>& inputs) {
  std::vector<std::string> files;
  for (const std::string& in : inputs) {
    if (!fs::is_directory(in)) {
      files.push_back(in);  // a missing file is reported by the scenario loader
      continue;
    }
    std::vector<std::string> found;
    for (const auto& e : fs::directory_iterator(in))
      if (e.is_regular_file() &&
          (e.path().extension() == ".yaml" || e.path().extension() == ".yml"))
        found.push_back(e.path().string());
    std::sort(found.begin(), found.end());
    files.insert(files.end(), found.begin(), found.end());
  }
  return files;
}

// Starts the scenario's run process in the pool, tagged with its index.
void spawn(ChildPool& pool, std::size_t index, const std::string& exe, const CiScenario& s,
           const fs::path& run_dir) {
  fs::create_directories(run_dir);
  // A previous suite's files must not stand in for this run's.
  fs::remove(run_dir / eval::kResultsJson);
  fs::remove(run_dir / "junit.xml");
  // Not --quiet: the run's progress lines go to its log, and the suite's line shows the latest.
  pool.start(index, {exe, "run", s.file, "--out", run_dir.string()},
             {(run_dir / "ci.log").string()}, "ci");
}

// After the process ended: assertions from results.json and the verdict.
void judge(CiRunResult& r, const fs::path& run_dir) {
  nlohmann::json results;
  try {
    results = eval::read_run_results(run_dir);
    r.has_results = true;
  } catch (const std::exception& e) {
    r.failure = std::string("no results: ") + e.what();
  }
  r.assertions = evaluate_assertions(results, r.scenario.assertions);
  if (!r.has_results)
    for (AssertionResult& a : r.assertions) a.message = r.failure;
  const bool any_failed = std::any_of(r.assertions.begin(), r.assertions.end(),
                                      [](const AssertionResult& a) { return !a.passed; });
  // A run that checks its own assertions exits 1 when one fails: that is not a crash.
  r.run_ok =
      !r.timed_out && r.has_results && (r.exit_code == 0 || (r.exit_code == 1 && any_failed));
  if (r.timed_out)
    r.failure = "timed out after " + std::to_string(static_cast<int>(r.wall_s)) + " s";
  else if (!r.run_ok && r.exit_code != 0)
    r.failure = "exit code " + std::to_string(r.exit_code) +
                (r.exit_code > 128 ? " (signal " + std::to_string(r.exit_code - 128) + ")" : "");
  else if (r.run_ok)
    r.failure.clear();
  r.passed = r.run_ok && !any_failed;
  r.log_tail = tail_lines((run_dir / "ci.log").string(), 20);
}

void print_done(const CiRunResult& r, std::size_t done, std::size_t total) {
  std::printf("[%zu/%zu] %-28s %s (%.1f s)%s%s\n", done, total, r.scenario.name.c_str(),
              r.passed ? "PASS" : "FAIL", r.wall_s, r.failure.empty() ? "" : ": ",
              r.failure.c_str());
  std::fflush(stdout);
}

// The ended runs: their status, assertions and verdict.
void reap(ChildPool& pool, std::vector<CiRunResult>& runs, const CiOptions& opt,
          std::size_t& done) {
  for (const ChildPool::Ended& e : pool.reap()) {
    CiRunResult& r = runs[e.tag];
    r.timed_out = e.poll.timed_out;
    r.exit_code = e.poll.exit_code;
    r.wall_s = e.wall_s;
    judge(r, opt.out_dir / r.scenario.name);
    if (opt.progress) print_done(r, ++done, runs.size());
  }
}

}  // namespace

std::vector<CiScenario> collect_ci_scenarios(const std::vector<std::string>& inputs) {
  std::vector<CiScenario> out;
  std::map<std::string, std::string> seen;  // name -> file
  const std::vector<std::string> files = expand_inputs(inputs);
  if (files.empty())
    throw ConfigError(inputs.empty() ? "" : inputs.front(), 0, "", "no scenario files");
  for (const std::string& file : files) {
    const ScenarioConfig cfg = load_scenario_file(file);  // validates the whole file
    CiScenario s{file, cfg.name, cfg.assertions};
    const auto [it, fresh] = seen.emplace(s.name, file);
    if (!fresh)
      throw ConfigError(file, 0, "name",
                        "scenario name '" + s.name + "' is also used by " + it->second +
                            " (run folders would collide)");
    out.push_back(std::move(s));
  }
  return out;
}

CiReport run_ci_suite(const std::vector<CiScenario>& scenarios, const CiOptions& opt) {
  CiReport report;
  for (const CiScenario& s : scenarios) {
    report.runs.emplace_back();
    report.runs.back().scenario = s;
  }
  fs::create_directories(opt.out_dir);
  std::size_t next = 0, done = 0;
  ChildPool pool(static_cast<std::size_t>(std::max(1, opt.jobs)), opt.timeout_s);
  Progress progress("ci", static_cast<double>(scenarios.size()), "runs", opt.progress);
  while (next < scenarios.size() || !pool.empty()) {
    for (; next < scenarios.size() && !pool.full(); ++next)
      spawn(pool, next, opt.exe, scenarios[next], opt.out_dir / scenarios[next].name);
    reap(pool, report.runs, opt, done);
    if (progress.due()) progress.update(static_cast<double>(done), pool.latest_lines());
    pool.pause();
  }
  progress.finish();
  for (const CiRunResult& r : report.runs) report.exit_code |= r.passed ? 0 : 1;
  write_junit_xml(opt.out_dir / "junit.xml", ci_junit_suites(report));
  return report;
}

std::vector<JunitSuite> ci_junit_suites(const CiReport& report) {
  std::vector<JunitSuite> suites;
  for (const CiRunResult& r : report.runs) {
    JunitSuite s = assertion_suite(r.scenario.name, r.assertions);
    s.time_s = r.wall_s;
    JunitCase run{"run", r.scenario.name, r.wall_s, std::nullopt, "", ""};
    if (!r.run_ok) {
      run.failure = r.failure.empty() ? "run failed" : r.failure;
      run.details = r.scenario.file + ": " + *run.failure + "\n" + r.log_tail;
    }
    s.cases.insert(s.cases.begin(), run);
    suites.push_back(std::move(s));
  }
  return suites;
}

std::string ci_summary_table(const CiReport& report) {
  std::ostringstream out;
  char row[512];
  std::snprintf(row, sizeof row, "%-4s  %-28s %-10s %9s  %s\n", "", "scenario", "assertions",
                "wall [s]", "why");
  out << row;
  int passed = 0;
  for (const CiRunResult& r : report.runs) {
    const auto ok = std::count_if(r.assertions.begin(), r.assertions.end(),
                                  [](const AssertionResult& a) { return a.passed; });
    std::string why = r.failure;
    for (const AssertionResult& a : r.assertions)
      if (!a.passed && r.has_results)
        why += (why.empty() ? "" : "; ") + assertion_label(a.a) + ": " + a.message;
    const std::string counts = std::to_string(ok) + "/" + std::to_string(r.assertions.size());
    std::snprintf(row, sizeof row, "%-4s  %-28s %-10s %9.1f  %s\n", r.passed ? "ok" : "FAIL",
                  r.scenario.name.c_str(), counts.c_str(), r.wall_s, why.c_str());
    out << row;
    passed += r.passed ? 1 : 0;
  }
  out << passed << " of " << report.runs.size() << " scenarios passed\n";
  return out.str();
}

}  // namespace lb
