#include <algorithm>
#include <cmath>
#include <lb/eval/metrics_stats.hpp>

namespace lb::eval {

std::optional<double> mean_of(const std::vector<double>& v) {
  if (v.empty()) return std::nullopt;
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

std::optional<double> std_of(const std::vector<double>& v) {
  if (v.size() < 2) return std::nullopt;
  const double m = *mean_of(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

std::optional<double> rms_of(const std::vector<double>& v) {
  if (v.empty()) return std::nullopt;
  double s = 0;
  for (double x : v) s += x * x;
  return std::sqrt(s / static_cast<double>(v.size()));
}

std::optional<double> percentile_of(std::vector<double> v, double p) {
  if (v.empty()) return std::nullopt;
  std::sort(v.begin(), v.end());
  const double h = (static_cast<double>(v.size()) - 1.0) * std::clamp(p, 0.0, 100.0) / 100.0;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (h - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

std::optional<double> ratio(std::size_t num, std::size_t den) {
  if (den == 0) return std::nullopt;
  return static_cast<double>(num) / static_cast<double>(den);
}

std::optional<double> average_precision(std::vector<std::pair<double, bool>> scored,
                                        std::size_t n_gt) {
  std::vector<ScoredRun> runs;
  for (const auto& [confidence, tp] : scored) add_scored(runs, confidence, tp);
  return average_precision_of_runs(std::move(runs), n_gt);
}

void add_scored(std::vector<ScoredRun>& runs, double confidence, bool true_positive) {
  if (!runs.empty() && runs.back().confidence == confidence &&
      runs.back().true_positive == true_positive && runs.back().count < UINT32_MAX) {
    ++runs.back().count;
    return;
  }
  runs.push_back({confidence, true_positive, 1});
}

std::optional<double> average_precision_of_runs(std::vector<ScoredRun> runs, std::size_t n_gt) {
  if (n_gt == 0) return std::nullopt;
  // Stable by confidence, as the detections one by one: a run's entries stay together.
  std::stable_sort(runs.begin(), runs.end(), [](const ScoredRun& a, const ScoredRun& b) {
    return a.confidence > b.confidence;
  });
  const auto precision = [](std::size_t tp, std::size_t fp) {
    return static_cast<double>(tp) / static_cast<double>(tp + fp);
  };
  // Precision envelope (the best precision at any recall >= r, all-point interpolation,
  // PASCAL VOC 2010+). Precision falls along a false-positive run and rises along a
  // true-positive run (monotone, also once rounded), so a run's best is at one of its ends.
  std::vector<double> best_from(runs.size() + 1, 0.0);  // best precision from run r on
  std::vector<std::size_t> tp_before(runs.size()), fp_before(runs.size());
  std::size_t tp = 0, fp = 0;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    tp_before[r] = tp;
    fp_before[r] = fp;
    (runs[r].true_positive ? tp : fp) += runs[r].count;
  }
  for (std::size_t r = runs.size(); r-- > 0;) {
    const double end = runs[r].true_positive ? precision(tp_before[r] + runs[r].count, fp_before[r])
                                             : precision(tp_before[r], fp_before[r] + 1);
    best_from[r] = std::max(end, best_from[r + 1]);
  }
  // Only true positives raise the recall; each adds its step times the envelope there.
  double ap = 0, last_r = 0;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    if (!runs[r].true_positive) continue;
    const double env = best_from[r];
    for (std::uint32_t k = 1; k <= runs[r].count; ++k) {
      const double rec = static_cast<double>(tp_before[r] + k) / static_cast<double>(n_gt);
      ap += (rec - last_r) * env;
      last_r = rec;
    }
  }
  return ap;
}

}  // namespace lb::eval
