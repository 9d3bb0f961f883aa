// Running a sweep's points: one `run` process each (fork/exec, its own process group), into
// points/NNNN.tmp/, renamed to points/NNNN/ when its results are there (a killed sweep leaves
// only .tmp folders, which a rerun redoes).
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <lb/core/atomic_file.hpp>
#include <lb/core/child_process.hpp>
#include <lb/core/progress.hpp>
#include <lb/eval/results.hpp>
#include <lb/runner/run_folder.hpp>
#include <lb/scenarios/yaml_fields.hpp>
#include <lb/sweeps/sweep.hpp>

#include "sweep_manifest.hpp"

namespace lb {
namespace fs = std::filesystem;
namespace {

std::atomic<bool> g_stop{false};
extern "C" void on_stop_signal(int) { g_stop = true; }

fs::path point_dir(const fs::path& dir, std::size_t i, const char* suffix = "") {
  return dir / (sweep_point_folder(i) + suffix);
}

// The point's scenario and point.json in a fresh points/NNNN.tmp/.
fs::path prepare_point(const Study& s, const fs::path& dir, std::size_t i) {
  const fs::path tmp = point_dir(dir, i, ".tmp");
  fs::remove_all(tmp);
  fs::remove_all(point_dir(dir, i, ".failed"));
  fs::remove_all(point_dir(dir, i));  // incomplete (else the point was skipped)
  fs::create_directories(tmp);
  const std::string yaml = study_point_scenario(s, i);
  write_file_atomic(tmp / "scenario.yaml", yaml);
  const YamlNode t = load_yaml_text(yaml, (tmp / "scenario.yaml").string()).get("target");
  write_file_atomic(tmp / kSweepPointJson,
                    point_json(s, i, t.is_scalar() ? t.scalar() : "van").dump(2) + "\n");
  return tmp;
}

// Not --quiet: the run's progress lines go to its log, and the sweep's line shows the latest.
void spawn(ChildPool& pool, std::size_t slot, const std::string& exe, const fs::path& folder) {
  pool.start(slot, {exe, "run", (folder / "scenario.yaml").string(), "--out", folder.string()},
             {(folder / kSweepLog).string()}, "sweep");
}

bool folder_complete(const fs::path& folder) {
  std::error_code ec;
  if (!fs::is_regular_file(folder / eval::kResultsJson, ec)) return false;
  const nlohmann::json info = read_run_info(folder);
  return info.is_object() && info.value("status", "") == "complete";
}

// The ended point, with its cost.json: renamed into place when complete, to NNNN.failed (with
// failure.txt) otherwise.
void settle(SweepPointResult& r, const fs::path& dir, bool timed_out) {
  const fs::path tmp = point_dir(dir, r.index, ".tmp");
  write_point_cost(tmp, r);
  if (r.exit_code == 0 && !timed_out && folder_complete(tmp)) {
    fs::rename(tmp, point_dir(dir, r.index));
    r.ok = true;
    return;
  }
  if (timed_out)
    r.failure = "timed out after " + std::to_string(static_cast<int>(r.wall_s)) + " s";
  else if (r.exit_code != 0)
    r.failure = "exit code " + std::to_string(r.exit_code);
  else
    r.failure = "no complete results";
  write_file_atomic(tmp / kSweepFailureTxt, r.failure + "\n");
  const fs::path failed = point_dir(dir, r.index, ".failed");
  fs::rename(tmp, failed);
  r.failure += "; see " + (failed / kSweepLog).string();
}

void print_done(const Study& s, const SweepPointResult& r, std::size_t done, std::size_t total) {
  std::string values;
  const auto v = study_point_values(s, r.index);
  for (std::size_t i = 0; i < v.size(); ++i) values += " " + s.axes[i].path + "=" + v[i];
  std::printf("[%zu/%zu] point %04zu %s (%.1f s)%s%s%s\n", done, total, r.index,
              r.skipped ? "skipped (complete)"
              : r.ok    ? "ok"
                        : "FAILED",
              r.wall_s, values.c_str(), r.failure.empty() ? "" : ": ", r.failure.c_str());
  std::fflush(stdout);
}

// Settles the points whose process ended (one past the timeout was killed first).
void reap(ChildPool& pool, SweepReport& rep, const Study& s, const SweepOptions& opt,
          std::size_t& done) {
  for (const ChildPool::Ended& e : pool.reap()) {
    SweepPointResult& r = rep.points[e.tag];
    r.exit_code = e.poll.exit_code;
    r.wall_s = e.wall_s;
    r.cpu_s = e.poll.cpu_s;
    r.max_rss_mb = e.poll.max_rss_mb;
    settle(r, opt.out_dir, e.poll.timed_out);
    if (opt.progress) print_done(s, r, ++done, rep.points.size());
  }
}

void run_points(const Study& s, const SweepOptions& opt, SweepReport& rep, std::size_t& done) {
  g_stop = false;
  struct sigaction sa {
  }, old_int{}, old_term{};
  sa.sa_handler = on_stop_signal;
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
  ChildPool pool(static_cast<std::size_t>(std::max(1, opt.jobs)), opt.timeout_s);
  std::size_t next = 0;
  Progress progress("sweep " + s.name, static_cast<double>(rep.points.size()), "points",
                    opt.progress);
  while (!g_stop && (next < rep.points.size() || !pool.empty())) {
    for (; next < rep.points.size() && !pool.full(); ++next) {
      if (rep.points[next].skipped) continue;
      spawn(pool, next, opt.exe, prepare_point(s, opt.out_dir, rep.points[next].index));
    }
    reap(pool, rep, s, opt, done);
    if (progress.due()) progress.update(static_cast<double>(done), pool.latest_lines());
    pool.pause();
  }
  progress.finish();
  pool.stop_all();  // interrupted: the .tmp folders are redone by the next run
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
  if (g_stop) throw RuntimeError("sweep: interrupted; rerun the same command to resume");
}

}  // namespace

std::string sweep_point_folder(std::size_t index) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "points/%04zu", index);
  return buf;
}

bool sweep_point_complete(const fs::path& dir, std::size_t index) {
  return folder_complete(point_dir(dir, index));
}

SweepShard parse_sweep_shard(const std::string& text) {
  const auto slash = text.find('/');
  std::size_t k = 0, n = 0;
  bool ok = slash != std::string::npos && slash > 0 && slash + 1 < text.size() &&
            text.find_first_not_of("0123456789/") == std::string::npos &&
            text.find('/', slash + 1) == std::string::npos;
  // At most 9 digits each (no study has more than kMaxStudyPoints points): std::stoul threw
  // its own one-word message ("stoul") beyond the range of unsigned long.
  if (ok) ok = slash <= 9 && text.size() - slash - 1 <= 9;
  if (ok) {
    k = std::stoul(text.substr(0, slash));
    n = std::stoul(text.substr(slash + 1));
    ok = n > 0 && k < n;
  }
  if (!ok)
    throw ConfigError("lidarbench sweep", 0, "--shard",
                      "'" + text + "' is not K/N with 0 <= K < N");
  return {k, n};
}

std::vector<std::size_t> sweep_selected_points(std::size_t count, const SweepOptions& opt) {
  std::vector<std::size_t> out;
  if (opt.point) {
    if (*opt.point >= count)
      throw ConfigError("lidarbench sweep", 0, "--point",
                        std::to_string(*opt.point) + " is not below the study's " +
                            std::to_string(count) + " points");
    return {*opt.point};
  }
  for (std::size_t i = 0; i < count; ++i)
    if (!opt.shard || i % opt.shard->n == opt.shard->k) out.push_back(i);
  return out;
}

SweepReport run_sweep(const Study& s, const SweepOptions& opt) {
  const std::vector<std::size_t> selected = sweep_selected_points(s.point_count(), opt);
  fs::create_directories(opt.out_dir / "points");
  write_sweep_manifest(opt.out_dir, s);
  SweepReport rep;
  std::size_t done = 0;
  for (std::size_t i : selected) {
    SweepPointResult r;
    r.index = i;
    r.skipped = r.ok = sweep_point_complete(opt.out_dir, i);
    rep.points.push_back(r);
    if (r.skipped && opt.progress) print_done(s, r, ++done, selected.size());
  }
  run_points(s, opt, rep, done);
  for (const SweepPointResult& r : rep.points) rep.failed += r.ok ? 0 : 1;
  if (!opt.point && !opt.shard && rep.failed == 0) {
    merge_sweep(opt.out_dir, false);
    rep.table_written = true;
  }
  return rep;
}

}  // namespace lb
