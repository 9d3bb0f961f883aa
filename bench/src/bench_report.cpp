// Google Benchmark JSON -> the figures of docs/performance.md. The benchmark names used here
// are those registered in bench/*_bench.cpp; a renamed benchmark shows up in `missing`.
#include <cmath>
#include <cstdio>
#include <lb/bench/bench_report.hpp>
#include <lb/core/error.hpp>
#include <lb/detectors/fcnn_config.hpp>
#include <nlohmann/json.hpp>
#include <set>

namespace lb {
namespace {

using nlohmann::json;

// bench/fcnn_bench.cpp's backend argument of the default backend (FcnnConfig::backend).
const char* const kFcnnDefaultBackendIndex =
    FcnnConfig{}.backend == FcnnBackend::kOneDnn ? "1" : "0";

double to_ms(double t, const std::string& unit, const std::string& source) {
  if (unit == "ns") return t * 1e-6;
  if (unit == "us") return t * 1e-3;
  if (unit == "ms") return t;
  if (unit == "s") return t * 1e3;
  throw RuntimeError(source + ": unknown benchmark time_unit '" + unit + "'");
}

// Fields Google Benchmark writes itself; every other numeric field is a user counter.
const std::set<std::string>& builtin_fields() {
  static const std::set<std::string> s = {"name",
                                          "family_index",
                                          "per_family_instance_index",
                                          "run_name",
                                          "run_type",
                                          "repetitions",
                                          "repetition_index",
                                          "threads",
                                          "iterations",
                                          "real_time",
                                          "cpu_time",
                                          "time_unit",
                                          "label",
                                          "error_occurred",
                                          "error_message",
                                          "aggregate_name",
                                          "aggregate_unit",
                                          "big_o",
                                          "rms",
                                          "complexity_n"};
  return s;
}

BenchEntry parse_entry(const json& b, const std::string& source) {
  BenchEntry e;
  e.name = b.value("name", std::string());
  e.run_type = b.value("run_type", std::string("iteration"));
  e.iterations = b.value("iterations", std::int64_t{0});
  const std::string unit = b.value("time_unit", std::string("ns"));
  e.real_time_ms = to_ms(b.value("real_time", 0.0), unit, source);
  e.cpu_time_ms = to_ms(b.value("cpu_time", 0.0), unit, source);
  e.label = b.value("label", std::string());
  if (b.value("error_occurred", false))
    e.error_message = b.value("error_message", std::string("error"));
  for (const auto& [k, v] : b.items())
    if (v.is_number() && !builtin_fields().count(k)) e.counters[k] = v.get<double>();
  return e;
}

// Adds a figure, or records it as missing when the value is absent or not finite.
struct FigureSink {
  BenchFigures& out;
  void add(std::vector<BenchFigure>& to, BenchFigure f, std::optional<double> v) {
    if (!v || !std::isfinite(*v)) {
      out.missing.push_back(f.key);
      return;
    }
    f.value = *v;
    to.push_back(std::move(f));
  }
};

std::optional<double> counter(const BenchSuite& s, const std::string& name,
                              const std::string& key) {
  const BenchEntry* e = find_bench(s, name);
  if (!e || !e->error_message.empty()) return std::nullopt;
  const auto it = e->counters.find(key);
  if (it == e->counters.end()) return std::nullopt;
  return it->second;
}

std::optional<double> real_ms(const BenchSuite& s, const std::string& name) {
  const BenchEntry* e = find_bench(s, name);
  if (!e || !e->error_message.empty()) return std::nullopt;
  return e->real_time_ms;
}

std::optional<double> cpu_ms(const BenchSuite& s, const std::string& name) {
  const BenchEntry* e = find_bench(s, name);
  if (!e || !e->error_message.empty()) return std::nullopt;
  return e->cpu_time_ms;
}

std::optional<double> scaled(std::optional<double> v, double k) {
  return v ? std::optional<double>(*v * k) : std::nullopt;
}

std::optional<double> ratio(std::optional<double> a, std::optional<double> b) {
  return a && b && *b > 0.0 ? std::optional<double>(*a / *b) : std::nullopt;
}

BenchFigure fig(std::string key, std::string unit, std::string what) {
  BenchFigure f;
  f.key = std::move(key);
  f.unit = std::move(unit);
  f.what = std::move(what);
  return f;
}

// A figure with a target: at least `lo` (or at most `hi` when `at_most`).
BenchFigure target(BenchFigure f, double bound, bool at_most, std::optional<double> v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%s %g", at_most ? "<=" : ">=", bound);
  f.target = buf;
  if (v) f.met = at_most ? *v <= bound : *v >= bound;
  return f;
}

void lidar_figures(const BenchSuite& s, FigureSink& k) {
  const std::string packet = "BM_Vlp16Revolution/packet16_moving";
  const std::string single = "BM_Vlp16Revolution/single_moving";
  const auto mrays = scaled(counter(s, packet, "rays_per_s"), 1e-6);
  const auto single_mrays = scaled(counter(s, single, "rays_per_s"), 1e-6);
  auto& v = k.out.figures;
  k.add(v,
        target(fig("lidar_mrays_per_s_per_core", "Mray/s", "LiDAR 16-wide packets, moving"), 20.0,
               false, mrays),
        mrays);
  k.add(v, fig("lidar_single_ray_mrays_per_s_per_core", "Mray/s", "LiDAR rtcIntersect1 per ray"),
        single_mrays);
  k.add(v, fig("lidar_packet_vs_single_ratio", "x", "packets / single rays"),
        ratio(mrays, single_mrays));
  // Issue 4's figure: one 10 Hz VLP-16 revolution in under 1.5 ms on one core (CPU time of the
  // pinned single-core benchmark, so other load on the machine does not inflate it).
  const auto rev = cpu_ms(s, packet);
  k.add(v,
        target(fig("lidar_revolution_ms", "ms", "one 10 Hz revolution, motion interp., CPU"), 1.5,
               true, rev),
        rev);
}

void geometric_figures(const BenchSuite& s, FigureSink& k) {
  const auto geo = counter(s, "BM_Geometric", "frame_hz");
  const auto lshape = counter(s, "BM_GeometricLShape", "frame_hz");
  const auto pcl = counter(s, "BM_PclBaseline", "frame_hz");
  const auto same = counter(s, "BM_SideBySideRatio", "speedup_vs_pcl");
  auto& v = k.out.figures;
  // Targets of issue 20 (500 Hz; 6x the PCL baseline in the same run).
  k.add(v, target(fig("geometric_hz", "Hz", "geometric detector"), 500.0, false, geo), geo);
  k.add(v, fig("geometric_lshape_hz", "Hz", "geometric + L-shape fit"), lshape);
  k.add(v, fig("pcl_euclidean_baseline_hz", "Hz", "PCL voxel+RANSAC+Euclidean"), pcl);
  const auto r = ratio(geo, pcl);
  k.add(v, target(fig("geometric_vs_pcl_ratio", "x", "geometric / PCL baseline"), 6.0, false, r),
        r);
  k.add(v, fig("geometric_vs_pcl_same_process_ratio", "x", "same, alternating per frame"), same);
  // The same detectors on ray-cast frames of the generated Monza world along the paper's route
  // (issue 25: the default run's clutter); issue 20's 500 Hz holds there too.
  const auto geo_world = counter(s, "BM_GeometricWorld", "frame_hz");
  k.add(v,
        target(fig("geometric_world_hz", "Hz", "geometric, Monza world frames"), 500.0, false,
               geo_world),
        geo_world);
  k.add(v, fig("geometric_lshape_world_hz", "Hz", "geometric + L-shape, Monza world frames"),
        counter(s, "BM_GeometricLShapeWorld", "frame_hz"));
}

// Whole-frame wall time per variant, grid, backend and precision (bench/fcnn_bench.cpp's
// BM_FcnnStages/<variant>/<grid>/<backend>/<precision>, backend 0 OpenCV, 1 oneDNN); the stage
// split, the main thread's and the process's CPU time for the default backend at 672; oneDNN
// against OpenCV from the same run.
void fcnn_figures(const BenchSuite& s, FigureSink& k) {
  struct Variant {
    std::string key;
    std::string bench;
    std::optional<double> at_most;  // target [ms]
    bool split;
  };
  const std::string def = kFcnnDefaultBackendIndex;
  const Variant variants[] = {
      {"full_672", "BM_FcnnStages/0/672/" + def + "/0", 250.0, false},
      {"compact_672", "BM_FcnnStages/1/672/" + def + "/0", 100.0, false},
      {"full", "BM_FcnnStages/0/672/" + def + "/0", std::nullopt, true},
      {"compact", "BM_FcnnStages/1/672/" + def + "/0", 100.0, true},
      {"compact_512", "BM_FcnnStages/1/512/" + def + "/0", std::nullopt, false},
      {"compact_384", "BM_FcnnStages/1/384/" + def + "/0", std::nullopt, false},
      {"opencv_full_672", "BM_FcnnStages/0/672/0/0", std::nullopt, false},
      {"opencv_compact_672", "BM_FcnnStages/1/672/0/0", std::nullopt, false},
      {"onednn_full_672", "BM_FcnnStages/0/672/1/0", std::nullopt, false},
      {"onednn_compact_672", "BM_FcnnStages/1/672/1/0", std::nullopt, false},
      {"onednn_bf16_full_672", "BM_FcnnStages/0/672/1/1", std::nullopt, false},
      {"onednn_bf16_compact_672", "BM_FcnnStages/1/672/1/1", std::nullopt, false}};
  for (const Variant& var : variants) {
    const std::string& v = var.key;
    const auto ms = real_ms(s, var.bench);
    const BenchEntry* e = find_bench(s, var.bench);
    BenchFigure f =
        fig("fcnn_" + v + "_ms", "ms",
            (e && !e->label.empty() ? e->label : var.bench.substr(14)) + ", whole frame, 2 cores");
    if (var.at_most) f = target(f, *var.at_most, true, ms);
    k.add(k.out.figures, f, ms);
    if (!var.split || !e || !e->error_message.empty()) continue;
    k.add(k.out.fcnn_stages, fig("fcnn_" + v + "_main_thread_cpu_ms", "ms", "main-thread CPU"),
          e->cpu_time_ms);
    k.add(k.out.fcnn_stages, fig("fcnn_" + v + "_process_cpu_ms", "ms", "all threads' CPU"),
          counter(s, var.bench, "process_cpu"));
    for (const auto& [c, val] : e->counters)
      if (c.size() > 3 && c.compare(c.size() - 3, 3, "_ms") == 0)
        k.add(k.out.fcnn_stages, fig("fcnn_" + v + "_" + c, "ms", "FCNN " + v + " stage"), val);
  }
  // OpenCV's wall time over oneDNN's on the same frames in the same run (> 1: oneDNN faster).
  for (const char* v : {"full", "compact"}) {
    const std::string name = std::string(v) == "full" ? "0" : "1";
    k.add(k.out.figures,
          fig(std::string("fcnn_") + v + "_onednn_speedup_vs_opencv", "x",
              std::string(v) + " 672: OpenCV wall / oneDNN wall, same run"),
          ratio(real_ms(s, "BM_FcnnStages/" + name + "/672/0/0"),
                real_ms(s, "BM_FcnnStages/" + name + "/672/1/0")));
  }
}

}  // namespace

BenchSuite parse_benchmark_json(const std::string& text, const std::string& source) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    throw RuntimeError(source + ": not Google Benchmark JSON (" + e.what() + ")");
  }
  if (!j.is_object() || !j.contains("benchmarks") || !j["benchmarks"].is_array())
    throw RuntimeError(source + ": no \"benchmarks\" array in the benchmark JSON");
  BenchSuite s;
  s.source = source;
  if (j.contains("context") && j["context"].is_object()) {
    s.num_cpus = j["context"].value("num_cpus", 0);
    s.mhz_per_cpu = j["context"].value("mhz_per_cpu", 0.0);
  }
  for (const json& b : j["benchmarks"]) {
    if (!b.is_object()) throw RuntimeError(source + ": a benchmark entry is not an object");
    s.entries.push_back(parse_entry(b, source));
  }
  return s;
}

const BenchEntry* find_bench(const BenchSuite& suite, const std::string& name) {
  for (const BenchEntry& e : suite.entries) {
    if (e.run_type != "iteration") continue;
    if (e.name == name || e.name.rfind(name + "/", 0) == 0) return &e;
  }
  return nullptr;
}

ScenarioRunCost with_run_info(ScenarioRunCost cost, const std::string& run_json_text,
                              const std::string& source) {
  const json j = json::parse(run_json_text, nullptr, false);
  if (!j.is_object()) throw RuntimeError(source + ": not a JSON object");
  if (j.contains("sim_time_s") && j["sim_time_s"].is_number())
    cost.sim_s = j["sim_time_s"].get<double>();
  if (!j.contains("stage_wall_s") || !j["stage_wall_s"].is_object()) return cost;
  for (const auto& [stage, v] : j["stage_wall_s"].items()) {
    if (v.is_number()) cost.stage_s[stage] = v.get<double>();
    if (stage == "detectors" && v.is_object())
      for (const auto& [name, t] : v.items())
        if (t.is_number()) cost.stage_s["detector:" + name] = t.get<double>();
  }
  return cost;
}

BenchFigures extract_bench_figures(const BenchInputs& in) {
  BenchFigures out;
  FigureSink k{out};
  lidar_figures(in.lidar, k);
  geometric_figures(in.geometric, k);
  fcnn_figures(in.fcnn, k);
  const auto rtf = counter(in.sim, "BM_SimNoDetectors", "sim_realtime_factor");
  k.add(out.figures, fig("sim_realtime_factor", "x", "SUMO+LiDAR+GNSS sim s / wall s, 1 core"),
        rtf);
  std::optional<double> wall, rss, sim;
  if (in.run) wall = in.run->wall_s, rss = in.run->peak_rss_mib, sim = in.run->sim_s;
  const std::string scen = in.run ? in.run->scenario : "default";
  // Issue 20: faster than real time, i.e. under the simulated duration (300 s when unknown).
  k.add(
      out.figures,
      target(fig("run_default_s", "s", "`run " + scen + "` wall"), sim ? *sim : 300.0, true, wall),
      wall);
  k.add(out.figures, fig("run_default_sim_s", "s", "simulated duration of that run"), sim);
  if (in.run)
    for (const auto& [stage, t_s] : in.run->stage_s) {
      BenchFigure g = fig(stage, "s", "wall of the default run's " + stage);
      g.value = t_s;
      out.run_stages.push_back(std::move(g));
    }
  k.add(out.figures, target(fig("peak_rss_mib", "MiB", "peak RSS of that run"), 1536.0, true, rss),
        rss);
  return out;
}

std::string format_bench_table(const BenchFigures& f) {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line, "%-40s %12s %-7s %-10s %-4s %s\n", "figure", "value", "unit",
                "target", "met", "what");
  out += line;
  auto row = [&](const BenchFigure& g) {
    const char* met = !g.met ? "" : *g.met ? "yes" : "NO";
    std::snprintf(line, sizeof line, "%-40s %12.3f %-7s %-10s %-4s %s\n", g.key.c_str(), g.value,
                  g.unit.c_str(), g.target.c_str(), met, g.what.c_str());
    out += line;
  };
  for (const BenchFigure& g : f.figures) row(g);
  if (!f.fcnn_stages.empty()) out += "FCNN per-stage split:\n";
  for (const BenchFigure& g : f.fcnn_stages) row(g);
  if (!f.run_stages.empty()) out += "Default run wall split:\n";
  for (const BenchFigure& g : f.run_stages) row(g);
  for (const std::string& m : f.missing) out += "missing: " + m + "\n";
  return out;
}

std::string bench_figures_json(const BenchFigures& f,
                               const std::map<std::string, std::string>& extra) {
  json j = json::object();
  for (const BenchFigure& g : f.figures) j[g.key] = g.value;
  for (const BenchFigure& g : f.fcnn_stages) j[g.key] = g.value;
  json split = json::object();
  for (const BenchFigure& g : f.run_stages) split[g.key] = g.value;
  if (!f.run_stages.empty()) j["run_default_stage_s"] = split;
  json targets = json::object();
  for (const BenchFigure& g : f.figures)
    if (g.met) targets[g.key] = {{"target", g.target}, {"met", *g.met}};
  j["targets"] = targets;
  j["missing"] = f.missing;
  for (const auto& [k, v] : extra) j[k] = v;
  return j.dump(2) + "\n";
}

}  // namespace lb
