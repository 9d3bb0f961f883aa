#pragma once
// Child `run` processes for `lidarbench ci` and `lidarbench sweep` (private to lb_scenarios):
// started with fork/exec in their own process group, output into a log file, polled without
// blocking, killed (with everything they started) on a timeout.
#include <sys/types.h>

#include <string>
#include <vector>

namespace lb::detail {

// Starts args[0] with args, stdout and stderr into log_path (truncated). `who` names the caller
// in the error thrown when fork fails (RuntimeError).
pid_t spawn_logged(std::vector<std::string> args, const std::string& log_path, const char* who);

// Exit code of a waitpid status: the code, 128 + the signal, or -1.
int decode_status(int status);

struct ChildPoll {
  bool ended = false;      // reaped (exit_code holds its status)
  bool timed_out = false;  // killed for running longer than the timeout
  int exit_code = -1;
};
// One non-blocking look at the child; past timeout_s (> 0) it and its group are killed.
ChildPoll poll_child(pid_t pid, double elapsed_s, double timeout_s);

}  // namespace lb::detail
