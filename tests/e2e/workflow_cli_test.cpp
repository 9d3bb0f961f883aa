// The workflows' commands through the built binary: `export mcap` and `eval` on a run folder
// (one line on bad input, exit 2, nothing left), and `ci` on the shipped suite. The libraries
// under them are tested in tests/mcap_export_test.cpp, offline_eval_test.cpp,
// offline_eval_objects_test.cpp and assertions_test.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <lb/ci/ci_suite.hpp>
#include <string>

#include "../bagged_run.hpp"
#include "../test_util.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path& kDir = lb_test::kBagDir;
const fs::path& kRun = lb_test::kBagRun;
const std::string kBin = std::string(LB_TEST_BIN_DIR) + "/lidarbench";

std::size_t lines(const std::string& s) {
  return std::size_t(std::count(s.begin(), s.end(), '\n'));
}

}  // namespace

class WorkflowCli : public lb_test::BaggedRun {};

TEST_F(WorkflowCli, ExportMcapOneLineErrorsAndNothingLeft) {
  const lb_test::Captured ok = lb_test::capture(kBin + " export mcap " + kRun.string() + " -o " +
                                                (kDir / "cli.mcap").string() + " 2>&1");
  EXPECT_EQ(ok.code, 0) << ok.out;
  EXPECT_EQ(lb_test::slurp(kDir / "cli.mcap"), lb_test::slurp(kRun / "run.mcap"));
  fs::create_directories(kDir / "broken");
  fs::copy(kRun / "lidar_frames.json", kDir / "broken");
  const lb_test::Captured bad =
      lb_test::capture(kBin + " export mcap " + (kDir / "broken").string() + " 2>&1");
  EXPECT_EQ(bad.code, 2);
  EXPECT_EQ(lines(bad.out), 1u) << bad.out;
  EXPECT_NE(bad.out.find("gt.csv"), std::string::npos) << bad.out;
  EXPECT_FALSE(fs::exists(kDir / "broken" / "run.mcap"));
  // A truncated bag into detect: one line naming the file, exit 2.
  const std::string whole = lb_test::slurp(kRun / "run.mcap");
  std::ofstream(kDir / "cut.mcap", std::ios::binary) << whole.substr(0, whole.size() / 2);
  const lb_test::Captured cut =
      lb_test::capture(kBin + " detect --detector geometric " + (kDir / "cut.mcap").string() +
                       " --out " + (kDir / "cut_out").string() + " 2>&1");
  EXPECT_EQ(cut.code, 2);
  EXPECT_NE(cut.out.find("cut.mcap"), std::string::npos) << cut.out;
  EXPECT_FALSE(fs::exists(kDir / "cut_out"));
}

TEST_F(WorkflowCli, EvalMcapOfAnotherTypeOneLine) {
  const lb_test::Captured r = lb_test::capture(
      kBin + " eval " + kRun.string() + " --detections " + (kRun / "run.mcap").string() +
      " --format mcap --topic /tf --out " + (kDir / "cli_tf").string() + " 2>&1");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(lines(r.out), 1u) << r.out;
  EXPECT_NE(r.out.find("DetectedObjects"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(kDir / "cli_tf"));
}

TEST_F(WorkflowCli, EvalBadKittiLineExitsTwoWithOneLine) {
  fs::create_directories(kDir / "cli_bad");
  std::ofstream(kDir / "cli_bad" / "000001.txt") << "Car 0 0 0 0 0 0 0 1.5 2.0 -4.0 1 2 3 0\n";
  const lb_test::Captured bad = lb_test::capture(
      kBin + " eval " + kRun.string() + " --detections " + (kDir / "cli_bad").string() + " --out " +
      (kDir / "cli_out").string() + " 2>&1 >/dev/null");
  EXPECT_EQ(bad.code, 2);
  EXPECT_EQ(lines(bad.out), 1u) << bad.out;
  EXPECT_NE(bad.out.find("000001.txt:1: field 'l'"), std::string::npos) << bad.out;
  EXPECT_FALSE(fs::exists(kDir / "cli_out"));
  // A CSV without rows: no detections in any frame, a valid evaluation.
  std::ofstream(kDir / "empty.csv")
      << "frame,id,x_m,y_m,z_m,length_m,width_m,height_m,yaw_rad,class,confidence\n";
  const lb_test::Captured ok = lb_test::capture(
      kBin + " eval " + kRun.string() + " --detections " + (kDir / "empty.csv").string() +
      " --format csv --name cli --out " + (kDir / "cli_ok").string() + " 2>&1");
  EXPECT_EQ(ok.code, 0) << ok.out;
  EXPECT_TRUE(fs::exists(kDir / "cli_ok" / "results.json"));
}

// The shipped suite end to end (about 10 s of simulation): the built-in detectors pass its
// assertions.
TEST(CiSuite, RealRunOfTheShippedSuite) {
  const auto ss = lb::collect_ci_scenarios({std::string(LB_SOURCE_DIR) + "/scenarios/ci"});
  lb::CiOptions opt;
  opt.out_dir = kDir / "ci_real";
  opt.exe = kBin;
  opt.progress = false;
  const lb::CiReport rep = lb::run_ci_suite(ss, opt);
  ASSERT_EQ(rep.runs.size(), ss.size());
  for (const auto& r : rep.runs) {
    EXPECT_TRUE(r.has_results) << r.log_tail;
    EXPECT_TRUE(r.passed) << lb::ci_summary_table(rep) << r.log_tail;
  }
  EXPECT_EQ(rep.exit_code, 0);
  fs::remove_all(kDir);
}
