// Simulation speed without detectors: the default scenario (SUMO via libsumo, the VLP-16
// emulator on the generated Monza world, RTK-GNSS on every vehicle, ground truth) through
// lb::run_scenario with its detectors list emptied and no report, cut to ARG simulated seconds.
// Counter sim_realtime_factor: simulated s per wall s of the tick loop (the net build and SUMO
// start excluded; sim_realtime_factor_with_setup includes them). Run on one core:
//   taskset -c 0 build/bin/sim_bench            (lidarbench bench pins it itself)
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <lb/runner/runner.hpp>
#include <lb/scenarios/scenario_yaml.hpp>
#include <string>

namespace {

void BM_SimNoDetectors(benchmark::State& state) {
  lb::ScenarioConfig cfg = lb::load_scenario_file(lb::default_scenario_path());
  cfg.detectors.clear();
  cfg.outputs.report = false;
  cfg.duration_s = static_cast<double>(state.range(0));
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / ("lb_sim_bench_" + std::to_string(::getpid()));
  lb::RunOptions opt;
  opt.out_dir = out;
  opt.progress = false;
  double sim_s = 0.0, loop_s = 0.0, total_s = 0.0;
  int frames = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const lb::RunSummary s = lb::run_scenario(cfg, opt);
    total_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    sim_s += s.sim_time_s;
    loop_s += s.wall_s;
    frames += s.lidar_frames;
  }
  std::filesystem::remove_all(out);
  state.counters["sim_realtime_factor"] = loop_s > 0.0 ? sim_s / loop_s : 0.0;
  state.counters["sim_realtime_factor_with_setup"] = total_s > 0.0 ? sim_s / total_s : 0.0;
  state.counters["sim_s"] = sim_s / static_cast<double>(state.iterations());
  state.counters["lidar_frames"] = frames / static_cast<double>(state.iterations());
}
// One run each (SUMO starts once per run); 20 s for --quick (filter /20/), 60 s otherwise.
BENCHMARK(BM_SimNoDetectors)
    ->Arg(20)
    ->Arg(60)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
