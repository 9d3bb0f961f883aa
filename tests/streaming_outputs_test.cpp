// Per-frame outputs streamed as frames come (docs/reliability.md, "Soak"): per_frame.csv from a
// PerFrameCsvWriter must be byte-identical to per_frame_csv() of all the rows at once, and the
// Evaluator must hand its rows over (keeping none) while its metrics stay those of every frame;
// the run-length average precision must equal, bit for bit, the one over every detection.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <lb/eval/metrics.hpp>
#include <lb/eval/metrics_stats.hpp>
#include <lb/eval/results.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

using lb::eval::EvalFrame;
using lb::eval::Evaluator;
using lb::eval::FrameRow;

namespace {

std::filesystem::path temp_file(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("lb_streaming_" + std::to_string(::getpid()) + "_" + name);
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Frame i: the target 10 + i m ahead, the detector 1 m short on even frames, nothing on odd.
EvalFrame frame(std::uint64_t i) {
  EvalFrame f;
  f.frame = i;
  f.t_s = 0.1 * static_cast<double>(i);
  f.phase = i < 2 ? "following" : "overtaking";
  lb::eval::GtObject g;
  g.actor_id = 2;
  g.is_target = true;
  g.n_points = 50;
  g.box_sensor.centre = {10.0 + static_cast<double>(i), 0.5, 0.75};
  g.box_sensor.length_m = 4.5;
  g.box_sensor.width_m = 1.8;
  f.gt = {g};
  f.rtk_target_xy = Eigen::Vector2d(10.0 + static_cast<double>(i), 0.55);
  lb::eval::DetectorFrame& d = f.detections["geometric"];
  d.frame_ms = 1.5 + static_cast<double>(i);
  if (i % 2 == 0) {
    lb::Obstacle o;
    o.id = 7;
    o.centre = {9.0 + static_cast<double>(i), 0.5, 0.7};
    o.length_m = 4.0;
    o.width_m = 2.0;
    d.obstacles = {o};
  }
  return f;
}

// Average precision over every detection, as the evaluation computed it before the runs: the
// reference the compact form must reproduce exactly.
double reference_ap(std::vector<std::pair<double, bool>> scored, std::size_t n_gt) {
  std::stable_sort(scored.begin(), scored.end(),
                   [](const auto& a, const auto& b) { return a.first > b.first; });
  std::vector<double> prec, rec;
  std::size_t tp = 0, fp = 0;
  for (const auto& s : scored) {
    (s.second ? tp : fp)++;
    prec.push_back(static_cast<double>(tp) / static_cast<double>(tp + fp));
    rec.push_back(static_cast<double>(tp) / static_cast<double>(n_gt));
  }
  for (std::size_t i = prec.size(); i-- > 1;) prec[i - 1] = std::max(prec[i - 1], prec[i]);
  double ap = 0, last_r = 0;
  for (std::size_t i = 0; i < prec.size(); ++i) {
    ap += (rec[i] - last_r) * prec[i];
    last_r = rec[i];
  }
  return ap;
}

}  // namespace

TEST(Streaming, RunLengthApEqualsTheApOfEveryDetection) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 300; ++trial) {
    // Few distinct confidences (the geometric detector: 0.5, 1.0) or many (the FCNN's).
    const bool few = trial % 2 == 0;
    std::uniform_int_distribution<int> level(1, 2);
    std::uniform_real_distribution<double> any(0.0, 1.0);
    std::bernoulli_distribution is_tp(trial % 3 == 0 ? 0.02 : 0.4);
    const std::size_t n = static_cast<std::size_t>(trial) * 7;
    std::vector<std::pair<double, bool>> scored;
    std::vector<lb::eval::ScoredRun> runs;
    std::size_t tps = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double c = few ? 0.5 * level(rng) : any(rng);
      const bool tp = is_tp(rng);
      tps += tp ? 1 : 0;
      scored.emplace_back(c, tp);
      lb::eval::add_scored(runs, c, tp);
    }
    const std::size_t n_gt = tps + trial % 5;
    if (n_gt == 0) continue;
    const double want = reference_ap(scored, n_gt);
    EXPECT_EQ(*lb::eval::average_precision_of_runs(runs, n_gt), want) << "trial " << trial;
    EXPECT_EQ(*lb::eval::average_precision(scored, n_gt), want) << "trial " << trial;
  }
  // A long run's many false positives at one confidence: a few runs, not one per detection.
  std::vector<lb::eval::ScoredRun> runs;
  for (int i = 0; i < 1000; ++i) lb::eval::add_scored(runs, 1.0, i % 300 == 299);
  EXPECT_EQ(runs.size(), 7u);
  EXPECT_EQ(runs[0].count, 299u);
  EXPECT_FALSE(lb::eval::average_precision_of_runs({}, 0).has_value());
  EXPECT_EQ(*lb::eval::average_precision_of_runs({}, 3), 0.0);
}

TEST(Streaming, PerFrameCsvWriterMatchesTheWholeFile) {
  Evaluator kept, streamed;
  const auto file = temp_file("per_frame.csv");
  std::vector<FrameRow> all;
  {
    lb::eval::PerFrameCsvWriter w(file);
    for (std::uint64_t i = 0; i < 5; ++i) {
      kept.add(frame(i));
      streamed.add(frame(i));
      for (const FrameRow& r : streamed.take_rows()) w.append(r);
      EXPECT_TRUE(streamed.rows().empty()) << "rows handed over, none kept";
    }
    EXPECT_FALSE(std::filesystem::exists(file)) << "only a temporary before commit";
    w.commit();
  }
  ASSERT_EQ(kept.rows().size(), 5u);
  EXPECT_EQ(slurp(file), lb::eval::per_frame_csv(kept.rows()));
  EXPECT_EQ(lb::eval::read_per_frame_csv(file).size(), 5u);
  // Taking the rows does not change the metrics: they are of every frame added.
  EXPECT_EQ(lb::eval::to_json(streamed.metrics()).dump(), lb::eval::to_json(kept.metrics()).dump());
  EXPECT_EQ(streamed.metrics().detectors.at("geometric").exact.target.detected, 3u);
  std::filesystem::remove(file);
}

TEST(Streaming, EmptyRunGivesTheHeaderOnly) {
  const auto file = temp_file("empty.csv");
  {
    lb::eval::PerFrameCsvWriter w(file);
    w.commit();
  }
  EXPECT_EQ(slurp(file), lb::eval::per_frame_csv({}));
  EXPECT_TRUE(lb::eval::read_per_frame_csv(file).empty());
  Evaluator ev;
  EXPECT_TRUE(ev.take_rows().empty());
  std::filesystem::remove(file);
}

TEST(Streaming, UncommittedWriterLeavesNothing) {
  const auto file = temp_file("dropped.csv");
  {
    lb::eval::PerFrameCsvWriter w(file);
    Evaluator ev;
    ev.add(frame(0));
    for (const FrameRow& r : ev.take_rows()) w.append(r);
  }
  EXPECT_FALSE(std::filesystem::exists(file));
  for (const auto& e : std::filesystem::directory_iterator(file.parent_path()))
    EXPECT_EQ(e.path().filename().string().find(file.filename().string()), std::string::npos)
        << "temporary left: " << e.path();
}
