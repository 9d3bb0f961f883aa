// Soak (issue 11 item 7; docs/reliability.md, "Determinism, resume, failures, soak"): the full
// lap scenario (scenarios/full_lap.yaml) lapped over and over for LB_SOAK_SIM_S simulated
// seconds (default 20,000) through lb::run_scenario, with the LiDAR at 1 Hz on a sparse beam
// pattern (360 columns x 16 lasers per revolution) and the geometric detector, sampling the
// process's VmRSS / VmHWM (/proc/self/status) every 100 simulated seconds.
// Flat: the mean RSS of the last quarter of the samples within 5 % of the first quarter's,
// after a warm-up of 1,000 simulated seconds. Counters: rss_first_quarter_mib,
// rss_last_quarter_mib, rss_growth_pct, vmhwm_mib, flat (1/0), sim_s, frames.
// Long (minutes): never part of `lidarbench bench`. LB_SOAK_CSV=FILE writes the samples;
// LB_SOAK_NO_DETECTOR=1 runs without the detector (to attribute a growth).
//   build/bin/soak_bench   (results and what grew: docs/reliability.md, "Soak")
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <lb/core/atomic_file.hpp>
#include <lb/runner/runner.hpp>
#include <lb/scenarios/scenario_yaml.hpp>
#include <numeric>
#include <string>
#include <vector>

namespace {

constexpr double kSampleEvery_s = 100.0;  // [sim s]
constexpr double kWarmUp_s = 1000.0;      // [sim s]

struct RssSample {
  double t_s;
  double rss_mib, hwm_mib;
};

// VmRSS or VmHWM of this process [MiB].
double status_mib(const char* key) {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind(key, 0) == 0) return std::atof(line.c_str() + std::string(key).size()) / 1024.0;
  return 0.0;
}

double mean_rss(const std::vector<RssSample>& v, size_t from, size_t to) {
  double sum = 0.0;
  for (size_t i = from; i < to; ++i) sum += v[i].rss_mib;
  return to > from ? sum / static_cast<double>(to - from) : 0.0;
}

lb::ScenarioConfig soak_config(double sim_s) {
  lb::ScenarioConfig cfg =
      lb::load_scenario_file(std::string(LB_SOURCE_DIR) + "/scenarios/full_lap.yaml");
  cfg.duration_s = sim_s;
  cfg.lidar_enabled = true;
  cfg.lidar.spec.rotation_hz_min = 0.5;
  cfg.lidar.rotation_hz = 1.0;
  cfg.lidar.spec.sequences_per_revolution = 360;  // sparse: one column per degree
  cfg.detectors = {{"geometric", "", {}}};
  if (std::getenv("LB_SOAK_NO_DETECTOR")) cfg.detectors.clear();  // for attributing growth
  cfg.outputs.frames = lb::FrameFormat::kNone;
  cfg.outputs.report = false;
  return cfg;
}

void BM_Soak(benchmark::State& state) {
  const char* env = std::getenv("LB_SOAK_SIM_S");
  const double sim_s = env ? std::atof(env) : 20000.0;
  const lb::ScenarioConfig cfg = soak_config(sim_s);
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / ("lb_soak_" + std::to_string(::getpid()));
  std::vector<RssSample> samples;
  lb::RunOptions opt;
  opt.out_dir = out;
  opt.progress = false;
  opt.checkpoint_frames = 200;
  double next_s = 0.0;
  opt.on_tick = [&](double t_s) {
    if (t_s + 1e-9 < next_s) return;
    samples.push_back({t_s, status_mib("VmRSS:"), status_mib("VmHWM:")});
    next_s += kSampleEvery_s;
  };
  lb::RunSummary s;
  for (auto _ : state) s = lb::run_scenario(cfg, opt);
  std::filesystem::remove_all(out);
  size_t first = 0;
  while (first < samples.size() && samples[first].t_s < kWarmUp_s) ++first;
  const size_t quarter = (samples.size() - first) / 4;
  const double a = mean_rss(samples, first, first + quarter);
  const double b = mean_rss(samples, samples.size() - quarter, samples.size());
  const double growth = a > 0 ? 100.0 * (b - a) / a : 0.0;
  state.counters["rss_first_quarter_mib"] = a;
  state.counters["rss_last_quarter_mib"] = b;
  state.counters["rss_growth_pct"] = growth;
  state.counters["vmhwm_mib"] = samples.empty() ? 0.0 : samples.back().hwm_mib;
  state.counters["flat"] = quarter > 0 && std::abs(growth) <= 5.0 ? 1.0 : 0.0;
  state.counters["sim_s"] = s.sim_time_s;
  state.counters["frames"] = s.lidar_frames;
  state.counters["collisions"] = static_cast<double>(s.collisions);
  if (const char* csv = std::getenv("LB_SOAK_CSV")) {
    std::string text = "t_s,vmrss_mib,vmhwm_mib\n";
    char row[96];
    for (const RssSample& r : samples) {
      std::snprintf(row, sizeof row, "%.1f,%.2f,%.2f\n", r.t_s, r.rss_mib, r.hwm_mib);
      text += row;
    }
    lb::write_file_atomic(csv, text);
  }
}
BENCHMARK(BM_Soak)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
