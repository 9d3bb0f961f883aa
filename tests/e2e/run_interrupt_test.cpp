// Stopping and resuming a run (issue 26, finding 7): SIGINT while netconvert builds the SUMO
// net must leave the run "incomplete", and a tampered checkpoint chunk must not be used.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <lb/runner/run_folder.hpp>
#include <sstream>
#include <string>
#include <thread>

#include "../../runner/src/checkpoint.hpp"
#include "../test_util.hpp"
#include "cli_cases.hpp"

namespace {

using namespace lb_test;  // NOLINT: the suite's harness (tests/e2e/cli_cases.hpp)

// ---- checkpoint ------------------------------------------------------------------------------

std::string chunk(const std::string& first, int frames) {
  std::string f = "[";
  for (int i = 0; i < frames; ++i) f += std::string(i ? "," : "") + "{}";
  return "{\"first\": " + first + ", \"frames\": " + f + "]}\n";
}

// A tampered `first: -5` read as 2^64 - 5, and the indices after it wrapped to 0: five frames
// of that chunk were used as frames 0.. of the run.
TEST(HostileCheckpoint, ChunksWhoseFirstIsNotTheirNameAreIgnored) {
  const fs::path dir = fresh_dir("checkpoint");
  write(dir / "checkpoint" / "frames_000000000.json", chunk("-5", 20));
  EXPECT_EQ(lb::read_checkpoint(dir).frames.size(), 0u);
  write(dir / "checkpoint" / "frames_000000000.json", chunk("20", 20));
  EXPECT_EQ(lb::read_checkpoint(dir).frames.size(), 0u);
  write(dir / "checkpoint" / "frames_000000000.json", chunk("0.5", 20));
  EXPECT_EQ(lb::read_checkpoint(dir).frames.size(), 0u);
  write(dir / "checkpoint" / "frames_000000000.json", chunk("0", 20));
  write(dir / "checkpoint" / "frames_000000020.json", chunk("20", 3));
  EXPECT_EQ(lb::read_checkpoint(dir).frames.size(), 23u);
}

// ---- SIGINT while netconvert builds the SUMO net ---------------------------------------------

// Whether a netconvert process runs below `pid` (its child or grandchild).
bool netconvert_below(pid_t pid, int depth = 0) {
  const std::string kids =
      slurp("/proc/" + std::to_string(pid) + "/task/" + std::to_string(pid) + "/children");
  std::istringstream in(kids);
  for (pid_t c; in >> c;) {
    if (slurp("/proc/" + std::to_string(c) + "/comm") == "netconvert\n") return true;
    if (depth < 1 && netconvert_below(c, depth + 1)) return true;
  }
  return false;
}

// SIGINT reaches lidarbench (alone, or with its process group as a terminal's Ctrl-C does)
// while netconvert runs: the run must stop "incomplete" with exit 1. std::system ignored the
// signal (the run completed) and a killed netconvert marked the run "failed".
void interrupt_during_netconvert(bool whole_group) {
  const fs::path dir = fresh_dir(whole_group ? "sigint_group" : "sigint_parent");
  write(dir / "s.yaml", kScenario);  // the net is built under the run folder (out/sumo/)
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::setpgid(0, 0);
    std::freopen((dir / "e.txt").c_str(), "w", stderr);
    std::freopen((dir / "o.txt").c_str(), "w", stdout);
    ::execl(kBin.c_str(), kBin.c_str(), "run", (dir / "s.yaml").c_str(), "--out",
            (dir / "out").c_str(), "--quiet", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  bool seen = false;
  for (int i = 0; i < 20000 && !seen; ++i) {
    seen = netconvert_below(pid);
    if (!seen) std::this_thread::sleep_for(std::chrono::microseconds(500));
  }
  ::kill(whole_group ? -pid : pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(seen) << "netconvert never ran";
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 1) << status;
  EXPECT_EQ(lb::read_run_info(dir / "out").value("status", ""), "incomplete");
  const std::string err = slurp(dir / "e.txt");
  EXPECT_NE(err.find(whole_group ? "error: interrupted while netconvert built the SUMO net"
                                 : "interrupted"),
            std::string::npos)
      << err;
}

TEST(HostileSignals, SigintToTheRunDuringNetconvertLeavesItIncomplete) {
  interrupt_during_netconvert(false);
}

TEST(HostileSignals, CtrlCDuringNetconvertLeavesTheRunIncomplete) {
  interrupt_during_netconvert(true);
}

}  // namespace
