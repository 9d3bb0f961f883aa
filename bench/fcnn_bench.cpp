// FCNN per-stage timing: features, inference, clustering, boxes, full vs compact, on a
// synthetic VLP-16-like frame (random weights: timing only). Run with --benchmark_filter.
#include <benchmark/benchmark.h>

#include <cmath>
#include <lb/detectors/fcnn_box.hpp>
#include <lb/detectors/fcnn_cluster.hpp>
#include <lb/detectors/fcnn_detector.hpp>
#include <map>
#include <random>

namespace {

// ~29k points: 16 rings over 360 degrees at 0.2 degrees, ranges 2..70 m.
std::vector<lb::LidarPoint> vlp16_like_frame() {
  std::mt19937_64 rng(123);
  std::uniform_real_distribution<float> range(2.0f, 70.0f), in(0.0f, 255.0f);
  std::vector<lb::LidarPoint> pts;
  for (int ring = 0; ring < 16; ++ring) {
    const double elev = (-15.0 + 2.0 * ring) * M_PI / 180.0;
    for (int a = 0; a < 1800; ++a) {
      const double az = a * 0.2 * M_PI / 180.0;
      const float r = range(rng);
      lb::LidarPoint p;
      p.x = static_cast<float>(r * std::cos(elev) * std::cos(az));
      p.y = static_cast<float>(r * std::cos(elev) * std::sin(az));
      p.z = static_cast<float>(std::max(-1.8, r * std::sin(elev)));
      p.intensity = in(rng);
      pts.push_back(p);
    }
  }
  return pts;
}

lb::FcnnConfig config_for(lb::FcnnVariant variant, int cells) {
  lb::FcnnConfig c;
  c.variant = variant;
  c.grid.cells = cells;
  c.threads = 2;
  return c;
}

lb::FcnnNet net_for(const lb::FcnnConfig& c) {
  const lb::FcnnArchitecture arch = lb::fcnn_architecture(c.variant, c.grid.channels);
  return lb::FcnnNet::build(arch, lb::random_fcnn_weights(arch, 1), c.backend);
}

// args: variant (0 full, 1 compact), grid cells.
void BM_FcnnStages(benchmark::State& state) {
  const auto variant = state.range(0) == 0 ? lb::FcnnVariant::kFull : lb::FcnnVariant::kCompact;
  const lb::FcnnConfig cfg = config_for(variant, static_cast<int>(state.range(1)));
  lb::FcnnDetector det(cfg, net_for(cfg));
  lb::LidarFrame frame;
  frame.points = vlp16_like_frame();
  det.detect(frame);  // warm-up: OpenCV allocates and packs weights on the first run
  std::map<std::string, double> total;
  for (auto _ : state) {
    const lb::DetectionResult r = det.detect(frame);
    for (const lb::StageTiming& t : r.timings) total[t.stage] += t.ms;
    benchmark::DoNotOptimize(r.obstacles.data());
  }
  for (const auto& [stage, ms] : total)
    state.counters[stage + "_ms"] = ms / static_cast<double>(state.iterations());
  state.SetLabel(std::string(lb::to_string(variant)) + " " + std::to_string(cfg.grid.cells));
}
BENCHMARK(BM_FcnnStages)
    ->Args({0, 672})
    ->Args({1, 672})
    ->Args({1, 512})
    ->Args({1, 384})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0)
    ->UseRealTime();

// Cluster2D alone at 672 with every cell an object cell pointing at itself (worst case).
void BM_Cluster2DAllCells(benchmark::State& state) {
  lb::FcnnMaps maps = lb::make_fcnn_maps(672, 672);
  std::fill(maps.data.begin(), maps.data.begin() + 672 * 672, 1.0f);
  std::fill(maps.data.begin() + 3 * 672 * 672, maps.data.begin() + 4 * 672 * 672, 1.0f);
  std::vector<int> point_cell(672 * 672);
  for (int i = 0; i < 672 * 672; ++i) point_cell[i] = i;
  std::vector<lb::LidarPoint> pts(point_cell.size());
  for (auto _ : state)
    benchmark::DoNotOptimize(lb::cluster2d(maps, point_cell, pts, 672 / 140.0, {}).size());
}
BENCHMARK(BM_Cluster2DAllCells)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
