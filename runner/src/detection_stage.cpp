#include "detection_stage.hpp"

#include <spdlog/spdlog.h>
#include <algorithm>
#include <chrono>
#include <lb/core/atomic_file.hpp>
#include <lb/core/error.hpp>
#include <lb/detectors/fcnn_detector.hpp>
#include <lb/detectors/plugin.hpp>
#include <lb/eval/paper_findings.hpp>
#include <lb/report/report.hpp>
#include <lb/sim/world.hpp>
#include <nlohmann/json.hpp>

#include <lb/runner/eval_roi.hpp>

namespace lb {
namespace {

constexpr std::size_t kMaxSnapshots = 4;
constexpr std::size_t kSnapshotPoints = 6000;  // subsampled for the report's BEV plots

// The FCNN grid facts of the paper's findings: every built-in fcnn* detector whose parameters
// parse as the FCNN's (the loader has created each once, so they do; a differently configured
// one is left without grid facts, and its finding says so).
eval::PaperFindingsInput paper_findings_input(const ScenarioConfig& cfg) {
  eval::PaperFindingsInput in;
  for (const DetectorSpec& d : cfg.detectors) {
    if (!d.plugin.empty() || d.name.rfind("fcnn", 0) != 0) continue;
    try {
      const FcnnConfig c = parse_fcnn_params(d.params);
      in.detectors.push_back({d.name, c.grid.cells, c.grid.channels, c.grid.range_m});
    } catch (const std::invalid_argument&) {
      in.detectors.push_back({d.name, std::nullopt, std::nullopt, std::nullopt});
    }
  }
  return in;
}

nlohmann::json obstacle_json(std::uint64_t frame, double t_s, const Obstacle& o) {
  nlohmann::json j = {{"frame", frame},
                      {"t_s", t_s},
                      {"id", o.id},
                      {"centre", {o.centre.x(), o.centre.y(), o.centre.z()}},
                      {"size", {o.length_m, o.width_m, o.height_m}},
                      {"yaw", nullptr},
                      {"class", to_string(o.cls)},
                      {"confidence", o.confidence},
                      {"points", o.point_indices.size()}};
  if (o.yaw_rad) j["yaw"] = *o.yaw_rad;
  return j;
}

}  // namespace

DetectionStage::DetectionStage(const ScenarioConfig& cfg, const Track& track,
                               const std::filesystem::path& run_dir, RestoredCheckpoint restored,
                               std::size_t checkpoint_frames, bool parallel)
    : cfg_(cfg), dir_(run_dir), evaluator_(cfg.evaluation), restored_(std::move(restored)) {
  if (cfg.roi.kind == RoiConfig::Kind::kTrack)
    roi_.emplace(track, WorldConfig{}.kerb_width_m, cfg.roi.margin_m);
  for (size_t i = 0; i < cfg.vehicles.size(); ++i)
    if (cfg.vehicles[i].name == cfg.ego) ego_id_ = static_cast<std::uint32_t>(i + 1);
  if (cfg.outputs.gt) gt_csv_ = std::make_unique<GtCsvWriter>(dir_ / "gt.csv");
  per_frame_ = std::make_unique<eval::PerFrameCsvWriter>(dir_ / eval::kPerFrameCsv);
  timings_ = std::make_unique<AtomicOfstream>(dir_ / eval::kTimingsCsv);
  timings_->stream() << "frame,detector,stage,ms\n";
  if (!cfg.detectors.empty()) std::filesystem::create_directories(dir_ / "detections");
  for (const DetectorSpec& d : cfg.detectors) {
    // Whether it carries state from frame to frame (a resume replays it; its ids are track
    // ids) is the detector's own answer (Detector::carries_state).
    std::unique_ptr<Detector> det = d.plugin.empty()
                                        ? detector_registry().create(d.name, d.params)
                                        : load_detector_plugin(d.plugin, d.name, d.params);
    const bool stateful = det->carries_state();
    detectors_.push_back(
        {d.name,
         stateful,
         std::move(det),
         std::make_unique<AtomicOfstream>(dir_ / "detections" / (d.name + ".jsonl")),
         {}});
  }
  if (checkpoint_frames > 0 && !detectors_.empty())
    checkpoint_ = std::make_unique<CheckpointWriter>(dir_, checkpoint_frames);
  if (parallel && !detectors_.empty()) lanes_ = std::make_unique<DetectorLanes>(detectors_.size());
}

DetectionStage::~DetectionStage() {
  // A stage left by an exception: let the lanes finish the frame they have before it goes.
  if (lanes_) try {
      lanes_->wait();
    } catch (...) {
    }
}

eval::DetectorFrame DetectionStage::run_detector(Entry& e, const LidarFrame& frame) {
  eval::DetectorFrame out;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    DetectionResult r = e.detector->detect(frame);
    out.obstacles = std::move(r.obstacles);
    out.timings = std::move(r.timings);
  } catch (const std::exception& ex) {
    // A detector that throws on one frame is recorded as failed on that frame; the run goes on.
    spdlog::warn("detector '{}' failed on frame {}: {}", e.name, frame.index, ex.what());
    out.failed = true;
  } catch (...) {
    spdlog::warn("detector '{}' failed on frame {}: a non-standard exception", e.name, frame.index);
    out.failed = true;
  }
  out.frame_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

eval::DetectorFrame DetectionStage::restore_or_run(Entry& e, const LidarFrame& frame) {
  if (frame.index >= restored_.frames.size()) return run_detector(e, frame);
  const FrameDetections& saved = restored_.frames[frame.index];
  const auto it = saved.find(e.name);
  if (it == saved.end()) return run_detector(e, frame);  // a detector added since: run it
  if (e.stateful) {
    // Rebuild the detector's state; its output must be the checkpointed one (determinism).
    eval::DetectorFrame again = run_detector(e, frame);
    again.frame_ms = it->second.frame_ms;
    again.timings = it->second.timings;
    if (detector_frame_json(again) != detector_frame_json(it->second))
      spdlog::warn("detector '{}' gave another result on frame {} than before the resume", e.name,
                   frame.index);
  }
  return it->second;  // with the original attempt's timings
}

void DetectionStage::record(Entry& e, const LidarFrame& frame, const eval::DetectorFrame& d) {
  if (d.failed) {
    e.failed_indices.push_back(frame.index);
    ++failed_frames_;
  }
  for (const Obstacle& o : d.obstacles)
    e.jsonl->stream() << obstacle_json(frame.index, frame.t_end_s, o).dump() << '\n';
  // As replay's timings.csv (docs/replay.md), with the detector's name: every stage, then the
  // whole detect() call as `total`.
  for (const StageTiming& t : d.timings)
    timings_->stream() << frame.index << ',' << e.name << ',' << t.stage << ',' << t.ms << '\n';
  timings_->stream() << frame.index << ',' << e.name << ",total," << d.frame_ms << '\n';
}

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
}  // namespace

void DetectionStage::detect(InFlight& f, std::size_t i) {
  const auto t0 = Clock::now();
  f.results[i] = restore_or_run(detectors_[i], f.frame);
  f.wall_s[i] = seconds_since(t0);
}

void DetectionStage::process(LidarFrame frame, const std::vector<ActorState>& actors,
                             const std::string& phase,
                             const std::optional<Eigen::Vector2d>& rtk_target_xy) {
  InFlight f;
  // 1. Exact ground truth at the sweep end.
  const FrameGroundTruth gt = compute_ground_truth(frame, actors, ego_id_);
  if (gt_csv_) gt_csv_->append(gt);
  // 2. The evaluation record: ground truth, phase and RTK reference ...
  f.ef.frame = frame.index;
  f.ef.t_s = frame.t_end_s;
  f.ef.phase = phase;
  f.ef.rtk_target_xy = rtk_target_xy;
  for (const ActorGroundTruth& a : gt.actors)
    f.ef.gt.push_back({a.actor_id, a.cls, a.box_sensor, a.name == cfg_.target, a.n_points});
  f.frame = std::move(frame);
  f.results.resize(detectors_.size());
  f.wall_s.assign(detectors_.size(), 0.0);
  if (!lanes_) {
    // 3. ... and every detector's obstacles, one after the other.
    const Clock::time_point t0 = Clock::now();
    for (std::size_t i = 0; i < detectors_.size(); ++i) detect(f, i);
    detection_wall_s_ += seconds_since(t0);
    complete(f);
    return;
  }
  // 3. ... the previous frame's detections, then this frame's detectors started before the
  // previous frame is evaluated, so that they run beside its evaluation and the next ticks.
  const Clock::time_point t0 = Clock::now();
  lanes_->wait();
  detection_wall_s_ += seconds_since(t0);
  std::optional<InFlight> previous = std::move(in_flight_);
  in_flight_ = std::move(f);
  InFlight* next = &*in_flight_;
  lanes_->start([this, next](std::size_t i) { detect(*next, i); });
  if (previous) complete(*previous);
}

void DetectionStage::drain() {
  if (!lanes_ || !in_flight_) return;
  const Clock::time_point t0 = Clock::now();
  lanes_->wait();
  detection_wall_s_ += seconds_since(t0);
  InFlight f = std::move(*in_flight_);
  in_flight_.reset();
  complete(f);
}

void DetectionStage::complete(InFlight& f) {
  const LidarFrame& frame = f.frame;
  eval::EvalFrame& ef = f.ef;
  for (std::size_t i = 0; i < detectors_.size(); ++i) {
    Entry& e = detectors_[i];
    eval::DetectorFrame& d = f.results[i];
    detector_wall_s_[e.name] += f.wall_s[i];
    record(e, frame, d);
    d.track_ids = e.stateful;
    ef.detections[e.name] = std::move(d);
  }
  if (static_gt_) ef.static_gt = static_gt_->visible(frame);
  if (roi_) mark_eval_roi(*roi_, frame.T_world_sensor_end, ef);
  // A checkpointed frame is used once: drop it, so a resumed long run stays flat as well.
  if (frame.index < restored_.frames.size()) restored_.frames[frame.index].clear();
  if (checkpoint_) checkpoint_->add(frame.index, ef.detections);
  maybe_snapshot(frame, ef);
  evaluator_.add(ef);
  for (const eval::FrameRow& r : evaluator_.take_rows()) per_frame_->append(r);
}

std::map<std::string, std::string> DetectionStage::fcnn_precisions() const {
  std::map<std::string, std::string> out;
  for (const Entry& e : detectors_)
    if (const auto* f = dynamic_cast<const FcnnDetector*>(e.detector.get()))
      out[e.name] = to_string(f->config().precision);
  return out;
}

void DetectionStage::set_static_objects(const std::vector<StaticObject>& objects) {
  static_gt_ = std::make_unique<StaticGtWriter>(objects, dir_, cfg_.outputs.gt);
}

void DetectionStage::flush_checkpoint() {
  drain();
  if (checkpoint_) checkpoint_->flush();
}

void DetectionStage::maybe_snapshot(const LidarFrame& frame, const eval::EvalFrame& ef) {
  // The first frame of each phase with the target in view, up to a few, for the report.
  if (snapshots_.size() >= kMaxSnapshots ||
      std::find(snapshot_phases_.begin(), snapshot_phases_.end(), ef.phase) !=
          snapshot_phases_.end())
    return;
  const auto target = std::find_if(ef.gt.begin(), ef.gt.end(), [](const eval::GtObject& g) {
    return g.is_target && g.n_points > 20;
  });
  if (target == ef.gt.end()) return;
  eval::BevSnapshot s;
  s.t_s = ef.t_s;
  const size_t step = std::max<size_t>(1, frame.points.size() / kSnapshotPoints);
  for (size_t i = 0; i < frame.points.size(); i += step)
    s.points.emplace_back(frame.points[i].x, frame.points[i].y, frame.points[i].z);
  for (const eval::GtObject& g : ef.gt) s.gt.push_back(g.box_sensor);
  for (const auto& [name, d] : ef.detections) s.det[name] = d.obstacles;
  snapshots_.push_back(std::move(s));
  snapshot_phases_.push_back(ef.phase);
}

void DetectionStage::finish(const std::string& config_text) {
  drain();
  if (gt_csv_) gt_csv_->commit();
  if (static_gt_) static_gt_->commit();
  for (Entry& e : detectors_) e.jsonl->commit();
  report::ReportOptions opt;
  opt.title = "lidarbench: " + cfg_.name;
  per_frame_->commit();
  timings_->commit();
  eval::RunMetrics metrics = evaluator_.metrics();
  if (cfg_.paper_findings)
    metrics.paper_findings = eval::paper_findings(metrics, paper_findings_input(cfg_));
  eval::write_eval_outputs(dir_, metrics, {config_text, snapshots_});
  add_failed_indices();
  if (!cfg_.outputs.report) return;  // results.json and per_frame.csv only
  const report::ReportResult r = report::render_report(dir_, opt);
  if (!r.plots_ok) spdlog::warn("report without plots: {}", r.plot_error);
}

void DetectionStage::add_failed_indices() const {
  // results.json lists, per detector, the frames on which detect() threw (with the count
  // "failed_frames" the evaluation already writes).
  const std::filesystem::path file = dir_ / eval::kResultsJson;
  nlohmann::json j = eval::read_json_file(file);
  if (!j.contains("detectors") || !j["detectors"].is_object()) return;
  for (const Entry& e : detectors_)
    if (j["detectors"].contains(e.name) && j["detectors"][e.name].is_object())
      j["detectors"][e.name]["failed_frame_indices"] = e.failed_indices;
  write_file_atomic(file, j.dump(2) + "\n");
}

}  // namespace lb
