// `lidarbench ci`: runs a scenario suite in parallel processes, prints a summary, writes a
// combined JUnit XML; exit 0 all passed, 1 a run or an assertion failed, 2 a bad file.
#include "cmd_ci.hpp"

#include <cstdio>
#include <lb/ci/ci_suite.hpp>
#include <lb/core/error.hpp>
#include <memory>

namespace lb::app {
namespace {

void ci_command(const CiOptions& opt) {
  // Every file is validated before the first run starts (ConfigError -> exit 2).
  const std::vector<CiScenario> scenarios = collect_ci_scenarios(opt.inputs);
  std::printf("ci: %zu scenarios, %d at a time -> %s\n", scenarios.size(), opt.jobs,
              opt.out_dir.string().c_str());
  std::fflush(stdout);
  const CiReport report = run_ci_suite(scenarios, opt);
  std::printf("\n%s", ci_summary_table(report).c_str());
  std::printf("JUnit XML: %s\n", (opt.out_dir / "junit.xml").string().c_str());
  std::fflush(stdout);
  // main() turns a RuntimeError into one line and exit code 1, after everything is written.
  if (report.exit_code != 0) {
    std::size_t failed = 0;
    for (const CiRunResult& r : report.runs) failed += r.passed ? 0 : 1;
    throw RuntimeError("ci: " + std::to_string(failed) + " of " +
                       std::to_string(report.runs.size()) + " scenarios failed");
  }
}

}  // namespace

void add_ci_command(CLI::App& root) {
  auto opt = std::make_shared<CiOptions>();
  CLI::App* cmd = root.add_subcommand(
      "ci", "Run a suite of scenarios in parallel and check their assertions (JUnit XML)");
  cmd->add_option("inputs", opt->inputs, "Scenario files or folders of *.yaml")->required();
  cmd->add_option("--jobs,-j", opt->jobs, "Runs at a time (one process each)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--out", opt->out_dir, "Suite folder: NAME/ per run, junit.xml")
      ->capture_default_str();
  cmd->add_option("--timeout", opt->timeout_s, "Seconds per run before it is killed (0: none)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_flag(
      "--quiet", [opt](std::int64_t) { opt->progress = false; }, "No per-run or progress lines");
  cmd->callback([opt] { ci_command(*opt); });
}

}  // namespace lb::app
