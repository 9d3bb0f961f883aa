#include <lb/core/child_process.hpp>

#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <lb/core/error.hpp>
#include <thread>

namespace lb {
namespace {

// The first `n` CPUs this process may run on (fewer when fewer are allowed); false: no pinning.
bool first_cpus(int n, cpu_set_t& chosen) {
  cpu_set_t allowed;
  CPU_ZERO(&chosen);
  if (n <= 0 || sched_getaffinity(0, sizeof allowed, &allowed) != 0) return false;
  for (int c = 0, taken = 0; c < CPU_SETSIZE && taken < n; ++c)
    if (CPU_ISSET(c, &allowed)) CPU_SET(c, &chosen), ++taken;
  return true;
}

// The poll's fields from a reaped child's status and resource use.
ChildPoll ended(int status, const struct rusage& ru) {
  ChildPoll p;
  p.ended = true;
  p.exit_code = decode_status(status);
  const auto seconds = [](const timeval& t) { return t.tv_sec + 1e-6 * t.tv_usec; };
  p.cpu_s = seconds(ru.ru_utime) + seconds(ru.ru_stime);
  p.max_rss_mb = static_cast<double>(ru.ru_maxrss) / 1024.0;  // Linux: kilobytes
  return p;
}

}  // namespace

pid_t spawn_child(std::vector<std::string> args, const SpawnOptions& options, const char* who) {
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  cpu_set_t cpus;
  const bool pin = first_cpus(options.cpus, cpus);
  std::fflush(stdout);  // no buffered output of the parent's written twice
  std::fflush(stderr);
  const pid_t pid = fork();
  if (pid < 0)
    throw RuntimeError(std::string(who) + ": cannot fork: " + std::string(std::strerror(errno)));
  if (pid == 0) {
    // Child: only async-signal-safe calls from here on.
    if (options.own_group) setpgid(0, 0);
    if (pin) sched_setaffinity(0, sizeof cpus, &cpus);
    if (!options.log_path.empty()) {
      const int fd = open(options.log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (fd < 0) _exit(126);
      dup2(fd, STDOUT_FILENO);
      if (options.stderr_to_log) dup2(fd, STDERR_FILENO);
      close(fd);
    }
    if (options.search_path)
      execvp(argv[0], argv.data());
    else
      execv(argv[0], argv.data());
    _exit(127);
  }
  if (options.own_group) setpgid(pid, pid);  // also here, so a kill never races the child's own
  return pid;
}

int decode_status(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

ChildPoll poll_child(pid_t pid, double elapsed_s, double timeout_s) {
  int status = 0;
  struct rusage ru {};
  pid_t got = wait4(pid, &status, WNOHANG, &ru);
  bool timed_out = false;
  if (got == 0 && timeout_s > 0 && elapsed_s > timeout_s) {
    kill(-pid, SIGKILL);  // the child's own process group
    got = wait4(pid, &status, 0, &ru);
    timed_out = true;
  }
  ChildPoll p;
  if (got > 0) p = ended(status, ru);
  if (got < 0) p.ended = true;  // not ours (or gone): exit_code -1
  p.timed_out = timed_out;
  return p;
}

ChildPoll wait_child(pid_t pid) {
  int status = 0;
  struct rusage ru {};
  if (wait4(pid, &status, 0, &ru) != pid)
    throw RuntimeError("cannot wait for process " + std::to_string(pid) + ": " +
                       std::string(std::strerror(errno)));
  return ended(status, ru);
}

std::string tail_lines(const std::string& path, std::size_t n) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  std::string out;
  for (std::size_t i = lines.size() > n ? lines.size() - n : 0; i < lines.size(); ++i)
    out += lines[i] + "\n";
  return out;
}

std::string last_log_line(const std::string& path, std::size_t max_chars) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return "";
  // Only the end of the file is read: a long run's log can be large.
  const std::streamoff size = in.tellg();
  const std::streamoff from = size > 4096 ? size - 4096 : 0;
  in.seekg(from);
  std::string text(static_cast<std::size_t>(size - from), '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  const std::size_t nl = text.find_last_of("\r\n");
  std::string line = nl == std::string::npos ? text : text.substr(nl + 1);
  if (line.size() > max_chars) line = line.substr(0, max_chars - 3) + "...";
  return line;
}

std::string latest_log_lines(const std::vector<std::string>& log_paths) {
  std::string out;
  for (const std::string& p : log_paths) {
    const std::string line = last_log_line(p);
    if (!line.empty()) out += (out.empty() ? "" : " | ") + line;
  }
  return out;
}

ChildPool::ChildPool(std::size_t jobs, double timeout_s)
    : jobs_(std::max<std::size_t>(1, jobs)), timeout_s_(timeout_s) {}

void ChildPool::start(std::size_t tag, std::vector<std::string> args, const SpawnOptions& options,
                      const char* who) {
  SpawnOptions o = options;
  o.own_group = true;  // a timeout or stop_all ends it and everything it started
  const pid_t pid = spawn_child(std::move(args), o, who);
  running_.push_back({tag, pid, o.log_path, std::chrono::steady_clock::now()});
}

std::vector<ChildPool::Ended> ChildPool::reap() {
  std::vector<Ended> ended;
  for (auto it = running_.begin(); it != running_.end();) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - it->start).count();
    const ChildPoll p = poll_child(it->pid, elapsed, timeout_s_);
    if (!p.ended) {
      ++it;
      continue;
    }
    ended.push_back({it->tag, p, elapsed});
    it = running_.erase(it);
  }
  return ended;
}

void ChildPool::stop_all() {
  for (const Child& c : running_) kill(-c.pid, SIGTERM);
  for (const Child& c : running_) waitpid(c.pid, nullptr, 0);
  running_.clear();
}

std::string ChildPool::latest_lines() const {
  std::vector<std::string> logs;
  for (const Child& c : running_) logs.push_back(c.log);
  return latest_log_lines(logs);
}

void ChildPool::pause() const {
  if (!running_.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
}

}  // namespace lb
