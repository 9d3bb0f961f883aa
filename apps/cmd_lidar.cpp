// `lidarbench lidar frame --scenario S --time T --out F.pcd|.bin`: one revolution of a scenario.
#include <cstdio>
#include <lb/core/error.hpp>
#include <lb/formats/cloud_io.hpp>
#include <lb/runner/lidar_frame.hpp>
#include <lb/scenarios/scenario_yaml.hpp>
#include <memory>
#include <set>

#include "commands.hpp"

namespace lb::app {
namespace {

struct FrameArgs {
  std::string scenario;
  double time_s = 0.0;
  std::string out;
};

void frame_command(const FrameArgs& a) {
  const std::filesystem::path out(a.out);
  const std::string ext = out.extension().string();
  if (ext != ".pcd" && ext != ".bin")
    throw ConfigError(a.out, 0, "--out", "must end in .pcd or .bin");
  ScenarioConfig cfg =
      load_scenario_file(a.scenario.empty() ? default_scenario_path() : a.scenario);
  if (!cfg.lidar_enabled) cfg.lidar_enabled = true;  // the default VLP-16 roof mount
  const std::filesystem::path work = std::filesystem::temp_directory_path() / "lidarbench_frame";
  const LidarFrame frame = capture_lidar_frame(cfg, a.time_s, work);
  if (!out.parent_path().empty()) std::filesystem::create_directories(out.parent_path());
  if (ext == ".pcd")
    write_pcd(frame, out);
  else
    write_kitti_bin(frame, out);
  std::set<int> rings;
  for (const LidarPoint& p : frame.points) rings.insert(p.ring);
  std::printf("%s: %zu points, %zu rings, sweep %.3f-%.3f s -> %s\n", cfg.name.c_str(),
              frame.points.size(), rings.size(), frame.t_start_s, frame.t_end_s, a.out.c_str());
}

}  // namespace

void add_lidar_commands(CLI::App& root) {
  CLI::App* lidar = root.add_subcommand("lidar", "LiDAR emulator tools");
  lidar->require_subcommand(1);
  auto args = std::make_shared<FrameArgs>();
  CLI::App* frame = lidar->add_subcommand("frame", "Write one revolution of a scenario");
  frame->add_option("--scenario", args->scenario, "Scenario file (default: the paper's run)");
  frame->add_option("--time", args->time_s, "Simulation time inside the revolution [s]")
      ->required();
  frame->add_option("--out", args->out, "Output .pcd or .bin file")->required();
  frame->callback([args] { frame_command(*args); });
}

}  // namespace lb::app
