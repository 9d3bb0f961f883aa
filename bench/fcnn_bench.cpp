// FCNN per-stage timing: features, inference, clustering, boxes, full vs compact, OpenCV DNN vs
// oneDNN, fp32 vs bf16, on a synthetic VLP-16-like frame (random weights: timing only). Run
// with --benchmark_filter.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <ctime>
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

// args: variant (0 full, 1 compact), grid cells, backend (0 opencv, 1 onednn), precision
// (0 fp32, 1 bf16).
lb::FcnnConfig config_for(const benchmark::State& state) {
  lb::FcnnConfig c;
  c.variant = state.range(0) == 0 ? lb::FcnnVariant::kFull : lb::FcnnVariant::kCompact;
  c.grid.cells = static_cast<int>(state.range(1));
  c.backend = state.range(2) == 0 ? lb::FcnnBackend::kOpenCvCpu : lb::FcnnBackend::kOneDnn;
  c.precision = state.range(3) == 0 ? lb::FcnnPrecision::kFp32 : lb::FcnnPrecision::kBf16;
  // 2 threads: the figures are defined on 2 cores. LB_FCNN_BENCH_THREADS=1 gives one thread's
  // CPU time per frame, a measure of the work that OpenMP's spin-waiting on a shared machine
  // does not inflate.
  const char* threads = std::getenv("LB_FCNN_BENCH_THREADS");
  c.threads = threads ? std::atoi(threads) : 2;
  return c;
}

lb::FcnnNet net_for(const lb::FcnnConfig& c) {
  const lb::FcnnArchitecture arch = lb::fcnn_architecture(c.variant, c.grid.channels);
  return lb::FcnnNet::build(arch, lb::random_fcnn_weights(arch, 1), c.backend, c.precision);
}

double process_cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

void BM_FcnnStages(benchmark::State& state) {
  const lb::FcnnConfig cfg = config_for(state);
  if (!lb::fcnn_precision_available(cfg.precision)) {
    state.SkipWithError("precision unavailable on this CPU");
    return;
  }
  lb::FcnnDetector det(cfg, net_for(cfg));
  lb::LidarFrame frame;
  frame.points = vlp16_like_frame();
  det.detect(frame);  // warm-up: the libraries allocate and pack weights on the first run
  std::map<std::string, double> total;
  const double cpu0 = process_cpu_ms();
  for (auto _ : state) {
    const lb::DetectionResult r = det.detect(frame);
    for (const lb::StageTiming& t : r.timings) total[t.stage] += t.ms;
    benchmark::DoNotOptimize(r.obstacles.data());
  }
  const double n = static_cast<double>(state.iterations());
  for (const auto& [stage, ms] : total) state.counters[stage + "_ms"] = ms / n;
  // Every thread's CPU time (cpu_time is the main thread's only), per frame.
  state.counters["process_cpu"] = (process_cpu_ms() - cpu0) / n;
  state.SetLabel(std::string(lb::to_string(cfg.variant)) + " " + std::to_string(cfg.grid.cells) +
                 " " + lb::to_string(cfg.backend) + " " + lb::to_string(cfg.precision));
}
// The default backend's rows first (lidarbench bench reads them), then the other backend and
// bf16 at 672.
BENCHMARK(BM_FcnnStages)
    ->Args({0, 672, 1, 0})
    ->Args({1, 672, 1, 0})
    ->Args({1, 512, 1, 0})
    ->Args({1, 384, 1, 0})
    ->Args({0, 672, 0, 0})
    ->Args({1, 672, 0, 0})
    ->Args({0, 672, 1, 1})
    ->Args({1, 672, 1, 1})
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0)
    ->UseRealTime();

// The decoding (sigmoids, mask) at 672 over +-70 m on the VLP-16-like frame: arg 0 every cell,
// arg 1 the confidence and class sigmoids in non-empty cells only (the detector's default);
// run in one process so that their ratio holds on a loaded machine.
void BM_FcnnDecode(benchmark::State& state) {
  lb::FcnnGridConfig g;
  g.cells = 672;
  g.range_m = 70.0;
  const lb::FcnnFeatures f = lb::fcnn_features(vlp16_like_frame(), g);
  lb::FcnnRawOutput raw;
  raw.rows = raw.cols = 672;
  raw.data.resize(static_cast<std::size_t>(lb::kFcnnOutputChannels) * 672 * 672);
  for (std::size_t i = 0; i < raw.data.size(); ++i)
    raw.data[i] = static_cast<float>(4.0 * std::sin(0.001 * static_cast<double>(i)));
  const auto cells =
      state.range(0) == 0 ? lb::FcnnDecodeCells::kAll : lb::FcnnDecodeCells::kNonEmpty;
  lb::FcnnMaps maps;
  for (auto _ : state) {
    lb::decode_fcnn_output(raw, f, maps, cells);
    benchmark::DoNotOptimize(maps.data.data());
  }
}
BENCHMARK(BM_FcnnDecode)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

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
