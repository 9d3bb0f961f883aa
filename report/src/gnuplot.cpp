#include <cstdio>
#include <lb/core/child_process.hpp>
#include <lb/report/gnuplot.hpp>

namespace lb::report {

std::string gnuplot_quote(const std::string& text) {
  std::string out = "'";
  for (const char c : text) out += c == '\'' ? std::string("''") : std::string(1, c);
  return out + "'";
}

std::string gnuplot_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string run_gnuplot_script(const std::filesystem::path& script,
                               const std::filesystem::path& log, const std::string& gnuplot) {
  SpawnOptions o;
  o.log_path = log.string();
  o.own_group = false;  // waited for at once; Ctrl-C stops it with the run
  o.search_path = true;
  const ChildPoll p = wait_child(spawn_child({gnuplot, script.string()}, o, "report"));
  if (p.exit_code == 126) return "cannot write " + log.string();
  if (p.exit_code == 127) return "cannot run " + gnuplot + ": not found or not executable";
  if (p.exit_code != 0) return gnuplot + " failed; see " + log.string();
  return "";
}

}  // namespace lb::report
