#pragma once
// Child processes, the one launcher of `lidarbench ci`, `sweep` (their `run` children) and
// `bench` (its benchmark binaries): fork/exec, output into a log file, optionally in their own
// process group and pinned to CPUs; polled without blocking (killed with everything they
// started on a timeout) or waited for.
#include <sys/types.h>

#include <chrono>
#include <cstddef>
#include <string>
#include <vector>

namespace lb {

struct SpawnOptions {
  std::string log_path;       // stdout into this file (truncated); "" = the parent's
  bool stderr_to_log = true;  // stderr into it too (false: the parent's)
  // Its own process group, so that a timeout kills it and everything it started; a terminal's
  // Ctrl-C then reaches only the parent (which kills its children).
  bool own_group = true;
  int cpus = 0;  // pinned to the first `cpus` CPUs this process may use (0 = not pinned)
  bool search_path = false;  // args[0] looked up on PATH (a bare name: gnuplot), not a path
};

// Starts args[0] with args. `who` names the caller in the RuntimeError thrown when fork fails.
// A child that cannot open its log exits 126, one that cannot exec 127.
pid_t spawn_child(std::vector<std::string> args, const SpawnOptions& options, const char* who);

// Exit code of a waitpid status: the code, 128 + the signal, or -1.
int decode_status(int status);

struct ChildPoll {
  bool ended = false;      // reaped (exit_code holds its status)
  bool timed_out = false;  // killed for running longer than the timeout
  int exit_code = -1;
  double cpu_s = 0.0;       // [s] user + system CPU time of the child and its waited-for children
  double max_rss_mb = 0.0;  // [MiB] peak resident memory of the child (getrusage ru_maxrss)
};
// One non-blocking look at the child; past timeout_s (> 0) it and its group are killed.
ChildPoll poll_child(pid_t pid, double elapsed_s, double timeout_s);
// Waits for the child to end (RuntimeError when it cannot be waited for).
ChildPoll wait_child(pid_t pid);

// The last n lines of a text file (each with its newline), "" when it cannot be read.
std::string tail_lines(const std::string& path, std::size_t n);

// The last line of a running child's log (its latest progress line), at most max_chars long.
std::string last_log_line(const std::string& path, std::size_t max_chars = 160);

// The running children's latest lines, " | "-separated, for a pool's own progress line.
std::string latest_log_lines(const std::vector<std::string>& log_paths);

// The children of `lidarbench ci` and `sweep`: at most `jobs` at a time, each with a tag (the
// caller's index) and its log; reap() hands back those that ended (killing those past the
// timeout), stop_all() ends the rest (SIGTERM to each group, then waits).
class ChildPool {
 public:
  struct Ended {
    std::size_t tag = 0;
    ChildPoll poll;
    double wall_s = 0.0;  // start to reap [s]
  };

  ChildPool(std::size_t jobs, double timeout_s);
  ~ChildPool() { stop_all(); }
  ChildPool(const ChildPool&) = delete;
  ChildPool& operator=(const ChildPool&) = delete;

  bool full() const { return running_.size() >= jobs_; }
  bool empty() const { return running_.empty(); }
  // Starts args[0] in its own process group, output into options.log_path.
  void start(std::size_t tag, std::vector<std::string> args, const SpawnOptions& options,
             const char* who);
  // One non-blocking look at every running child; those that ended, in start order.
  std::vector<Ended> reap();
  void stop_all();
  // The running children's latest log lines (latest_log_lines), for the pool's progress line.
  std::string latest_lines() const;
  // A short sleep (20 ms) between looks while children run.
  void pause() const;

 private:
  struct Child {
    std::size_t tag;
    pid_t pid;
    std::string log;
    std::chrono::steady_clock::time_point start;
  };
  std::size_t jobs_;
  double timeout_s_;
  std::vector<Child> running_;
};

}  // namespace lb
