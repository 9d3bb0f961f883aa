// `lidarbench validate SCENARIO|STUDY|SUITE` (issue 26): every shipped scenario, study and suite
// is valid; a broken one exits 2 with one line; warnings for steps that cannot start; unknown
// names list the valid ones.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "cli_cases.hpp"

namespace {

using namespace lb_test;  // NOLINT: the suite's harness (tests/e2e/cli_cases.hpp)

std::vector<fs::path> shipped(const std::string& folder) {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(fs::path(LB_SOURCE_DIR) / folder))
    if (e.path().extension() == ".yaml") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

TEST(Validate, EveryShippedScenarioStudyAndSuiteIsValid) {
  const fs::path dir = fresh_dir("validate_shipped");
  std::vector<fs::path> files = shipped("scenarios");
  for (const std::string f : {"scenarios/ci", "studies"})
    for (const fs::path& p : shipped(f)) files.push_back(p);
  ASSERT_GE(files.size(), 10u);
  for (const fs::path& f : files) {
    const Output r = run_in(dir, "validate " + f.string());
    EXPECT_EQ(r.exit_code, 0) << f << "\n" << r.err;
    EXPECT_EQ(r.out.rfind(f.string() + ": valid ", 0), 0u) << r.out;
  }
  const Output suite =
      run_in(dir, "validate " + (fs::path(LB_SOURCE_DIR) / "scenarios/ci").string());
  EXPECT_EQ(suite.exit_code, 0) << suite.err;
  EXPECT_NE(suite.out.find("valid suite (3 scenarios)"), std::string::npos) << suite.out;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(Validate, BrokenScenarioStudyAndSuiteExitTwoWithOneLine) {
  const fs::path dir = fresh_dir("validate_broken");
  write(dir / "s.yaml", scenario_with("duration_s: 2", "duration_s: -1"));
  write(dir / "base.yaml", scenario_with("seed: 7", "seed: 7\nstep_s: 5"));
  write(dir / "study.yaml", "name: st\nbase: base.yaml\naxes:\n  seed: [1, 2]\n");
  write(dir / "suite" / "a.yaml", scenario_with("name: bad", "name: a"));
  write(dir / "suite" / "b.yaml", scenario_with("name: bad", "name: a"));
  const Output s = run_in(dir, "validate s.yaml");
  EXPECT_EQ(s.exit_code, 2);
  EXPECT_EQ(s.err, "error: s.yaml:4: field 'duration_s': must be positive\n");
  const Output st = run_in(dir, "validate study.yaml");
  EXPECT_EQ(st.exit_code, 2);
  EXPECT_EQ(lines(st.err), 1) << st.err;
  EXPECT_NE(st.err.find("study.yaml:2: field 'base': scenario "), std::string::npos) << st.err;
  EXPECT_NE(st.err.find("step_s"), std::string::npos) << st.err;
  const Output su = run_in(dir, "validate suite");
  EXPECT_EQ(su.exit_code, 2);
  EXPECT_EQ(lines(su.err), 1) << su.err;
  EXPECT_NE(su.err.find("scenario name 'a' is also used by"), std::string::npos) << su.err;
  EXPECT_EQ(run_in(dir, "validate nowhere.yaml").exit_code, 2);
}

// What loads but cannot take effect: a warning, exit 0 (a study may sweep duration_s).
TEST(Validate, TriggersThatCannotFireAreWarnings) {
  const fs::path dir = fresh_dir("validate_warnings");
  write(dir / "s.yaml", step_with("{at: {t_s: 0}, do: follow, target: van}\n      - {at: {t_s: "
                                  "5}, do: cruise}"));
  const Output r = run_in(dir, "validate s.yaml");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.err,
            "warning: s.yaml:13: field 'vehicles[0].behaviours[1].at.t_s': 5.000000 s is not "
            "before duration_s (2.000000 s): the step never starts\n");
  EXPECT_EQ(r.out, "s.yaml: valid scenario 'bad' (2 vehicles, 1 detectors, 0 assertions)\n");
}

// Unknown names list the valid ones.
TEST(Validate, UnknownSectionModelAndDetectorListTheValidNames) {
  const fs::path dir = fresh_dir("validate_names");
  write(dir / "a.yaml", scenario_with("Serraglio", "Nowhere"));
  write(dir / "b.yaml", scenario_with("model: vlp16", "model: vlp17"));
  write(dir / "c.yaml", detectors_with("[geometrik]"));
  const Output a = run_in(dir, "validate a.yaml");
  EXPECT_EQ(a.exit_code, 2);
  EXPECT_NE(a.err.find("(sections: Main straight, Rettifilo, Biassono, "), std::string::npos)
      << a.err;
  const Output b = run_in(dir, "validate b.yaml");
  EXPECT_EQ(b.exit_code, 2);
  EXPECT_NE(b.err.find("(models: hdl32e, hdl64e, os1_64, vlp16; or a spec file path)"),
            std::string::npos)
      << b.err;
  const Output c = run_in(dir, "validate c.yaml");
  EXPECT_EQ(c.exit_code, 2);
  EXPECT_NE(c.err.find("unknown detector 'geometrik' (built in: "), std::string::npos) << c.err;
  EXPECT_NE(c.err.find("geometric"), std::string::npos) << c.err;
  for (const Output* o : {&a, &b, &c}) EXPECT_EQ(lines(o->err), 1) << o->err;
}

}  // namespace
