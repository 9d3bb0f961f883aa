// run_offline_eval: external detections of a simulated run's exported frames through the
// same Evaluator and report as the in-process detectors (docs/offline_eval.md).
#include <unistd.h>

#include <spdlog/spdlog.h>
#include <algorithm>
#include <cctype>
#include <fstream>
#include <lb/core/atomic_file.hpp>
#include <lb/core/error.hpp>
#include <lb/formats/cloud_io.hpp>
#include <lb/offline_eval/offline_eval.hpp>
#include <lb/report/report.hpp>
#include <lb/scenarios/track_yaml.hpp>
#include <lb/sim/track_roi.hpp>
#include <lb/sim/world.hpp>
#include <optional>
#include <set>

#include <lb/runner/eval_roi.hpp>
#include <lb/runner/partial_folder.hpp>

namespace lb {
namespace fs = std::filesystem;

namespace {

constexpr const char* kMarker = "offline_eval.json";
constexpr std::size_t kMaxSnapshots = 4;  // as the runner's report
constexpr std::size_t kSnapshotPoints = 6000;

void check_name(const std::string& name) {
  const bool ok = !name.empty() && name.size() <= 64 &&
                  std::all_of(name.begin(), name.end(),
                              [](char c) {
                                return std::isalnum(static_cast<unsigned char>(c)) || c == '_' ||
                                       c == '-' || c == '.';
                              }) &&
                  name != "." && name != "..";
  if (!ok) throw ConfigError("(command line)", 0, "--name", "must match [A-Za-z0-9_.-]+");
}

fs::path out_dir_of(const OfflineEvalOptions& o) {
  const fs::path out = o.out_dir.empty() ? o.run_dir / "offline" / o.name : o.out_dir;
  std::error_code ec;
  if (fs::exists(out, ec) &&
      !(fs::is_directory(out, ec) && (fs::is_empty(out, ec) || fs::exists(out / kMarker, ec))))
    throw ConfigError(out.string(), 0, "--out",
                      "exists and is neither empty nor an earlier offline evaluation");
  return fs::absolute(out).lexically_normal();
}

// Every detections frame must be a frame of the run: an offset in the numbering is an error,
// not a silent zero availability.
void check_frames(const ExternalDetections& det, const RunFrames& rf, const fs::path& where) {
  std::set<std::uint64_t> known;
  for (const eval::EvalFrame& f : rf.frames) known.insert(f.frame);
  for (const auto& [frame, obs] : det.by_frame) {
    if (known.count(frame)) continue;
    const auto it = det.origin.find(frame);
    const std::string file = it != det.origin.end() ? it->second.file : where.string();
    const int line = it != det.origin.end() ? it->second.line : 0;
    throw ConfigError(file, line, "frame",
                      "frame " + std::to_string(frame) + " is not a frame of the run (" +
                          std::to_string(rf.frames.size()) + " frames)");
  }
}

// Points of an exported frame, for the report's bird's-eye views; empty when not exported.
std::optional<LidarFrame> read_frame(const fs::path& run_dir, const RunFrames& rf,
                                     std::uint64_t frame) {
  char name[32];
  std::snprintf(name, sizeof name, "%06llu.", static_cast<unsigned long long>(frame));
  const fs::path p = run_dir / "frames" / (name + rf.frames_format);
  if ((rf.frames_format != "pcd" && rf.frames_format != "bin") || !fs::exists(p))
    return std::nullopt;
  return rf.frames_format == "pcd" ? read_pcd(p) : read_kitti_bin(p);
}

// The first frame of each phase with the target well in view, as DetectionStage picks them.
std::vector<eval::BevSnapshot> snapshots(const fs::path& run_dir, const RunFrames& rf,
                                         const std::vector<eval::EvalFrame>& frames) {
  std::vector<eval::BevSnapshot> out;
  std::set<std::string> phases;
  for (const eval::EvalFrame& ef : frames) {
    if (out.size() >= kMaxSnapshots || phases.count(ef.phase)) continue;
    const bool target = std::any_of(ef.gt.begin(), ef.gt.end(), [](const eval::GtObject& g) {
      return g.is_target && g.n_points > 20;
    });
    if (!target) continue;
    const std::optional<LidarFrame> f = read_frame(run_dir, rf, ef.frame);
    if (!f) return out;
    eval::BevSnapshot s;
    s.t_s = ef.t_s;
    const std::size_t step = std::max<std::size_t>(1, f->points.size() / kSnapshotPoints);
    for (std::size_t i = 0; i < f->points.size(); i += step)
      s.points.emplace_back(f->points[i].x, f->points[i].y, f->points[i].z);
    for (const eval::GtObject& g : ef.gt) s.gt.push_back(g.box_sensor);
    for (const auto& [name, d] : ef.detections) s.det[name] = d.obstacles;
    out.push_back(std::move(s));
    phases.insert(ef.phase);
  }
  return out;
}

std::string run_config_text(const fs::path& run_dir) {
  const fs::path p = run_dir / eval::kReportDataJson;
  if (!fs::exists(p)) return "";
  return eval::read_report_data(p).config_text;
}

}  // namespace

OfflineEvalSummary run_offline_eval(const OfflineEvalOptions& o) {
  // 1. Everything that can be wrong with the input, before anything is written.
  check_name(o.name);
  eval::validate(o.metrics, "(metrics)");
  const fs::path out = out_dir_of(o);
  const RunFrames rf = load_run_frames(o.run_dir);
  const ExternalDetections det = o.format == DetectionsFormat::kMcap
                                     ? read_mcap_detections(o.detections, o.topic, rf)
                                     : read_detections(o.detections, o.format);
  check_frames(det, rf, o.detections);
  // 2. The evaluation: a frame without a detections entry is a frame without detections. The
  // run's warm-up and ROI, so that the same detections give the same figures.
  eval::MetricsConfig mc = o.metrics;
  mc.warmup_s = rf.warmup_s;
  std::optional<Track> track;
  std::optional<TrackRoi> roi;
  if (rf.roi_track) {
    track.emplace(load_track(rf.track));
    roi.emplace(*track, WorldConfig{}.kerb_width_m, rf.roi_margin_m);
  }
  eval::Evaluator ev(mc);
  std::vector<eval::EvalFrame> frames = rf.frames;
  OfflineEvalSummary sum;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    eval::EvalFrame& ef = frames[k];
    eval::DetectorFrame& d = ef.detections[o.name];
    const auto it = det.by_frame.find(ef.frame);
    if (it != det.by_frame.end()) d.obstacles = it->second;
    d.track_ids = o.format == DetectionsFormat::kCsv;  // KITTI lines carry no ids
    if (!d.obstacles.empty()) ++sum.frames_with_detections;
    if (roi) mark_eval_roi(*roi, rf.sweeps[k].T_world_sensor_end, ef);
    ev.add(ef);
  }
  eval::RunMetrics m = ev.metrics();
  // The external program's run time is unknown: latency is null, not 0 ms.
  m.detectors[o.name].frame_ms = {};
  m.detectors[o.name].stage_ms.clear();
  // 3. The outputs, in a folder that appears complete or not at all.
  detail::PartialFolder tmp(out);
  const eval::ReportData data{run_config_text(o.run_dir), snapshots(o.run_dir, rf, frames)};
  eval::write_eval_outputs(tmp.path(), m, ev.rows(), data);
  // As the runner's results.json (detection_stage.cpp): an external detector never fails a
  // frame here, so the list of failed frames is empty.
  detail::patch_results_and_report(
      tmp.path(), {{"detectors", {{o.name, {{"failed_frame_indices", nlohmann::json::array()}}}}}},
      "lidarbench eval: " + o.name + " on " + fs::absolute(o.run_dir).filename().string());
  const nlohmann::json info = {{"command", "eval"},
                               {"run_dir", fs::absolute(o.run_dir).lexically_normal().string()},
                               {"detections", fs::absolute(o.detections).string()},
                               {"format", to_string(o.format)},
                               {"topic", o.topic},
                               {"name", o.name},
                               {"frames", frames.size()},
                               {"frames_with_detections", sum.frames_with_detections},
                               {"obstacles", det.n_obstacles}};
  write_file_atomic(tmp.path() / kMarker, info.dump(2) + "\n");
  tmp.commit();  // replaces an empty folder or an earlier evaluation
  sum.frames = frames.size();
  sum.obstacles = det.n_obstacles;
  sum.out_dir = out;
  sum.metrics = std::move(m);
  return sum;
}

}  // namespace lb
