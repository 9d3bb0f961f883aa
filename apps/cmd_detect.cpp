// lidarbench detect DETECTOR... INPUT... --out DIR (docs/replay.md).
#include "cmd_detect.hpp"

#include <cstdio>
#include <lb/core/error.hpp>
#include <lb/replay/replay.hpp>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace lb::app {
namespace {

struct DetectArgs {
  std::string detector, config, sensor, out, labels, calib, topic;
  std::vector<std::string> params, inputs;
  std::optional<double> mount_height_m;
  double camera_fov_deg = 90.0;
  bool independent_frames = false;
};

ReplayOptions to_options(const DetectArgs& a) {
  ReplayOptions o;
  if (!a.config.empty()) read_replay_config(a.config, o);
  // Command-line values override the config file's.
  if (!a.detector.empty()) o.detector = a.detector;
  for (const std::string& kv : a.params) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0)
      throw ConfigError("(command line)", 0, "--param", "'" + kv + "': expected key=value");
    o.params[kv.substr(0, eq)] = kv.substr(eq + 1);
  }
  if (!a.sensor.empty()) o.sensor = a.sensor;
  if (a.mount_height_m) o.mount_height_m = a.mount_height_m;
  o.inputs = a.inputs;
  o.out_dir = a.out;
  o.labels_dir = a.labels;
  o.calib_dir = a.calib;
  o.camera_fov_deg = a.camera_fov_deg;
  o.independent_frames = a.independent_frames;
  o.topic = a.topic;
  return o;
}

void run_detect(const DetectArgs& a) {
  const ReplaySummary s = run_replay(to_options(a));
  for (const std::string& note : s.notes) std::fprintf(stderr, "detect: %s\n", note.c_str());
  std::printf("%zu frames, %zu obstacles%s -> %s\n", s.frames, s.obstacles,
              s.scored ? ", scored against labels" : "", s.out_dir.string().c_str());
}

}  // namespace

void add_detect_command(CLI::App& root) {
  auto a = std::make_shared<DetectArgs>();
  CLI::App* c = root.add_subcommand(
      "detect",
      "Run a detector on recorded clouds (VLP-16 .pcap, .pcd, KITTI .bin, ROS 2 .mcap bags, "
      "folders of them); "
      "with --labels/--calib, score against KITTI labels");
  c->add_option("inputs", a->inputs, "cloud files and folders (sorted)")->required();
  c->add_option("--out", a->out, "output folder (created; must not hold files)")->required();
  c->add_option("--detector", a->detector, "registered detector name, e.g. geometric");
  c->add_option("--param", a->params, "detector parameter key=value (repeatable)")
      ->allow_extra_args(false);  // one value per --param, so INPUTs may follow
  c->add_option("--config", a->config, "YAML: detector: {name, params}, sensor, mount_height_m");
  c->add_option(
      "--topic", a->topic,
      ".mcap inputs: the sensor_msgs/msg/PointCloud2 topic (default: the bag's only one)");
  c->add_option("--sensor", a->sensor, "LiDAR model (vlp16, hdl64e, ... or a YAML path)");
  c->add_option("--mount-height", a->mount_height_m, "sensor height over the ground [m]");
  c->add_option("--labels", a->labels, "KITTI label_2 folder (NNNNNN.txt per input stem)");
  c->add_option("--calib", a->calib, "KITTI calib folder (NNNNNN.txt per input stem)");
  c->add_option("--camera-fov", a->camera_fov_deg,
                "with labels: score only detections within this camera FOV [deg]; 0 = all")
      ->check(CLI::Range(0.0, 360.0));
  c->add_flag("--independent-frames", a->independent_frames,
              "the inputs are unrelated frames, not one time-ordered sequence: tracking off");
  c->callback([a] { run_detect(*a); });
}

}  // namespace lb::app
