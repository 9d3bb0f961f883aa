// Slurm for real (docs/sweeps.md): a one-node cluster on localhost from Debian's slurm-wlm and
// munge (tools/slurm/local_cluster.sh), studies/quick.yaml submitted through the shipped
// tools/slurm/sweep.sbatch (a job array and the dependent merge job). Every array task
// completes, the merge's sweep.csv is byte-identical to a local `sweep` of the same study and
// the task logs show progress lines. Then, on the same grid with longer runs, a running point
// and a pending one are cancelled (scancel): the merge names both with their reasons, and
// resubmitting runs those two alone.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <thread>

#include "../test_util.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kSrc = LB_SOURCE_DIR;
const std::string kStudy = kSrc + "/studies/quick.yaml";
const std::string kSbatch = kSrc + "/tools/slurm/sweep.sbatch";

// Runs a bash command line, capturing its output (stdout and stderr).
lb_test::Captured sh(const std::string& cmd) {
  return lb_test::capture("bash -c '" + cmd + "' 2>&1");
}

bool have(const char* program) { return sh(std::string("command -v ") + program).code == 0; }

// The cluster's daemons, stopped however the test ends (before its folder may go).
struct Cluster {
  fs::path dir;
  explicit Cluster(fs::path d) : dir(std::move(d)) {}
  ~Cluster() { stop(); }
  void stop() const { sh(kSrc + "/tools/slurm/local_cluster.sh stop " + dir.string()); }
};

// Waits until no job is pending or running (false after timeout_s).
bool wait_idle(double timeout_s) {
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < timeout_s) {
    const lb_test::Captured q = sh("squeue -h -t PENDING,RUNNING,CONFIGURING,COMPLETING,SUSPENDED");
    if (q.code == 0 && q.out.empty()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  return false;
}

// "JobState=X" of each line of `scontrol show job -o ID` (each array task is a line).
std::vector<std::string> job_states(const std::string& id) {
  const lb_test::Captured s = sh("scontrol show job -o " + id);
  std::vector<std::string> states;
  const std::regex re("JobState=([A-Z_]+)");
  for (auto it = std::sregex_iterator(s.out.begin(), s.out.end(), re); it != std::sregex_iterator();
       ++it)
    states.push_back((*it)[1]);
  return states;
}

// The job id after `what` in the submit wrapper's output ("job array 12", "merge job 13").
std::string job_id(const std::string& out, const std::string& what) {
  std::smatch m;
  if (!std::regex_search(out, m, std::regex(what + " ([0-9]+)"))) return "";
  return m[1];
}

std::string submit(const fs::path& cwd, const std::string& study, const fs::path& out) {
  const lb_test::Captured s =
      sh("cd " + cwd.string() + " && " + kSbatch + " submit " + study + " " + out.string());
  EXPECT_EQ(s.code, 0) << s.out;
  return s.out;
}

// quick.yaml's grid on 30 simulated seconds (a few seconds a point), for cancelling a point
// while it runs.
std::string slow_study(const fs::path& dir) {
  const fs::path f = dir / "slow.yaml";
  std::ofstream(f) << "name: slow\nbase: " << kSrc << "/scenarios/following.yaml\n"
                   << "overrides:\n  duration_s: 30\n  detectors: [geometric]\n"
                      "  outputs.report: false\n  outputs.gnss: false\n"
                      "axes:\n  sensors.lidar.rotation_hz: [10, 20]\n"
                      "  detectors.geometric.params.cell_size_m: [0.2, 0.4]\n";
  return f.string();
}

}  // namespace

TEST(Slurm, QuickStudyThroughTheShippedRecipeCancelledPointsAndResubmission) {
  for (const char* p : {"sbatch", "squeue", "scancel", "scontrol", "slurmctld", "slurmd", "munged"})
    if (!have(p))
      GTEST_SKIP() << p << " not found: ./lidarbench installs slurm-wlm and munge (Debian)";
  const fs::path exe = fs::path(LB_TEST_BIN_DIR) / "lidarbench";
  ASSERT_TRUE(fs::exists(exe)) << exe;
  const fs::path dir = fs::temp_directory_path() / ("lb_slurm_test_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "run1");
  fs::create_directories(dir / "run2");
  const Cluster cluster(dir / "cluster");
  const lb_test::Captured started =
      sh(kSrc + "/tools/slurm/local_cluster.sh start " + cluster.dir.string());
  ASSERT_EQ(started.code, 0) << started.out;
  setenv("SLURM_CONF", (cluster.dir / "slurm.conf").c_str(), 1);
  setenv("LIDARBENCH", exe.c_str(), 1);
  setenv("LB_PROGRESS_INTERVAL_S", "0.5", 1);

  // The local sweep to compare with.
  const lb_test::Captured local = sh(exe.string() + " sweep " + kStudy + " --out " +
                                     (dir / "local").string() + " --jobs 2 --quiet");
  ASSERT_EQ(local.code, 0) << local.out;
  const std::string table = lb_test::slurp(dir / "local/sweep.csv");
  ASSERT_FALSE(table.empty());

  // 1. The whole study on the cluster: 4 array tasks, then the merge.
  const fs::path out1 = dir / "run1/out";
  const std::string sub1 = submit(dir / "run1", kStudy, out1);
  const std::string array1 = job_id(sub1, "job array"), merge1 = job_id(sub1, "merge job");
  ASSERT_FALSE(array1.empty()) << sub1;
  ASSERT_TRUE(wait_idle(600)) << sh("squeue").out;
  EXPECT_EQ(job_states(array1), std::vector<std::string>(4, "COMPLETED"));
  EXPECT_EQ(job_states(merge1), std::vector<std::string>{"COMPLETED"});
  EXPECT_EQ(lb_test::slurp(out1 / "sweep.csv"), table);
  const std::string merge_log =
      lb_test::slurp(dir / "run1" / ("slurm-lidarbench-sweep-merge-" + merge1 + ".out"));
  EXPECT_NE(merge_log.find("sweep merge: 4 rows"), std::string::npos) << merge_log;
  EXPECT_NE(merge_log.find("core-hours projected for 1,000 points"), std::string::npos);
  const std::string task_log =
      lb_test::slurp(dir / "run1" / ("slurm-lidarbench-sweep-" + array1 + "_2.out"));
  EXPECT_NE(task_log.find("[1/1] point 0002 ok"), std::string::npos) << task_log;

  // 2. Point 0 cancelled while it runs (once its run's progress line is in its log: the
  // simulation is under way), point 2 while it waits (one task at a time fits the node).
  const fs::path out2 = dir / "run2/out", log0 = out2 / "points/0000.tmp/sweep.log";
  const std::string slow = slow_study(dir);
  const std::string sub2 = submit(dir / "run2", slow, out2);
  const std::string array2 = job_id(sub2, "job array"), merge2 = job_id(sub2, "merge job");
  const auto t0 = std::chrono::steady_clock::now();
  while (lb_test::slurp(log0).find(" sim s, ") == std::string::npos &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120))
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_NE(lb_test::slurp(log0).find(" sim s, "), std::string::npos) << sh("squeue").out;
  EXPECT_EQ(sh("scancel " + array2 + "_2 " + array2 + "_0").code, 0);
  ASSERT_TRUE(wait_idle(600)) << sh("squeue").out;
  EXPECT_EQ(job_states(merge2), std::vector<std::string>{"FAILED"});
  const std::string failed_merge =
      lb_test::slurp(dir / "run2" / ("slurm-lidarbench-sweep-merge-" + merge2 + ".out"));
  EXPECT_NE(failed_merge.find("point 0000 missing: incomplete: interrupted, cancelled or still "
                              "running (run.json status 'incomplete')"),
            std::string::npos)
      << failed_merge;
  EXPECT_NE(failed_merge.find("point 0002 missing: never ran"), std::string::npos) << failed_merge;
  EXPECT_FALSE(fs::exists(out2 / "sweep.csv"));

  // 3. Resubmitting runs only points 0 and 2; the others are left as they are.
  const auto stamp1 = fs::last_write_time(out2 / "points/0001/results.json");
  const auto stamp3 = fs::last_write_time(out2 / "points/0003/results.json");
  const std::string sub3 = submit(dir / "run2", slow, out2);
  EXPECT_NE(sub3.find("submitted points 0,2 of 4"), std::string::npos) << sub3;
  const std::string array3 = job_id(sub3, "job array"), merge3 = job_id(sub3, "merge job");
  ASSERT_TRUE(wait_idle(600)) << sh("squeue").out;
  EXPECT_EQ(job_states(array3), std::vector<std::string>(2, "COMPLETED"));
  EXPECT_EQ(job_states(merge3), std::vector<std::string>{"COMPLETED"});
  // The task's log shows the sweep's progress lines, each with its run's latest line.
  const std::string log3 =
      lb_test::slurp(dir / "run2" / ("slurm-lidarbench-sweep-" + array3 + "_0.out"));
  EXPECT_NE(log3.find("sweep slow: 0/1 points, "), std::string::npos) << log3;
  EXPECT_NE(log3.find("; slow-0000: "), std::string::npos) << log3;
  EXPECT_FALSE(fs::exists(dir / "run2" / ("slurm-lidarbench-sweep-" + array3 + "_1.out")));
  EXPECT_EQ(fs::last_write_time(out2 / "points/0001/results.json"), stamp1);
  EXPECT_EQ(fs::last_write_time(out2 / "points/0003/results.json"), stamp3);
  const std::string slow_table = lb_test::slurp(out2 / "sweep.csv");
  EXPECT_EQ(std::count(slow_table.begin(), slow_table.end(), '\n'), 5) << slow_table;
  cluster.stop();
  // No daemon left (the pattern does not match its own command line).
  EXPECT_EQ(sh("pgrep -f \"(slurmctld|slurmd) -f " + cluster.dir.string() + "\"").out, "");
  if (!HasFailure()) fs::remove_all(dir);  // kept for a look otherwise
}
