// The `lidarbench bench` report: Google Benchmark JSON parsing and figure extraction on small
// hand-written outputs with exact values (no benchmark is run here).
#include <gtest/gtest.h>

#include <lb/bench/bench_report.hpp>
#include <lb/core/error.hpp>
#include <nlohmann/json.hpp>

namespace {

// The shape Google Benchmark 1.7 writes: counters are flat numeric fields of each entry.
const char* kLidarJson = R"({
  "context": {"date": "2026-12-12T10:00:00+00:00", "num_cpus": 2, "mhz_per_cpu": 2400,
              "library_build_type": "release"},
  "benchmarks": [
    {"name": "BM_Vlp16Revolution/packet16_moving", "family_index": 0,
     "per_family_instance_index": 2, "run_name": "BM_Vlp16Revolution/packet16_moving",
     "run_type": "iteration", "repetitions": 1, "repetition_index": 0, "threads": 1,
     "iterations": 50, "real_time": 2.5, "cpu_time": 2.4, "time_unit": "ms",
     "points": 20000, "rays_per_s": 12000000.0},
    {"name": "BM_Vlp16Revolution/single_moving", "run_type": "iteration", "iterations": 20,
     "real_time": 6000000.0, "cpu_time": 5900000.0, "time_unit": "ns",
     "points": 20000, "rays_per_s": 5000000.0}
  ]})";

const char* kGeometricJson = R"({"benchmarks": [
    {"name": "BM_Geometric", "run_type": "iteration", "iterations": 400, "real_time": 2.0,
     "cpu_time": 2.0, "time_unit": "ms", "frame_hz": 500.0, "obstacles": 3,
     "cluster_ms": 0.5},
    {"name": "BM_GeometricLShape", "run_type": "iteration", "iterations": 300,
     "real_time": 2500.0, "cpu_time": 2500.0, "time_unit": "us", "frame_hz": 400.0},
    {"name": "BM_GeometricWorld", "run_type": "iteration", "iterations": 250, "real_time": 2.2,
     "cpu_time": 2.2, "time_unit": "ms", "frame_hz": 450.0},
    {"name": "BM_GeometricLShapeWorld", "run_type": "iteration", "iterations": 100,
     "real_time": 4.0, "cpu_time": 4.0, "time_unit": "ms", "frame_hz": 250.0},
    {"name": "BM_PclBaseline", "run_type": "iteration", "iterations": 20, "real_time": 0.04,
     "cpu_time": 0.04, "time_unit": "s", "frame_hz": 25.0},
    {"name": "BM_SideBySideRatio", "run_type": "iteration", "iterations": 18,
     "real_time": 45.0, "cpu_time": 45.0, "time_unit": "ms", "speedup_vs_pcl": 19.5}
  ]})";

// BM_FcnnStages/<variant>/<grid>/<backend>/<precision>: backend 1 (oneDNN) is the default.
const char* kFcnnJson = R"({"benchmarks": [
    {"name": "BM_FcnnStages/0/672/1/0/real_time", "run_type": "iteration", "iterations": 10,
     "real_time": 180.0, "cpu_time": 300.0, "time_unit": "ms", "label": "full 672 onednn fp32",
     "features_ms": 10.0, "inference_ms": 160.0, "cluster_ms": 10.0, "process_cpu": 340.0},
    {"name": "BM_FcnnStages/1/672/1/0/real_time", "run_type": "iteration", "iterations": 20,
     "real_time": 80.0, "cpu_time": 150.0, "time_unit": "ms", "label": "compact 672",
     "features_ms": 10.0, "inference_ms": 60.0, "cluster_ms": 10.0, "process_cpu": 155.0},
    {"name": "BM_FcnnStages/1/512/1/0/real_time", "run_type": "iteration", "iterations": 30,
     "real_time": 60.0, "cpu_time": 100.0, "time_unit": "ms", "label": "compact 512"},
    {"name": "BM_FcnnStages/1/384/1/0/real_time", "run_type": "iteration", "iterations": 40,
     "real_time": 40.0, "cpu_time": 70.0, "time_unit": "ms", "label": "compact 384"},
    {"name": "BM_FcnnStages/0/672/0/0/real_time", "run_type": "iteration", "iterations": 5,
     "real_time": 360.0, "cpu_time": 400.0, "time_unit": "ms", "label": "full 672 opencv"},
    {"name": "BM_FcnnStages/1/672/0/0/real_time", "run_type": "iteration", "iterations": 10,
     "real_time": 200.0, "cpu_time": 250.0, "time_unit": "ms", "label": "compact 672 opencv"},
    {"name": "BM_FcnnStages/0/672/1/1/real_time", "run_type": "iteration", "iterations": 10,
     "real_time": 120.0, "cpu_time": 200.0, "time_unit": "ms", "label": "full 672 bf16"},
    {"name": "BM_FcnnStages/1/672/1/1/real_time", "run_type": "iteration", "iterations": 10,
     "real_time": 50.0, "cpu_time": 90.0, "time_unit": "ms", "label": "compact 672 bf16"},
    {"name": "BM_FcnnStages/1/672/1/0/real_time_mean", "run_type": "aggregate",
     "real_time": 1.0, "cpu_time": 1.0, "time_unit": "ms"}
  ]})";

const char* kSimJson = R"({"benchmarks": [
    {"name": "BM_SimNoDetectors/20/iterations:1", "run_type": "iteration", "iterations": 1,
     "real_time": 4000.0, "cpu_time": 3900.0, "time_unit": "ms", "sim_realtime_factor": 5.0}
  ]})";

const lb::BenchFigure* figure(const lb::BenchFigures& f, const std::string& key) {
  for (const auto& g : f.figures)
    if (g.key == key) return &g;
  for (const auto& g : f.fcnn_stages)
    if (g.key == key) return &g;
  return nullptr;
}

// The run.json fields the bench reads: the simulated duration and the wall split.
const char* const kRunJson = R"({"status": "complete", "sim_time_s": 40.0, "wall_s": 12.0,
  "stage_wall_s": {"setup": 1.5, "traffic": 2.0, "lidar": 4.0, "gnss": 0.5,
                   "detectors": {"geometric": 3.0, "fcnn": 0.25}, "evaluation": 0.5,
                   "writing": 0.25}})";

lb::ScenarioRunCost run_cost(const std::string& scenario, double wall_s, double rss_mib) {
  lb::ScenarioRunCost c;
  c.scenario = scenario;
  c.wall_s = wall_s;
  c.peak_rss_mib = rss_mib;
  return c;
}

lb::BenchInputs all_inputs() {
  lb::BenchInputs in;
  in.lidar = lb::parse_benchmark_json(kLidarJson, "lidar_bench");
  in.geometric = lb::parse_benchmark_json(kGeometricJson, "geometric_bench");
  in.fcnn = lb::parse_benchmark_json(kFcnnJson, "fcnn_bench");
  in.sim = lb::parse_benchmark_json(kSimJson, "sim_bench");
  in.run = lb::with_run_info(run_cost("following", 12.5, 800.0), kRunJson, "run.json");
  return in;
}

TEST(BenchReport, ParsesEntriesCountersAndUnits) {
  const lb::BenchSuite s = lb::parse_benchmark_json(kLidarJson, "lidar_bench");
  EXPECT_EQ(s.num_cpus, 2);
  EXPECT_DOUBLE_EQ(s.mhz_per_cpu, 2400.0);
  ASSERT_EQ(s.entries.size(), 2u);
  const lb::BenchEntry& a = s.entries[0];
  EXPECT_EQ(a.name, "BM_Vlp16Revolution/packet16_moving");
  EXPECT_EQ(a.iterations, 50);
  EXPECT_DOUBLE_EQ(a.real_time_ms, 2.5);
  EXPECT_DOUBLE_EQ(a.cpu_time_ms, 2.4);
  // Only user counters: builtin numeric fields (family_index, threads, ...) are not counters.
  ASSERT_EQ(a.counters.size(), 2u);
  EXPECT_DOUBLE_EQ(a.counters.at("rays_per_s"), 12e6);
  EXPECT_DOUBLE_EQ(a.counters.at("points"), 20000.0);
  EXPECT_DOUBLE_EQ(s.entries[1].real_time_ms, 6.0);  // ns -> ms
}

TEST(BenchReport, FindMatchesWholeNameSegmentsAndSkipsAggregates) {
  const lb::BenchSuite g = lb::parse_benchmark_json(kGeometricJson, "g");
  const lb::BenchEntry* geo = lb::find_bench(g, "BM_Geometric");
  ASSERT_NE(geo, nullptr);
  EXPECT_EQ(geo->name, "BM_Geometric");  // not BM_GeometricLShape
  EXPECT_DOUBLE_EQ(lb::find_bench(g, "BM_GeometricLShape")->real_time_ms, 2.5);  // us -> ms
  EXPECT_DOUBLE_EQ(lb::find_bench(g, "BM_PclBaseline")->real_time_ms, 40.0);     // s -> ms
  EXPECT_EQ(lb::find_bench(g, "BM_Geo"), nullptr);
  const lb::BenchSuite f = lb::parse_benchmark_json(kFcnnJson, "f");
  const lb::BenchEntry* compact = lb::find_bench(f, "BM_FcnnStages/1/672/1/0");
  ASSERT_NE(compact, nullptr);
  EXPECT_EQ(compact->label, "compact 672");
  EXPECT_DOUBLE_EQ(compact->real_time_ms, 80.0);
}

TEST(BenchReport, ExtractsEveryHeadlineFigureExactly) {
  const lb::BenchFigures f = lb::extract_bench_figures(all_inputs());
  EXPECT_TRUE(f.missing.empty());
  const std::pair<const char*, double> expected[] = {{"lidar_mrays_per_s_per_core", 12.0},
                                                     {"lidar_single_ray_mrays_per_s_per_core", 5.0},
                                                     {"lidar_packet_vs_single_ratio", 2.4},
                                                     {"lidar_revolution_ms", 2.4},
                                                     {"geometric_hz", 500.0},
                                                     {"geometric_lshape_hz", 400.0},
                                                     {"geometric_world_hz", 450.0},
                                                     {"geometric_lshape_world_hz", 250.0},
                                                     {"pcl_euclidean_baseline_hz", 25.0},
                                                     {"geometric_vs_pcl_ratio", 20.0},
                                                     {"geometric_vs_pcl_same_process_ratio", 19.5},
                                                     {"fcnn_full_ms", 180.0},
                                                     {"fcnn_compact_ms", 80.0},
                                                     {"fcnn_full_672_ms", 180.0},
                                                     {"fcnn_compact_672_ms", 80.0},
                                                     {"fcnn_compact_512_ms", 60.0},
                                                     {"fcnn_compact_384_ms", 40.0},
                                                     {"fcnn_opencv_full_672_ms", 360.0},
                                                     {"fcnn_opencv_compact_672_ms", 200.0},
                                                     {"fcnn_onednn_full_672_ms", 180.0},
                                                     {"fcnn_onednn_compact_672_ms", 80.0},
                                                     {"fcnn_onednn_bf16_full_672_ms", 120.0},
                                                     {"fcnn_onednn_bf16_compact_672_ms", 50.0},
                                                     {"fcnn_full_onednn_speedup_vs_opencv", 2.0},
                                                     {"fcnn_compact_onednn_speedup_vs_opencv", 2.5},
                                                     {"fcnn_compact_main_thread_cpu_ms", 150.0},
                                                     {"fcnn_compact_process_cpu_ms", 155.0},
                                                     {"fcnn_full_process_cpu_ms", 340.0},
                                                     {"fcnn_full_inference_ms", 160.0},
                                                     {"fcnn_compact_inference_ms", 60.0},
                                                     {"sim_realtime_factor", 5.0},
                                                     {"run_default_s", 12.5},
                                                     {"run_default_sim_s", 40.0},
                                                     {"peak_rss_mib", 800.0}};
  for (const auto& [key, value] : expected) {
    const lb::BenchFigure* g = figure(f, key);
    ASSERT_NE(g, nullptr) << key;
    EXPECT_DOUBLE_EQ(g->value, value) << key;
  }
  EXPECT_EQ(f.fcnn_stages.size(), 10u);  // (2 CPU times + 3 stages) x 2 variants
}

TEST(BenchReport, TargetsAreJudged) {
  const lb::BenchFigures f = lb::extract_bench_figures(all_inputs());
  EXPECT_FALSE(*figure(f, "lidar_mrays_per_s_per_core")->met);  // 12 < 20
  EXPECT_FALSE(*figure(f, "lidar_revolution_ms")->met);         // 2.4 ms CPU > 1.5
  EXPECT_TRUE(*figure(f, "geometric_hz")->met);                 // 500 >= 500
  EXPECT_FALSE(*figure(f, "geometric_world_hz")->met);          // 450 < 500 on world frames
  EXPECT_TRUE(*figure(f, "geometric_vs_pcl_ratio")->met);       // 20 >= 6
  EXPECT_TRUE(*figure(f, "fcnn_compact_ms")->met);              // 80 <= 100
  EXPECT_TRUE(*figure(f, "run_default_s")->met);
  EXPECT_TRUE(*figure(f, "peak_rss_mib")->met);
  EXPECT_FALSE(figure(f, "fcnn_full_ms")->met.has_value());  // no target
  EXPECT_TRUE(*figure(f, "fcnn_full_672_ms")->met);          // 180 <= 250
  EXPECT_EQ(figure(f, "fcnn_full_672_ms")->target, "<= 250");
  const std::string table = lb::format_bench_table(f);
  EXPECT_NE(table.find("geometric_vs_pcl_ratio"), std::string::npos);
  EXPECT_NE(table.find("NO"), std::string::npos);
}

TEST(BenchReport, DefaultRunSplitAndRealTimeTarget) {
  const lb::BenchFigures f = lb::extract_bench_figures(all_inputs());
  std::map<std::string, double> split;
  for (const lb::BenchFigure& g : f.run_stages) split[g.key] = g.value;
  const std::map<std::string, double> expected = {
      {"setup", 1.5},      {"traffic", 2.0},        {"lidar", 4.0},
      {"gnss", 0.5},       {"detector:fcnn", 0.25}, {"detector:geometric", 3.0},
      {"evaluation", 0.5}, {"writing", 0.25}};
  EXPECT_EQ(split, expected);
  EXPECT_EQ(figure(f, "run_default_s")->target, "<= 40");  // faster than real time
  EXPECT_NE(lb::format_bench_table(f).find("Default run wall split:"), std::string::npos);
  const auto j = nlohmann::json::parse(lb::bench_figures_json(f, {}));
  EXPECT_DOUBLE_EQ(j.at("run_default_stage_s").at("detector:geometric").get<double>(), 3.0);
  EXPECT_DOUBLE_EQ(j.at("run_default_sim_s").get<double>(), 40.0);
  // Slower than real time is not met.
  lb::BenchInputs slow = all_inputs();
  slow.run->wall_s = 41.0;
  EXPECT_FALSE(*figure(lb::extract_bench_figures(slow), "run_default_s")->met);
  // A run.json of an older run (no split) leaves the split empty; no run.json object throws.
  const lb::ScenarioRunCost old_run =
      lb::with_run_info(run_cost("following", 1.0, 1.0), R"({"sim_time_s": 3})", "run.json");
  EXPECT_TRUE(old_run.stage_s.empty());
  EXPECT_DOUBLE_EQ(*old_run.sim_s, 3.0);
  EXPECT_THROW(lb::with_run_info({}, "[1]", "run.json"), lb::RuntimeError);
  EXPECT_THROW(lb::with_run_info({}, "", "run.json"), lb::RuntimeError);
}

TEST(BenchReport, JsonHasNumericKeysAndExtras) {
  const lb::BenchFigures f = lb::extract_bench_figures(all_inputs());
  const auto j =
      nlohmann::json::parse(lb::bench_figures_json(f, {{"run_default_scenario", "following"}}));
  EXPECT_DOUBLE_EQ(j.at("geometric_hz").get<double>(), 500.0);
  EXPECT_DOUBLE_EQ(j.at("sim_realtime_factor").get<double>(), 5.0);
  EXPECT_EQ(j.at("run_default_scenario").get<std::string>(), "following");
  EXPECT_FALSE(j.at("targets").at("lidar_mrays_per_s_per_core").at("met").get<bool>());
}

TEST(BenchReport, AbsentSuitesAndErrorsAreMissingNotZero) {
  lb::BenchInputs in;
  in.geometric = lb::parse_benchmark_json(
      R"({"benchmarks": [{"name": "BM_Geometric", "run_type": "iteration",
          "error_occurred": true, "error_message": "no frames", "iterations": 0,
          "real_time": 0, "cpu_time": 0, "time_unit": "ms"}]})",
      "g");
  const lb::BenchFigures f = lb::extract_bench_figures(in);
  EXPECT_TRUE(f.figures.empty());
  EXPECT_EQ(figure(f, "geometric_hz"), nullptr);
  EXPECT_EQ(f.missing.size(), 29u);  // every headline figure (14 of the FCNN), no FCNN stages
  const lb::BenchSuite empty = lb::parse_benchmark_json(R"({"benchmarks": []})", "e");
  EXPECT_TRUE(empty.entries.empty());
}

TEST(BenchReport, MalformedJsonNamesTheSource) {
  try {
    lb::parse_benchmark_json("{not json", "geometric_bench");
    FAIL() << "no throw";
  } catch (const lb::RuntimeError& e) {
    EXPECT_NE(std::string(e.what()).find("geometric_bench"), std::string::npos);
  }
  EXPECT_THROW(lb::parse_benchmark_json(R"({"context": {}})", "x"), lb::RuntimeError);
  EXPECT_THROW(
      lb::parse_benchmark_json(R"({"benchmarks": [{"name": "a", "time_unit": "min"}]})", "x"),
      lb::RuntimeError);
}

}  // namespace
