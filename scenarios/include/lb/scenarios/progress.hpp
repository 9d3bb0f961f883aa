#pragma once
// A progress line for long work: frames done, rate and time left, on a terminal only (quiet in
// CI, where CI is set or stderr is not a TTY).
#include <chrono>
#include <string>

namespace lb {

class Progress {
 public:
  Progress(std::string label, double total, std::string unit, bool allow = true);
  // Redraws at most every 0.2 s.
  void update(double done, const std::string& extra = "");
  void finish();
  static bool enabled();

 private:
  std::string label_, unit_;
  double total_;
  bool on_;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace lb
