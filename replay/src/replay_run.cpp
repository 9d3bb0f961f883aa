// run_replay: a detector over recorded clouds into an output folder that appears only when
// complete (docs/replay.md).
#include <unistd.h>

#include <spdlog/spdlog.h>
#include <chrono>
#include <lb/core/atomic_file.hpp>
#include <lb/core/error.hpp>
#include <lb/eval/point_stats.hpp>
#include <lb/replay/replay.hpp>
#include <lb/report/report.hpp>
#include <lb/scenarios/lidar_yaml.hpp>
#include <memory>
#include <set>

#include <lb/runner/partial_folder.hpp>

namespace lb {
namespace fs = std::filesystem;

namespace {

struct Prepared {
  std::vector<ReplayInput> inputs;
  ReplaySensor sensor;
  DetectorParams params;  // the options' parameters, tracking off for independent frames
  std::unique_ptr<Detector> detector;
  bool scored = false;
  std::vector<std::string> notes;
};

std::string source_of(const ReplayOptions& o) {
  return o.config_file.empty() ? "(command line)" : o.config_file;
}

std::unique_ptr<Detector> make_detector(const ReplayOptions& o, const DetectorParams& params) {
  const DetectorRegistry& reg = detector_registry();
  if (o.detector.empty()) throw ConfigError(source_of(o), 0, "detector", "missing (--detector)");
  if (!reg.has(o.detector)) {
    std::string known;
    for (const auto& n : reg.names()) known += (known.empty() ? "" : ", ") + n;
    throw ConfigError(source_of(o), 0, "detector",
                      "unknown detector '" + o.detector + "' (known: " + known + ")");
  }
  try {
    return reg.create(o.detector, params);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(source_of(o), 0, "detector.params", e.what());
  }
}

void check_labels(const ReplayOptions& o, const std::vector<ReplayInput>& inputs) {
  if (o.labels_dir.empty() != o.calib_dir.empty())
    throw ConfigError("(command line)", 0, o.labels_dir.empty() ? "--labels" : "--calib",
                      "--labels and --calib go together");
  for (const fs::path& d : {o.labels_dir, o.calib_dir})
    if (!fs::is_directory(d)) throw ConfigError(d.string(), 0, "", "no such folder");
  for (const ReplayInput& in : inputs) {
    if (in.format == CloudFormat::kPcap || in.format == CloudFormat::kMcap)
      throw ConfigError(in.path.string(), 0, "--labels",
                        std::string("labels need one frame per file (.pcd or .bin), not a .") +
                            to_string(in.format));
    const std::string name = in.path.stem().string() + ".txt";
    for (const fs::path& d : {o.labels_dir, o.calib_dir})
      if (!fs::is_regular_file(d / name))
        throw ConfigError((d / name).string(), 0, "", "missing for " + in.path.string());
  }
}

void check_out_dir(const fs::path& out) {
  std::error_code ec;
  if (out.empty()) throw ConfigError("(command line)", 0, "--out", "missing");
  if (fs::exists(out, ec) && !(fs::is_directory(out, ec) && fs::is_empty(out, ec)))
    throw ConfigError(out.string(), 0, "--out", "exists and is not an empty folder");
}

// Frames that are not one time-ordered sequence (a single cloud file; --independent-frames, as
// KITTI object frames) give a tracker nothing to confirm: geometric reports a track only after
// track_confirm_hits sweeps, so it would report nothing. Such a detector runs without temporal
// state unless the parameters ask for tracking.
DetectorParams params_for_inputs(const ReplayOptions& o, const std::vector<ReplayInput>& inputs,
                                 std::vector<std::string>& notes) {
  DetectorParams params = o.params;
  // A capture and a bag are sequences; any other file is one frame.
  const bool one_frame = inputs.size() == 1 && inputs[0].format != CloudFormat::kPcap &&
                         inputs[0].format != CloudFormat::kMcap;
  if (!(one_frame || o.independent_frames) || !detector_registry().has(o.detector)) return params;
  int sweeps = 0;
  try {
    sweeps = confirmation_sweeps(o.detector, params);
  } catch (const std::invalid_argument&) {
    return params;  // make_detector names the bad parameter
  }
  if (sweeps <= 1) return params;
  const std::string why = one_frame ? "one frame" : "independent frames (--independent-frames)";
  if (params.count("tracking")) {
    notes.push_back("tracking needs a time-ordered sequence: on " + why + " " + o.detector +
                    " confirms no track (it needs " + std::to_string(sweeps) + " sweeps)");
    return params;
  }
  params["tracking"] = "false";
  notes.push_back(o.detector + ": tracking off on " + why +
                  " (a track needs a time-ordered sequence; --param tracking=true to keep it)");
  return params;
}

Prepared prepare(const ReplayOptions& o) {
  Prepared p;
  p.inputs = discover_inputs(o.inputs);
  for (ReplayInput& in : p.inputs)
    if (in.format == CloudFormat::kMcap) in.topic = o.topic;
  p.params = params_for_inputs(o, p.inputs, p.notes);
  p.detector = make_detector(o, p.params);
  if (!o.sensor.empty()) p.sensor.spec = load_lidar_spec(o.sensor);
  if (o.mount_height_m && !(*o.mount_height_m > 0.0 && *o.mount_height_m <= 10.0))
    throw ConfigError(source_of(o), 0, "mount_height_m", "must be in (0, 10] m");
  p.sensor.mount_height_m = o.mount_height_m;
  p.scored = !o.labels_dir.empty() || !o.calib_dir.empty();
  if (p.scored) check_labels(o, p.inputs);
  check_out_dir(o.out_dir);
  return p;
}

nlohmann::json run_info(const ReplayOptions& o, const Prepared& p) {
  nlohmann::json j;
  j["command"] = "detect";
  j["detector"] = {{"name", o.detector}, {"params", p.params}};
  j["independent_frames"] = o.independent_frames;
  j["notes"] = p.notes;
  j["config_file"] = o.config_file;
  j["sensor"] = o.sensor.empty() ? nlohmann::json(nullptr) : nlohmann::json(o.sensor);
  j["mount_height_m"] = o.mount_height_m ? nlohmann::json(*o.mount_height_m) : nullptr;
  j["inputs"] = nlohmann::json::array();
  for (const auto& in : p.inputs)
    j["inputs"].push_back({{"path", in.path.string()}, {"format", to_string(in.format)}});
  if (!o.topic.empty()) j["topic"] = o.topic;
  if (p.scored)
    j["labels"] = {{"labels", o.labels_dir.string()},
                   {"calib", o.calib_dir.string()},
                   {"camera_fov_deg", o.camera_fov_deg}};
  return j;
}

// Everything a run accumulates frame by frame.
struct RunState {
  std::unique_ptr<AtomicOfstream> jsonl, timings;
  std::unique_ptr<eval::Evaluator> evaluator;
  std::unique_ptr<RangeErrorAccumulator> ranges;
  eval::ReportData report;
  std::uint64_t frame = 0;
  std::size_t obstacles = 0, failed = 0;
  std::set<std::string> scales;
  eval::PointStats point_stats;  // point_stats.json, for `lidarbench compare` (sim vs real)
};

void add_snapshot(RunState& s, double t_s, const LidarFrame& f,
                  const std::vector<eval::GtObject>& gt, const std::string& name,
                  const std::vector<Obstacle>& det) {
  eval::BevSnapshot snap;
  snap.t_s = t_s;
  const std::size_t step = f.points.size() / 20000 + 1;  // keep report_data.json small
  for (std::size_t i = 0; i < f.points.size(); i += step)
    snap.points.emplace_back(f.points[i].x, f.points[i].y, f.points[i].z);
  for (const auto& g : gt) snap.gt.push_back(g.box_sensor);
  snap.det[name] = det;
  s.report.bev.push_back(std::move(snap));
}

void process_frame(RunState& s, const ReplayOptions& o, Detector& det, ReplayFrame& rf,
                   std::size_t n_inputs) {
  rf.frame.index = s.frame;
  s.point_stats.add(rf.frame);
  eval::DetectorFrame df;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    DetectionResult r = det.detect(rf.frame);
    df.obstacles = std::move(r.obstacles);
    df.timings = std::move(r.timings);
  } catch (const std::exception& e) {
    spdlog::warn("frame {} ({}): detector failed: {}", s.frame, rf.source.string(), e.what());
    df.failed = true;
    ++s.failed;
  }
  df.frame_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  for (const Obstacle& ob : df.obstacles)
    s.jsonl->stream() << obstacle_json(s.frame, rf, ob).dump() << '\n';
  s.obstacles += df.obstacles.size();
  for (const StageTiming& t : df.timings)
    s.timings->stream() << s.frame << ',' << t.stage << ',' << t.ms << '\n';
  s.timings->stream() << s.frame << ",total," << df.frame_ms << '\n';
  if (rf.intensity_scale) s.scales.insert(to_string(*rf.intensity_scale));
  if (s.evaluator) {
    const std::string name = rf.source.stem().string() + ".txt";
    const KittiCalib calib = read_kitti_calib(o.calib_dir / name);
    const auto gt = replay_ground_truth(read_kitti_labels(o.labels_dir / name), calib, rf.frame);
    // Only detections the camera could see are scored: KITTI labels nothing outside its view.
    eval::DetectorFrame scored = df;
    scored.obstacles.clear();
    for (const Obstacle& ob : df.obstacles)
      if (in_camera_fov(ob.centre, calib, o.camera_fov_deg)) scored.obstacles.push_back(ob);
    eval::EvalFrame ef;
    ef.frame = s.frame;
    // .pcd/.bin carry no time: frames are taken 0.1 s apart (a 10 Hz sensor, as KITTI's).
    ef.t_s = rf.frame.t_end_s > 0 ? rf.frame.t_end_s : 0.1 * double(s.frame);
    ef.gt = gt;
    ef.detections[o.detector] = scored;
    s.evaluator->add(ef);
    s.ranges->add(gt, scored.obstacles);
    if (s.frame == 0 || s.frame == n_inputs / 2 || s.frame + 1 == n_inputs)
      add_snapshot(s, ef.t_s, rf.frame, gt, o.detector, scored.obstacles);
  }
  ++s.frame;
}

void write_scores(RunState& s, const fs::path& dir, const nlohmann::json& info,
                  const std::string& detector) {
  eval::ReportData& data = s.report;
  data.config_text = info.dump(2);
  eval::write_eval_outputs(dir, s.evaluator->metrics(), s.evaluator->rows(), data);
  // The eval library's by_range is about a target vehicle; replay adds all-object range errors.
  const nlohmann::json replay = {{"range_errors", {{detector, s.ranges->to_json()}}},
                                 {"gate_m", s.evaluator->metrics().config.gate_m}};
  detail::patch_results_and_report(dir, {{"replay", replay}},
                                   "lidarbench detect: " + detector + " on labelled clouds");
}

// A run without obstacles says so; a detector that reports only confirmed tracks also says what
// tracking needs, unless a note has already said why (params_for_inputs).
std::string no_obstacle_note(const ReplayOptions& o, const Prepared& p, const RunState& s) {
  std::string note = "no obstacle in " + std::to_string(s.frame) + " frame(s) of " + o.detector +
                     (s.failed ? " (" + std::to_string(s.failed) + " failed)" : "");
  const int sweeps = confirmation_sweeps(o.detector, p.params);
  if (sweeps > 1 && p.notes.empty())
    note += ": it reports a track after " + std::to_string(sweeps) +
            " sweeps of one time-ordered sequence (unrelated frames: --independent-frames)";
  return note;
}

}  // namespace

ReplaySummary run_replay(const ReplayOptions& o) {
  Prepared p = prepare(o);
  const fs::path out = fs::absolute(o.out_dir).lexically_normal();
  detail::PartialFolder tmp(out);

  RunState s;
  s.jsonl = std::make_unique<AtomicOfstream>(tmp.path() / "detections.jsonl");
  s.timings = std::make_unique<AtomicOfstream>(tmp.path() / "timings.csv");
  s.timings->stream() << "frame,stage,ms\n";
  if (p.scored) {
    s.evaluator = std::make_unique<eval::Evaluator>();
    s.ranges = std::make_unique<RangeErrorAccumulator>(eval::MetricsConfig{});
  }
  for (const ReplayInput& in : p.inputs)
    for (ReplayFrame& rf : read_replay_input(in, p.sensor))
      process_frame(s, o, *p.detector, rf, p.inputs.size());
  s.jsonl->commit();
  s.timings->commit();

  nlohmann::json info = run_info(o, p);
  if (p.scored) write_scores(s, tmp.path(), info, o.detector);
  info["frames"] = s.frame;
  info["obstacles"] = s.obstacles;
  info["failed_frames"] = s.failed;
  info["kitti_intensity_scales"] = s.scales;
  info["status"] = "complete";
  eval::write_point_stats(tmp.path() / eval::kPointStatsJson, s.point_stats);
  write_file_atomic(tmp.path() / "run.json", info.dump(2) + "\n");
  tmp.commit();
  ReplaySummary sum{s.frame, s.obstacles, p.scored, out, p.notes};
  if (s.obstacles == 0 && s.frame > 0) sum.notes.push_back(no_obstacle_note(o, p, s));
  return sum;
}

}  // namespace lb
