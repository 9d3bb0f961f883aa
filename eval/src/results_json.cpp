// results.json and report_data.json (docs/evaluation.md lists every key).
#include <algorithm>
#include <cmath>
#include <fstream>
#include <lb/core/atomic_file.hpp>
#include <lb/core/error.hpp>
#include <lb/core/read_file.hpp>
#include <lb/eval/metrics_accum.hpp>
#include <lb/eval/paper_findings.hpp>
#include <lb/eval/results.hpp>
#include <sstream>

namespace lb::eval {

using nlohmann::json;

namespace {

// JSON has no NaN: no data (or a non-finite value) is null.
json num(const std::optional<double>& v) {
  if (!v || !std::isfinite(*v)) return nullptr;
  return *v;
}

json offset_json(const OffsetStats& s, const std::string& unit) {
  return {{"mean_offset_" + unit, num(s.mean)},
          {"std_" + unit, num(s.std)},
          {"rms_" + unit, num(s.rms)},
          {"n", s.n}};
}

json size_json(const SizeStats& s) {
  return {{"mean_m", num(s.mean_m)}, {"std_m", num(s.std_m)}, {"n", s.n}};
}

json latency_json(const LatencyStats& s) {
  return {
      {"median", num(s.median_ms)}, {"p95", num(s.p95_ms)}, {"mean", num(s.mean_ms)}, {"n", s.n}};
}

json target_json(const TargetMetrics& t) {
  return {{"frames", t.frames},
          {"detected", t.detected},
          {"availability", num(t.availability)},
          {"centred_1m", t.centred_1m},
          {"availability_centre_1m", num(t.availability_centre_1m)},
          {"x_loc", offset_json(t.x_loc, "m")},
          {"y_loc", offset_json(t.y_loc, "m")},
          {"length", size_json(t.length)},
          {"width", size_json(t.width)}};
}

json pr_json(const std::vector<PrMetrics>& prs) {
  json pr = json::object();
  for (const PrMetrics& p : prs)
    pr[p.criterion] = {{"tp", p.tp},
                       {"fp", p.fp},
                       {"fn", p.fn},
                       {"precision", num(p.precision)},
                       {"recall", num(p.recall)},
                       {"ap", num(p.ap)}};
  return pr;
}

// Per class, and "total": detections matched to a static world object.
json statics_json(const std::map<std::string, std::size_t>& by_class) {
  json j = json::object();
  std::size_t total = 0;
  for (const auto& [cls, n] : by_class) {
    j[cls] = n;
    total += n;
  }
  j["total"] = total;
  return j;
}

json counts_json(const CountMetrics& c) {
  return {{"hits", c.hits},
          {"misses", c.misses},
          {"false_positives", c.false_positives},
          {"precision", num(c.precision)},
          {"recall", num(c.recall)},
          {"pr", pr_json(c.pr)},
          {"static_detections", statics_json(c.static_detections)},
          {"false_positives_near_static", statics_json(c.false_positives_near_static)}};
}

json tracking_json(const TrackingMetrics& t) {
  return {{"frames", t.frames},
          {"gt", t.gt},
          {"hyp", t.hyp},
          {"matches", t.matches},
          {"misses", t.misses},
          {"false_positives", t.false_positives},
          {"id_switches", t.id_switches},
          {"id_switches_per_100_frames", num(t.id_switches_per_100_frames)},
          {"fragmentations", t.fragmentations},
          {"idtp", t.idtp},
          {"idfp", t.idfp},
          {"idfn", t.idfn},
          {"mota", num(t.mota)},
          {"motp_m", num(t.motp_m)},
          {"idf1", num(t.idf1)}};
}

json gt_json(const GtMetrics& g, const DetectorMetrics& d) {
  json j = target_json(g.target);
  json by_phase = json::object(), avail = json::object();
  for (const auto& [phase, t] : g.by_phase) {
    by_phase[phase] = target_json(t);
    avail[phase] = num(t.availability);
  }
  j["availability_by_phase"] = avail;
  j["by_phase"] = by_phase;
  json bins = json::array();
  for (const RangeBinMetrics& b : g.by_range) {
    json e = target_json(b.m);
    e["min_m"] = b.min_m;
    e["max_m"] = b.max_m;
    bins.push_back(e);
  }
  j["by_range"] = bins;
  j["hits"] = g.hits;
  j["misses"] = g.misses;
  j["false_positives"] = g.false_positives;
  j["precision"] = num(g.precision);
  j["recall"] = num(g.recall);
  j["pr"] = pr_json(g.pr);
  j["static_detections"] = statics_json(g.static_detections);
  // null: no ROI in this run (evaluation.roi.kind none, offline evaluation) / no track ids.
  j["roi"] = g.roi ? counts_json(*g.roi) : json(nullptr);
  j["tracking"] = g.tracking ? tracking_json(*g.tracking) : json(nullptr);
  j["yaw_error"] = offset_json(g.yaw_error_rad, "rad");
  j["id_switches"] = g.id_switches;
  j["frame_ms"] = latency_json(d.frame_ms);
  json stages = json::object();
  for (const auto& [stage, s] : d.stage_ms) stages[stage] = latency_json(s);
  j["stage_ms"] = stages;
  return j;
}

json decomposition_json(const RtkDecomposition& r) {
  return {
      {"det_minus_exact",
       {{"x", offset_json(r.det_minus_exact_x, "m")},
        {"y", offset_json(r.det_minus_exact_y, "m")}}},
      {"rtk_minus_exact",
       {{"x", offset_json(r.rtk_minus_exact_x, "m")},
        {"y", offset_json(r.rtk_minus_exact_y, "m")}}},
      {"det_minus_rtk",
       {{"x", offset_json(r.det_minus_rtk_x, "m")}, {"y", offset_json(r.det_minus_rtk_y, "m")}}}};
}

json config_json(const MetricsConfig& c) {
  json crit = json::array();
  for (const MatchCriterion& k : c.pr_criteria) crit.push_back(k.name());
  return {{"gate_m", c.gate_m},
          {"range_bins_m", c.range_bins_m},
          {"target_min_points", c.target_min_points},
          {"actor_min_points", c.actor_min_points},
          {"pr_criteria", crit},
          {"static_gate_m", c.static_gate_m},
          {"warmup_s", c.warmup_s}};
}

}  // namespace

json to_json(const RunMetrics& m) {
  json dets = json::object();
  for (const auto& [name, d] : m.detectors)
    dets[name] = {{"exact", gt_json(d.exact, d)},
                  {"rtk", gt_json(d.rtk, d)},
                  {"frames", d.frames},
                  {"failed_frames", d.failed_frames},
                  {"rtk_decomposition", decomposition_json(d.rtk_decomposition)}};
  json j = {{"frames", m.frames},
            {"warmup", {{"s", m.config.warmup_s}, {"frames", m.warmup_frames}}},
            {"frames_with_target", m.frames_with_target},
            {"frames_with_rtk", m.frames_with_rtk},
            {"rtk_error",
             {{"x", offset_json(m.rtk_minus_exact_x, "m")},
              {"y", offset_json(m.rtk_minus_exact_y, "m")},
              {"horizontal_rms_m", num(m.rtk_horizontal_rms_m)}}},
            {"config", config_json(m.config)},
            {"detectors", dets}};
  if (m.paper_findings) j["paper_findings"] = to_json(*m.paper_findings);
  return j;
}

json metric_schema(const MetricsConfig& c) {
  GtMetrics g = detail::summarise(detail::GtAccum{}, c);  // the range bins and PR criteria
  for (const char* phase : kPhaseNames) g.by_phase[phase] = {};
  g.roi = detail::summarise(detail::CountAccum{}, c);
  g.tracking = TrackingMetrics{};
  g.static_detections["*"] = 0;  // a class name (docs/world.md)
  g.roi->static_detections["*"] = 0;
  g.roi->false_positives_near_static["*"] = 0;
  DetectorMetrics d;
  d.stage_ms["*"] = {};
  return gt_json(g, d);
}

namespace {

constexpr const char* kLatencyKeys[] = {"frame_ms", "stage_ms"};
constexpr const char* kGtKeys[] = {"exact", "rtk"};

// Moves the latency figures out of every detectors.NAME.GT block (the same under exact and
// rtk: they are the detector's) into {"detectors": {NAME: {KEY: ...}}}.
json take_timings(json& results) {
  json timings = {{"detectors", json::object()}};
  if (!results.contains("detectors") || !results["detectors"].is_object()) return timings;
  for (auto& [name, det] : results["detectors"].items()) {
    json& out = timings["detectors"][name] = json::object();
    for (const char* gt : kGtKeys) {
      if (!det.is_object() || !det.contains(gt) || !det[gt].is_object()) continue;
      for (const char* key : kLatencyKeys)
        if (det[gt].contains(key)) {
          out[key] = det[gt][key];
          det[gt].erase(key);
        }
    }
  }
  return timings;
}

}  // namespace

void write_results_json(const std::filesystem::path& file, const RunMetrics& m) {
  json results = to_json(m);
  const json timings = take_timings(results);
  write_file_atomic(file, results.dump(2) + "\n");
  write_file_atomic(file.parent_path() / kTimingsJson, timings.dump(2) + "\n");
}

json read_run_results(const std::filesystem::path& run_dir) {
  json results = read_json_file(run_dir / kResultsJson);
  const std::filesystem::path file = run_dir / kTimingsJson;
  if (!std::filesystem::is_regular_file(file) || !results.contains("detectors") ||
      !results["detectors"].is_object())
    return results;
  const json timings = read_json_file(file);
  if (!timings.contains("detectors") || !timings["detectors"].is_object()) return results;
  for (auto& [name, det] : results["detectors"].items()) {
    if (!timings["detectors"].contains(name) || !det.is_object()) continue;
    const json& t = timings["detectors"][name];
    for (const char* gt : kGtKeys)
      if (det.contains(gt) && det[gt].is_object())
        for (const char* key : kLatencyKeys)
          if (t.is_object() && t.contains(key)) det[gt][key] = t[key];
  }
  return results;
}

json read_json_file(const std::filesystem::path& file) {
  const std::optional<std::string> bytes = read_file_if_present(file);
  if (!bytes) throw RuntimeError("cannot read " + file.string());
  const std::string& text = *bytes;
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    const std::size_t at = std::min<std::size_t>(e.byte, text.size());
    const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
    throw ConfigError(file.string(), line, "", std::string("invalid JSON: ") + e.what());
  }
}

}  // namespace lb::eval
