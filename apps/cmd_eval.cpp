// lidarbench eval: offline evaluation of external detections (docs/offline_eval.md).
#include "cmd_eval.hpp"

#include <cstdio>
#include <lb/core/error.hpp>
#include <lb/offline_eval/offline_eval.hpp>
#include <memory>
#include <string>

namespace lb::app {
namespace {

struct EvalArgs {
  std::string run_dir, detections, name = "mine", format = "kitti", out, topic;
};

void run_eval(const EvalArgs& a) {
  OfflineEvalOptions o;
  o.run_dir = a.run_dir;
  o.detections = a.detections;
  o.name = a.name;
  o.topic = a.topic;
  const std::optional<DetectionsFormat> f = detections_format_from_string(a.format);
  if (!f)
    throw ConfigError("(command line)", 0, "--format", "'" + a.format + "': kitti, csv or mcap");
  o.format = *f;
  o.out_dir = a.out;
  const OfflineEvalSummary s = run_offline_eval(o);
  const auto& d = s.metrics.detectors.at(o.name);
  const auto show = [](const std::optional<double>& v) {
    return v ? std::to_string(*v) : std::string("-");
  };
  std::printf("%zu frames (%zu with detections), %zu obstacles; availability %s (rtk %s) -> %s\n",
              s.frames, s.frames_with_detections, s.obstacles,
              show(d.exact.target.availability).c_str(), show(d.rtk.target.availability).c_str(),
              s.out_dir.string().c_str());
}

}  // namespace

void add_eval_command(CLI::App& root) {
  auto a = std::make_shared<EvalArgs>();
  CLI::App* c = root.add_subcommand(
      "eval",
      "Score detections an external program made from a run's exported frames "
      "(run_dir/frames/NNNNNN.pcd|bin) with the built-in evaluation and report");
  c->add_option("RUN_DIR", a->run_dir, "a finished simulated run folder")->required();
  c->add_option("--detections", a->detections,
                "kitti: folder of NNNNNN.txt (LiDAR-frame KITTI lines); csv: a file or a folder "
                "holding detections.csv; mcap: a ROS 2 bag")
      ->required();
  c->add_option("--name", a->name, "detector name in the results (default mine)");
  c->add_option("--format", a->format, "kitti (default), csv or mcap (a ROS 2 bag: --topic)");
  c->add_option("--topic", a->topic,
                "mcap: the topic of Autoware's DetectedObjects (autoware_perception_msgs, "
                "autoware_auto_perception_msgs, tier4 ...WithFeature) or of MarkerArray CUBE "
                "boxes (docs/ros2.md)");
  c->add_option("--out", a->out, "output folder (default RUN_DIR/offline/NAME)");
  c->callback([a] { run_eval(*a); });
}

}  // namespace lb::app
