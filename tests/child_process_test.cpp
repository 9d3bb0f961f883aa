// The child processes of `lidarbench ci` and `lidarbench sweep` (core/src/child_process.cpp):
// output into the log, exit codes and signals decoded, a timeout kills the child's group.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <lb/core/child_process.hpp>

namespace fs = std::filesystem;

namespace {

const fs::path kDir = fs::temp_directory_path() / ("lb_child_test_" + std::to_string(::getpid()));

// Polls until the child ends (or 20 s pass, which fails the test).
lb::ChildPoll wait_for(pid_t pid, double timeout_s) {
  const auto t0 = std::chrono::steady_clock::now();
  for (;;) {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const lb::ChildPoll p = lb::poll_child(pid, s, timeout_s);
    if (p.ended || s > 20.0) return p;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

std::string read_all(const fs::path& f) {
  std::ifstream in(f);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(ChildProcess, OutputGoesToTheLogAndTheExitCodeComesBack) {
  fs::create_directories(kDir);
  const fs::path log = kDir / "a.log";
  const pid_t pid =
      lb::spawn_child({"/bin/sh", "-c", "echo out; echo err >&2; exit 3"}, {log.string()}, "test");
  const lb::ChildPoll p = wait_for(pid, 0.0);
  ASSERT_TRUE(p.ended);
  EXPECT_FALSE(p.timed_out);
  EXPECT_EQ(p.exit_code, 3);
  EXPECT_EQ(read_all(log), "out\nerr\n");
  fs::remove_all(kDir);
}

TEST(ChildProcess, AMissingProgramExits127) {
  fs::create_directories(kDir);
  const pid_t pid = lb::spawn_child({"/no/such/program"}, {(kDir / "b.log").string()}, "test");
  EXPECT_EQ(wait_for(pid, 0.0).exit_code, 127);
  fs::remove_all(kDir);
}

// A child past its timeout is killed with SIGKILL, and so is what it started (its group).
TEST(ChildProcess, TimeoutKillsTheChildAndItsGroup) {
  fs::create_directories(kDir);
  const fs::path pidfile = kDir / "grandchild.pid";
  const pid_t pid =
      lb::spawn_child({"/bin/sh", "-c", "sleep 30 & echo $! > " + pidfile.string() + "; wait"},
                      {(kDir / "c.log").string()}, "test");
  while (!fs::exists(pidfile) || fs::file_size(pidfile) == 0)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  const lb::ChildPoll p = wait_for(pid, 0.3);
  ASSERT_TRUE(p.ended);
  EXPECT_TRUE(p.timed_out);
  EXPECT_EQ(p.exit_code, 128 + 9);
  const pid_t grandchild = std::stoi(read_all(pidfile));
  bool gone = false;  // killed; reaped by init shortly after
  for (int i = 0; i < 200 && !gone; ++i) {
    gone =
        ::kill(grandchild, 0) != 0 ||
        read_all("/proc/" + std::to_string(grandchild) + "/stat").find(") Z") != std::string::npos;
    if (!gone) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_TRUE(gone) << "sleep " << grandchild << " outlived its group's kill";
  fs::remove_all(kDir);
}

TEST(ChildProcess, DecodesSignals) {
  EXPECT_EQ(lb::decode_status(0), 0);
  EXPECT_EQ(lb::decode_status(3 << 8), 3);
  EXPECT_EQ(lb::decode_status(9), 128 + 9);  // killed by SIGKILL
}

// The cost of a child: its CPU time and peak memory come back with its status (wait4).
TEST(ChildProcess, CpuTimeAndPeakMemoryComeBack) {
  fs::create_directories(kDir);
  // A busy loop of a few tenths of a second of CPU.
  const pid_t pid =
      lb::spawn_child({"/bin/sh", "-c", "i=0; while [ $i -lt 200000 ]; do i=$((i+1)); done"},
                      {(kDir / "d.log").string()}, "test");
  const lb::ChildPoll p = wait_for(pid, 0.0);
  ASSERT_TRUE(p.ended);
  EXPECT_EQ(p.exit_code, 0);
  EXPECT_GT(p.cpu_s, 0.05);
  EXPECT_GT(p.max_rss_mb, 0.0);
  fs::remove_all(kDir);
}

// Pinned to one CPU, stdout to the log and stderr left to the parent, waited for (bench's use).
TEST(ChildProcess, PinnedAndWaitedFor) {
  fs::create_directories(kDir);
  const fs::path log = kDir / "pin.log";
  lb::SpawnOptions o;
  o.log_path = log.string();
  o.stderr_to_log = false;
  o.own_group = false;
  o.cpus = 1;
  const lb::ChildPoll p = lb::wait_child(
      lb::spawn_child({"/bin/sh", "-c", "grep Cpus_allowed_list /proc/self/status"}, o, "test"));
  EXPECT_EQ(p.exit_code, 0);
  const std::string text = read_all(log);
  EXPECT_EQ(text.find(','), std::string::npos) << text;  // one CPU: "N", no list
  EXPECT_EQ(text.find('-'), std::string::npos) << text;  // and no range
  o.search_path = true;                                  // a bare name from PATH
  EXPECT_EQ(lb::wait_child(lb::spawn_child({"true"}, o, "test")).exit_code, 0);
  o.search_path = false;
  EXPECT_EQ(lb::wait_child(lb::spawn_child({"true"}, o, "test")).exit_code, 127);
  o.log_path = (kDir / "no_such_dir" / "x.log").string();
  EXPECT_EQ(lb::wait_child(lb::spawn_child({"/bin/true"}, o, "test")).exit_code, 126);
  fs::remove_all(kDir);
}

// The pool of ci and sweep: at most `jobs` at a time, each back with its tag, one past the
// timeout killed, stop_all ending the rest.
TEST(ChildPool, JobsAtATimeTagsAndTimeouts) {
  fs::create_directories(kDir);
  lb::ChildPool pool(2, 2.0);
  EXPECT_TRUE(pool.empty());
  const auto log = [](int i) {
    return lb::SpawnOptions{(kDir / (std::to_string(i) + ".log")).string()};
  };
  pool.start(7, {"/bin/sh", "-c", "echo seven; exit 7"}, log(7), "test");
  EXPECT_FALSE(pool.full());
  pool.start(9, {"/bin/sh", "-c", "sleep 30"}, log(9), "test");
  EXPECT_TRUE(pool.full());
  std::vector<lb::ChildPool::Ended> ended;
  const auto t0 = std::chrono::steady_clock::now();
  while (ended.size() < 2 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(20)) {
    for (const auto& e : pool.reap()) ended.push_back(e);
    pool.pause();
  }
  ASSERT_EQ(ended.size(), 2u);
  EXPECT_EQ(ended[0].tag, 7u);
  EXPECT_EQ(ended[0].poll.exit_code, 7);
  EXPECT_FALSE(ended[0].poll.timed_out);
  EXPECT_EQ(ended[1].tag, 9u);
  EXPECT_TRUE(ended[1].poll.timed_out);  // killed at 2 s, not left to sleep 30
  EXPECT_GE(ended[1].wall_s, 2.0);
  EXPECT_TRUE(pool.empty());
  EXPECT_EQ(read_all(kDir / "7.log"), "seven\n");
  pool.start(1, {"/bin/sh", "-c", "sleep 30"}, log(1), "test");
  pool.stop_all();
  EXPECT_TRUE(pool.empty());
  EXPECT_TRUE(pool.reap().empty());
  fs::remove_all(kDir);
}

TEST(ChildProcess, TheLastLinesOfALog) {
  fs::create_directories(kDir);
  const fs::path log = kDir / "e.log";
  EXPECT_EQ(lb::last_log_line(log.string()), "");  // no file yet
  std::ofstream(log) << "first\nsecond\r\nrun x: 1/3 sim s\n\n";
  EXPECT_EQ(lb::last_log_line(log.string()), "run x: 1/3 sim s");
  EXPECT_EQ(lb::last_log_line(log.string(), 8), "run x...");
  EXPECT_EQ(lb::tail_lines(log.string(), 2), "run x: 1/3 sim s\n\n");
  EXPECT_EQ(lb::latest_log_lines({log.string(), (kDir / "none").string(), log.string()}),
            "run x: 1/3 sim s | run x: 1/3 sim s");
  std::ofstream(log) << std::string(10000, 'a') << "\nlast";  // only the end is read
  EXPECT_EQ(lb::last_log_line(log.string()), "last");
  fs::remove_all(kDir);
}

}  // namespace
