#pragma once
// A progress line for long work: done of total, rate and time left. On a terminal the line is
// redrawn in place (at most every 0.2 s). Anywhere else (a log file, a pipe, a Slurm or CI log)
// a whole line is printed every `interval_s` seconds, so that long work is never silent in a
// log. Lines go to stderr: stdout stays for results. `--quiet` (allow = false) prints nothing.
#include <chrono>
#include <cstdio>
#include <string>

namespace lb {

struct ProgressSink {
  std::FILE* out = stderr;   // where the lines go
  bool terminal = false;     // redraw one line in place instead of printing lines
  double interval_s = 10.0;  // [s] between lines when not a terminal
};

// stderr; a terminal when stderr is a TTY; interval_s from LB_PROGRESS_INTERVAL_S (default 10,
// at least 0.1).
ProgressSink default_progress_sink();

// "45 s", "3 min 20 s", "2 h 05 min".
std::string format_duration(double seconds);

class Progress {
 public:
  Progress(std::string label, double total, std::string unit, bool allow = true,
           ProgressSink sink = default_progress_sink());
  // Prints when the last line is old enough (0.2 s on a terminal, interval_s in a log).
  void update(double done, const std::string& extra = "");
  // True when update() would print now (so a costly `extra` is built only then).
  bool due() const;
  // Ends the redrawn line; in a log, one closing line when any line was printed.
  void finish();
  // "LABEL: DONE/TOTAL UNIT, RATE UNIT/s, ~T left[; EXTRA]" after wall_s seconds.
  std::string line(double done, double wall_s, const std::string& extra = "") const;

 private:
  std::string label_, unit_;
  double total_;
  bool on_;
  ProgressSink sink_;
  bool printed_ = false;
  double last_done_ = 0.0;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace lb
