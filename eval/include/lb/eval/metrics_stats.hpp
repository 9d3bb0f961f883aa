#pragma once
// Summary statistics used by the metrics: mean, standard deviation, percentiles, average
// precision. Each returns std::nullopt when there is no data (null in results.json).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

namespace lb::eval {

std::optional<double> mean_of(const std::vector<double>& v);

// Sample standard deviation (n - 1 in the denominator); nullopt for fewer than 2 values.
std::optional<double> std_of(const std::vector<double>& v);

// Root mean square; nullopt when empty.
std::optional<double> rms_of(const std::vector<double>& v);

// Percentile p in [0, 100] with linear interpolation between order statistics (the "type 7"
// definition of Hyndman & Fan, numpy's default); nullopt when empty.
std::optional<double> percentile_of(std::vector<double> v, double p);

// num / den, nullopt when den == 0.
std::optional<double> ratio(std::size_t num, std::size_t den);

// Average precision from (confidence, is_true_positive) pairs of every detection and the number
// of ground-truth objects: area under the precision-recall curve with the precision envelope
// (all-point interpolation, PASCAL VOC 2010+). nullopt when n_gt == 0.
std::optional<double> average_precision(std::vector<std::pair<double, bool>> scored,
                                        std::size_t n_gt);

// The same detections kept compactly, in the order they were scored, as runs of consecutive
// equal (confidence, outcome): the geometric detector's two confidence values turn a long
// run's many false positives into a few runs, so a soak keeps no per-detection record.
struct ScoredRun {
  double confidence = 0;
  bool true_positive = false;
  std::uint32_t count = 0;
};
void add_scored(std::vector<ScoredRun>& runs, double confidence, bool true_positive);

// average_precision() of the expanded detections, to the last bit (docs/reliability.md, soak).
std::optional<double> average_precision_of_runs(std::vector<ScoredRun> runs, std::size_t n_gt);

}  // namespace lb::eval
