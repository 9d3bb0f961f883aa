// `lidarbench sweep STUDY --out DIR [--jobs N] [--point I] [--shard K/N] [--count] [--missing]`
// and `lidarbench sweep merge DIR [--allow-partial]` (docs/sweeps.md). Exit 0 all points
// complete, 1 a point failed or points are missing, 2 a bad study file.
#include "cmd_sweep.hpp"

#include <cstdio>
#include <lb/core/error.hpp>
#include <lb/sweeps/sweep.hpp>
#include <memory>

namespace lb::app {
namespace {

namespace fs = std::filesystem;

struct SweepArgs {
  std::string study;
  std::string out;
  std::string shard;
  std::size_t point = 0;
  bool count = false;
  bool missing = false;
  bool quiet = false;
  SweepOptions opt;
  std::string merge_dir;
  bool allow_partial = false;
};

void sweep_command(SweepArgs& a, bool point_given) {
  if (a.study.empty())
    throw ConfigError("lidarbench sweep", 0, "STUDY", "missing (or: sweep merge DIR)");
  if (a.count) {  // the study file alone: counting must stay cheap at 10,000 points
    std::printf("%zu\n", load_study_file(a.study, StudyChecks::kStructure).point_count());
    return;
  }
  if (a.missing) {
    // The points still to run, for resubmitting only those (tools/slurm/sweep.sbatch, which
    // validates every point first): the study file alone, like --count.
    const Study study = load_study_file(a.study, StudyChecks::kStructure);
    const fs::path out = a.out.empty() ? "out/sweeps/" + study.name : a.out;
    std::vector<std::size_t> todo;
    for (std::size_t i = 0; i < study.point_count(); ++i)
      if (!sweep_point_complete(out, i)) todo.push_back(i);
    std::printf("%s\n", index_ranges(todo).c_str());
    return;
  }
  const Study study = load_study_file(a.study);  // every point validated (exit 2)
  SweepOptions opt = a.opt;
  opt.out_dir = a.out.empty() ? "out/sweeps/" + study.name : a.out;
  if (point_given) opt.point = a.point;
  if (!a.shard.empty()) opt.shard = parse_sweep_shard(a.shard);
  opt.progress = !a.quiet;
  const std::size_t selected = sweep_selected_points(study.point_count(), opt).size();
  if (opt.progress)
    std::printf("sweep %s: %zu of %zu points, %d at a time -> %s\n", study.name.c_str(), selected,
                study.point_count(), opt.jobs, opt.out_dir.string().c_str());
  const SweepReport rep = run_sweep(study, opt);
  for (const SweepPointResult& r : rep.points)
    if (!r.ok) std::fprintf(stderr, "sweep: point %04zu failed: %s\n", r.index, r.failure.c_str());
  if (rep.failed)
    throw RuntimeError("sweep: " + std::to_string(rep.failed) + " of " +
                       std::to_string(rep.points.size()) + " points failed (rerun to retry them)");
  if (rep.table_written)
    std::printf("sweep %s: %zu points -> %s\n", study.name.c_str(), rep.points.size(),
                (opt.out_dir / "sweep.csv").string().c_str());
}

void merge_command(const SweepArgs& a) {
  // Each missing point with its reason first, so a cluster's merge log says what to rerun.
  const std::vector<SweepMissingPoint> missing = sweep_missing_points(a.merge_dir);
  for (const SweepMissingPoint& p : missing)
    std::fprintf(stderr, "sweep merge: point %04zu missing: %s\n", p.index, p.reason.c_str());
  const SweepMerge m = merge_sweep(a.merge_dir, a.allow_partial);
  if (!m.missing.empty())
    std::fprintf(stderr, "sweep merge: %zu points missing (--allow-partial)\n", m.missing.size());
  std::printf("sweep merge: %zu rows -> %s, %s\n", m.rows, m.csv.string().c_str(),
              m.report.string().c_str());
  std::printf("sweep merge: cost: %s -> %s\n", sweep_costs_summary(m.costs).c_str(),
              m.costs.csv.string().c_str());
}

}  // namespace

void add_sweep_command(CLI::App& root) {
  auto a = std::make_shared<SweepArgs>();
  CLI::App* cmd = root.add_subcommand(
      "sweep", "Run a study's grid of scenario points (one process each); resumable, shardable");
  cmd->add_option("study", a->study, "Study file (studies/*.yaml)");
  cmd->add_option("--out", a->out, "Sweep folder (default: out/sweeps/<study name>)");
  cmd->add_option("--jobs,-j", a->opt.jobs, "Points at a time (one process each)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  CLI::Option* point = cmd->add_option("--point", a->point, "Run only point I (0-based)");
  CLI::Option* shard =
      cmd->add_option("--shard", a->shard, "Run only the points with I % N == K (K/N, 0-based)");
  point->excludes(shard);
  cmd->add_option("--timeout", a->opt.timeout_s, "Seconds per point before it is killed (0: none)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_flag("--count", a->count, "Print the number of points and exit");
  cmd->add_flag("--missing", a->missing,
                "Print the points of --out not complete yet (as 0-3,7) and exit");
  cmd->add_flag("--quiet", a->quiet, "No per-point or progress lines");
  CLI::App* merge = cmd->add_subcommand(
      "merge", "Build sweep.csv and report.html from the point folders present");
  merge->add_option("dir", a->merge_dir, "Sweep folder")->required();
  merge->add_flag("--allow-partial", a->allow_partial, "Merge even when points are missing");
  merge->callback([a] { merge_command(*a); });
  cmd->callback([a, cmd, merge, point] {
    if (cmd->got_subcommand(merge)) return;
    sweep_command(*a, point->count() > 0);
  });
}

}  // namespace lb::app
