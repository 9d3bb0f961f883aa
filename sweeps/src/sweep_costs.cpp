// What a sweep's points cost (points/NNNN/cost.json -> DIR/costs.csv) and why points are
// missing (the merge's report, `sweep --missing` for resubmitting only those on a cluster).
// Wall-clock figures live here, never in sweep.csv, so that the table is byte-identical
// however and wherever the points ran.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <lb/core/atomic_file.hpp>
#include <lb/eval/results.hpp>
#include <lb/runner/run_folder.hpp>
#include <lb/sweeps/sweep.hpp>
#include <sstream>

#include "sweep_manifest.hpp"

namespace lb {
namespace fs = std::filesystem;
using nlohmann::json;
namespace {

fs::path point_dir(const fs::path& dir, std::size_t i, const char* suffix = "") {
  return dir / (sweep_point_folder(i) + suffix);
}

std::string host_name() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

// The reason a point's leftover folder gives: its failure note, or its run.json status.
std::string leftover_reason(const fs::path& folder, const char* what) {
  std::string why = what;
  std::error_code ec;
  const fs::path note = folder / kSweepFailureTxt;
  if (fs::is_regular_file(note, ec)) {
    std::ifstream in(note);
    std::string first;
    std::getline(in, first);
    why += ": " + first;
  } else {
    const json info = read_run_info(folder);
    why += info.is_object() ? " (run.json status '" + info.value("status", "?") + "')"
                            : " (no run.json: it never started its run)";
  }
  return why + "; " + folder.filename().string() + "/" + kSweepLog;
}

}  // namespace

void write_point_cost(const fs::path& folder, const SweepPointResult& r) {
  const json j = {{"host", host_name()},
                  {"exit_code", r.exit_code},
                  {"wall_s", r.wall_s},
                  {"cpu_s", r.cpu_s},
                  {"max_rss_mb", r.max_rss_mb}};
  write_file_atomic(folder / kSweepCostJson, j.dump(2) + "\n");
}

std::vector<SweepMissingPoint> sweep_missing_points(const fs::path& dir) {
  const SweepManifest m = read_sweep_manifest(dir);
  std::vector<SweepMissingPoint> out;
  std::error_code ec;
  for (std::size_t i = 0; i < m.points; ++i) {
    if (sweep_point_complete(dir, i)) continue;
    const fs::path failed = point_dir(dir, i, ".failed"), tmp = point_dir(dir, i, ".tmp");
    std::string why;
    if (fs::is_directory(tmp, ec))
      why = leftover_reason(tmp, "incomplete: interrupted, cancelled or still running");
    else if (fs::is_directory(failed, ec))
      why = leftover_reason(failed, "failed");
    else if (fs::is_directory(point_dir(dir, i), ec))
      why = "its folder holds no complete run (results.json, run.json status 'complete')";
    else
      why = "never ran (no folder: not submitted, or cancelled before it started)";
    out.push_back({i, why});
  }
  return out;
}

std::string index_ranges(const std::vector<std::size_t>& indices) {
  std::string out;
  for (std::size_t a = 0; a < indices.size();) {
    std::size_t b = a;
    while (b + 1 < indices.size() && indices[b + 1] == indices[b] + 1) ++b;
    out += (out.empty() ? "" : ",") + std::to_string(indices[a]);
    if (b > a) out += "-" + std::to_string(indices[b]);
    a = b + 1;
  }
  return out;
}

SweepCosts write_sweep_costs(const fs::path& dir) {
  const SweepManifest m = read_sweep_manifest(dir);
  SweepCosts c;
  std::ostringstream csv;
  csv << "index,host,wall_s,cpu_s,max_rss_mb\n";
  for (std::size_t i = 0; i < m.points; ++i) {
    if (!sweep_point_complete(dir, i)) continue;
    const fs::path file = point_dir(dir, i) / kSweepCostJson;
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) continue;  // a point from before cost.json existed
    const json j = eval::read_json_file(file);
    const double wall = j.value("wall_s", 0.0), cpu = j.value("cpu_s", 0.0),
                 rss = j.value("max_rss_mb", 0.0);
    char row[384];
    std::snprintf(row, sizeof row, "%zu,%s,%.2f,%.2f,%.1f\n", i,
                  j.value("host", std::string("?")).c_str(), wall, cpu, rss);
    csv << row;
    ++c.points;
    c.wall_s += wall;
    c.cpu_s += cpu;
    c.max_rss_mb = std::max(c.max_rss_mb, rss);
  }
  c.csv = dir / "costs.csv";
  write_file_atomic(c.csv, csv.str());
  return c;
}

std::string sweep_costs_summary(const SweepCosts& c) {
  if (c.points == 0) return "no point has a cost.json";
  const double mean_cpu = c.cpu_s / static_cast<double>(c.points);
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%zu points: %.1f s wall and %.1f s CPU per point on average, peak memory "
                "%.0f MiB; %.2f core-hours in all, %.1f core-hours projected for 1,000 points",
                c.points, c.wall_s / static_cast<double>(c.points), mean_cpu, c.max_rss_mb,
                c.cpu_s / 3600.0, mean_cpu * 1000.0 / 3600.0);
  return buf;
}

}  // namespace lb
