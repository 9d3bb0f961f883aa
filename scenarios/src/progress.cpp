#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <lb/scenarios/progress.hpp>

namespace lb {

bool Progress::enabled() { return std::getenv("CI") == nullptr && ::isatty(STDERR_FILENO); }

Progress::Progress(std::string label, double total, std::string unit, bool allow)
    : label_(std::move(label)),
      unit_(std::move(unit)),
      total_(total),
      on_(allow && enabled()),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

void Progress::update(double done, const std::string& extra) {
  if (!on_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < std::chrono::milliseconds(200)) return;
  last_ = now;
  const double wall = std::chrono::duration<double>(now - start_).count();
  const double rate = wall > 0 ? done / wall : 0.0;
  const double left = rate > 0 ? (total_ - done) / rate : 0.0;
  std::fprintf(stderr, "\r%s %.1f/%.1f %s  %.2f %s/s  %s  ~%.0f s left   ", label_.c_str(), done,
               total_, unit_.c_str(), rate, unit_.c_str(), extra.c_str(), left);
  std::fflush(stderr);
}

void Progress::finish() {
  if (on_) std::fprintf(stderr, "\n");
}

}  // namespace lb
