#include "child_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <lb/core/error.hpp>

namespace lb::detail {

pid_t spawn_logged(std::vector<std::string> args, const std::string& log_path, const char* who) {
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0)
    throw RuntimeError(std::string(who) + ": cannot fork: " + std::string(std::strerror(errno)));
  if (pid == 0) {
    // Child: its own process group (a timeout kills it and anything it started), output to
    // the log. Only async-signal-safe calls from here on.
    setpgid(0, 0);
    const int fd = open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
      close(fd);
    }
    execv(argv[0], argv.data());
    _exit(127);
  }
  setpgid(pid, pid);  // also here, so a kill never races the child's own call
  return pid;
}

int decode_status(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

ChildPoll poll_child(pid_t pid, double elapsed_s, double timeout_s) {
  ChildPoll p;
  int status = 0;
  pid_t got = waitpid(pid, &status, WNOHANG);
  if (got == 0 && timeout_s > 0 && elapsed_s > timeout_s) {
    kill(-pid, SIGKILL);  // the child's own process group
    got = waitpid(pid, &status, 0);
    p.timed_out = true;
  }
  if (got == 0) return p;
  p.ended = true;
  p.exit_code = got > 0 ? decode_status(status) : -1;
  return p;
}

}  // namespace lb::detail
