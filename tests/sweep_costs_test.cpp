// A sweep's costs and missing points (sweeps/src/sweep_costs.cpp) and the progress line of
// long work (core/src/progress.cpp): cost.json -> costs.csv and its summary, the reasons
// the merge gives for each kind of missing point, Slurm's array syntax, and progress lines in a
// log (not a terminal) at their interval, silent with --quiet.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <lb/core/error.hpp>
#include <lb/core/progress.hpp>
#include <lb/sweeps/study.hpp>
#include <lb/sweeps/sweep.hpp>
#include <string>
#include <thread>

#include "../sweeps/src/sweep_manifest.hpp"
#include "test_util.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kSrc = LB_SOURCE_DIR;

fs::path temp_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("lb_sweep_costs_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A sweep folder of studies/quick.yaml's grid (4 points) with nothing run yet.
fs::path empty_sweep(const std::string& name) {
  const fs::path dir = temp_dir(name);
  lb::write_sweep_manifest(dir, lb::load_study_file(kSrc + "/studies/quick.yaml"));
  return dir;
}

// points/NNNN<suffix>/ with a run.json of the given status (none when status is "").
fs::path point(const fs::path& dir, const std::string& folder, const std::string& status) {
  const fs::path p = dir / "points" / folder;
  fs::create_directories(p);
  if (!status.empty()) std::ofstream(p / "run.json") << "{\"status\": \"" << status << "\"}\n";
  return p;
}

void complete(const fs::path& dir, std::size_t i, double wall, double cpu, double rss) {
  char name[16];
  std::snprintf(name, sizeof name, "%04zu", i);
  const fs::path p = point(dir, name, "complete");
  std::ofstream(p / "results.json") << "{\"detectors\": {}}\n";
  std::ofstream(p / lb::kSweepPointJson)
      << "{\"index\": " << i << ", \"values\": [\"10\", \"0.2\"], \"target\": \"van\"}\n";
  lb::SweepPointResult r;
  r.index = i;
  r.wall_s = wall;
  r.cpu_s = cpu;
  r.max_rss_mb = rss;
  lb::write_point_cost(p, r);
}

}  // namespace

TEST(SweepCosts, IndexRangesInSlurmArraySyntax) {
  EXPECT_EQ(lb::index_ranges({}), "");
  EXPECT_EQ(lb::index_ranges({4}), "4");
  EXPECT_EQ(lb::index_ranges({0, 1, 2, 5, 7, 8}), "0-2,5,7-8");
  EXPECT_EQ(lb::index_ranges({1, 3}), "1,3");
}

TEST(SweepCosts, EveryMissingPointHasItsReason) {
  const fs::path dir = empty_sweep("missing");
  complete(dir, 0, 10, 9, 100);
  point(dir, "0001.tmp", "incomplete");  // cancelled while running: the sweep marked it
  const fs::path failed = point(dir, "0002.failed", "failed");
  std::ofstream(failed / lb::kSweepFailureTxt) << "exit code 1\n";
  // Point 3 has no folder at all: cancelled while pending.
  const std::vector<lb::SweepMissingPoint> m = lb::sweep_missing_points(dir);
  ASSERT_EQ(m.size(), 3u);
  EXPECT_EQ(m[0].index, 1u);
  EXPECT_EQ(m[0].reason,
            "incomplete: interrupted, cancelled or still running (run.json status 'incomplete'); "
            "0001.tmp/sweep.log");
  EXPECT_EQ(m[1].reason, "failed: exit code 1; 0002.failed/sweep.log");
  EXPECT_EQ(m[2].index, 3u);
  EXPECT_EQ(m[2].reason, "never ran (no folder: not submitted, or cancelled before it started)");
  // A node's partial folder (results but no complete run.json) never enters the table.
  const fs::path partial = point(dir, "0003", "running");
  std::ofstream(partial / "results.json") << "{\"detectors\": {\"geometric\": {}}}\n";
  EXPECT_FALSE(lb::sweep_point_complete(dir, 3));
  std::vector<std::size_t> missing;
  lb::sweep_csv(dir, &missing);
  EXPECT_EQ(missing, (std::vector<std::size_t>{1, 2, 3}));
  EXPECT_THROW(lb::merge_sweep(dir), lb::RuntimeError);
  EXPECT_THROW(lb::sweep_missing_points(dir / "nosuch"), lb::ConfigError);
}

TEST(SweepCosts, CostsCsvAndTheProjection) {
  const fs::path dir = empty_sweep("costs");
  complete(dir, 0, 10, 8, 100);
  complete(dir, 2, 30, 28, 250.5);
  const lb::SweepCosts c = lb::write_sweep_costs(dir);
  EXPECT_EQ(c.points, 2u);
  EXPECT_DOUBLE_EQ(c.wall_s, 40);
  EXPECT_DOUBLE_EQ(c.cpu_s, 36);
  EXPECT_DOUBLE_EQ(c.max_rss_mb, 250.5);
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  EXPECT_EQ(lb_test::slurp(c.csv), "index,host,wall_s,cpu_s,max_rss_mb\n0," + std::string(host) +
                                       ",10.00,8.00,100.0\n2," + host + ",30.00,28.00,250.5\n");
  // 18 s of CPU per point: 1,000 points are 5 core-hours.
  EXPECT_EQ(lb::sweep_costs_summary(c),
            "2 points: 20.0 s wall and 18.0 s CPU per point on average, peak memory 250 MiB; "
            "0.01 core-hours in all, 5.0 core-hours projected for 1,000 points");
  EXPECT_EQ(lb::sweep_costs_summary(lb::SweepCosts{}), "no point has a cost.json");
}

TEST(SweepCosts, WallClockIsNotASweepCsvMetric) {
  try {
    lb::load_study_text("base: ../scenarios/following.yaml\nmetrics: [frames, wall_s]\n",
                        kSrc + "/studies/test.yaml");
    FAIL() << "wall_s accepted";
  } catch (const lb::ConfigError& e) {
    EXPECT_EQ(e.field(), "metrics");
    EXPECT_NE(std::string(e.what()).find("costs.csv"), std::string::npos) << e.what();
  }
}

TEST(Progress, FormatsDurations) {
  EXPECT_EQ(lb::format_duration(0), "0 s");
  EXPECT_EQ(lb::format_duration(59.4), "59 s");
  EXPECT_EQ(lb::format_duration(200), "3 min 20 s");
  EXPECT_EQ(lb::format_duration(7500), "2 h 05 min");
  EXPECT_EQ(lb::format_duration(-3), "0 s");
}

TEST(Progress, TheLineSaysDoneTotalRateAndTimeLeft) {
  const lb::Progress p("sweep quick", 4, "points", true, lb::ProgressSink{nullptr, false, 1});
  EXPECT_EQ(p.line(1, 10), "sweep quick: 1/4 points, 0.10 points/s, ~30 s left");
  EXPECT_EQ(p.line(4, 40, "0003: x"), "sweep quick: 4/4 points, 0.10 points/s; 0003: x");
  EXPECT_EQ(p.line(0, 0), "sweep quick: 0/4 points, 0.00 points/s");
  const lb::Progress run("paper", 195, "sim s", true, lb::ProgressSink{nullptr, false, 1});
  EXPECT_EQ(run.line(19.5, 10), "paper: 19.5/195 sim s, 1.95 sim s/s, ~1 min 30 s left");
}

// Not a terminal (a log): a whole line per interval and a closing line; nothing when quiet.
TEST(Progress, LinesInALogAtTheirIntervalAndQuietPrintsNothing) {
  std::FILE* log = std::tmpfile();
  ASSERT_NE(log, nullptr);
  {
    lb::Progress p("run x", 3, "sim s", true, lb::ProgressSink{log, false, 0.05});
    EXPECT_FALSE(p.due());
    p.update(1);  // too soon: nothing
    std::this_thread::sleep_for(std::chrono::milliseconds(80));
    EXPECT_TRUE(p.due());
    p.update(2, "detail");
    p.update(2.5);  // too soon again
    p.finish();
  }
  std::FILE* quiet_log = std::tmpfile();
  {
    lb::Progress q("run y", 3, "sim s", false, lb::ProgressSink{quiet_log, false, 0.0});
    EXPECT_FALSE(q.due());
    q.update(1);
    q.finish();
  }
  const auto text = [](std::FILE* f) {
    std::rewind(f);
    std::string s;
    for (int c; (c = std::fgetc(f)) != EOF;) s += static_cast<char>(c);
    std::fclose(f);
    return s;
  };
  const std::string out = text(log);
  ASSERT_EQ(std::count(out.begin(), out.end(), '\n'), 2) << out;
  EXPECT_EQ(out.rfind("run x: 2/3 sim s, ", 0), 0u) << out;
  EXPECT_NE(out.find(" left; detail\nrun x: 2.5/3 sim s done in 0 s\n"), std::string::npos) << out;
  EXPECT_EQ(text(quiet_log), "");
}
