#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <lb/core/progress.hpp>

namespace lb {
namespace {

using Clock = std::chrono::steady_clock;

// Whole amounts without decimals ("3/4 points"), others with one ("12.5/195.0 sim s").
std::string amount(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, v == std::floor(v) && std::fabs(v) < 1e15 ? "%.0f" : "%.1f", v);
  return buf;
}

}  // namespace

ProgressSink default_progress_sink() {
  ProgressSink s;
  s.terminal = ::isatty(STDERR_FILENO) != 0;
  if (const char* env = std::getenv("LB_PROGRESS_INTERVAL_S")) {
    char* end = nullptr;
    const double v = std::strtod(env, &end);
    if (end != env && std::isfinite(v)) s.interval_s = std::max(0.1, v);
  }
  return s;
}

std::string format_duration(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  char buf[48];
  if (s < 60)
    std::snprintf(buf, sizeof buf, "%ld s", s);
  else if (s < 3600)
    std::snprintf(buf, sizeof buf, "%ld min %02ld s", s / 60, s % 60);
  else
    std::snprintf(buf, sizeof buf, "%ld h %02ld min", s / 3600, (s % 3600) / 60);
  return buf;
}

Progress::Progress(std::string label, double total, std::string unit, bool allow, ProgressSink sink)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      total_(total),
      on_(allow && sink.out != nullptr),
      sink_(sink),
      start_(Clock::now()),
      last_(start_) {}

std::string Progress::line(double done, double wall_s, const std::string& extra) const {
  const double rate = wall_s > 0 ? done / wall_s : 0.0;
  char head[256];
  std::snprintf(head, sizeof head, "%s: %s/%s %s, %.2f %s/s", label_.c_str(), amount(done).c_str(),
                amount(total_).c_str(), unit_.c_str(), rate, unit_.c_str());
  std::string out = head;
  if (rate > 0 && done < total_) out += ", ~" + format_duration((total_ - done) / rate) + " left";
  if (!extra.empty()) out += "; " + extra;
  return out;
}

bool Progress::due() const {
  if (!on_) return false;
  const double since = std::chrono::duration<double>(Clock::now() - last_).count();
  return since >= (sink_.terminal ? 0.2 : sink_.interval_s);
}

void Progress::update(double done, const std::string& extra) {
  if (!on_) return;
  last_done_ = done;
  if (!due()) return;
  const auto now = Clock::now();
  last_ = now;
  const double wall = std::chrono::duration<double>(now - start_).count();
  if (sink_.terminal)
    std::fprintf(sink_.out, "\r%s   ", line(done, wall, extra).c_str());
  else
    std::fprintf(sink_.out, "%s\n", line(done, wall, extra).c_str());
  std::fflush(sink_.out);
  printed_ = true;
}

void Progress::finish() {
  if (!on_ || !printed_) return;
  const double wall = std::chrono::duration<double>(Clock::now() - start_).count();
  if (sink_.terminal)
    std::fprintf(sink_.out, "\n");
  else
    std::fprintf(sink_.out, "%s: %s/%s %s done in %s\n", label_.c_str(), amount(last_done_).c_str(),
                 amount(total_).c_str(), unit_.c_str(), format_duration(wall).c_str());
  std::fflush(sink_.out);
  printed_ = false;
}

}  // namespace lb
