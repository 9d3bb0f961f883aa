#pragma once
// A scenario: where and how long to drive, who drives how, which sensors and detectors run,
// what is written and what is asserted. Filled and validated by load_scenario_file().
#include <cstdint>
#include <lb/eval/metrics.hpp>
#include <lb/scenarios/assertions.hpp>
#include <lb/sensors/gnss.hpp>
#include <lb/sensors/lidar_scanner.hpp>
#include <lb/sim/traffic.hpp>
#include <lb/sim/world.hpp>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace lb {

enum class FrameFormat { kNone, kPcd, kBin, kPcap };

struct OutputConfig {
  FrameFormat frames = FrameFormat::kNone;  // write every LiDAR frame in this format
  bool gt = true;                           // gt.csv
  bool gnss = true;                         // gnss.csv, gnss.nmea
  bool report = true;                       // report.html
  bool kitti_tracking = false;              // kitti_tracking/: KITTI tracking layout (dataset.md)
  bool mcap = false;  // run.mcap, a ROS 2 bag of the run (docs/ros2.md); needs frames pcd or bin
};

struct DetectorSpec {
  std::string name;                           // registry name, e.g. "geometric"
  std::string plugin;                         // shared library path ("" = built-in detector)
  std::map<std::string, std::string> params;  // detector parameters (validated by the factory)
};

// Where detections are scored (docs/evaluation.md, "ROI"): the track's drivable area.
struct RoiConfig {
  enum class Kind { kTrack, kNone };
  Kind kind = Kind::kTrack;  // kTrack: road + kerbs + margin_m; kNone: no `roi` figures
  double margin_m = 1.0;     // beyond the kerbs' outer edge, each side [m]
};

struct ScenarioConfig {
  std::string name = "scenario";  // run name: out/<name>/ by default
  std::string file;               // where it was loaded from ("" when built in code)
  std::string track = "monza";    // track name (sim/tracks/NAME.yaml) or path
  // The track `track` names, loaded once by load_scenario_file; null for a config built in
  // code (scenario_track() then loads it by name).
  std::shared_ptr<const Track> track_loaded;
  double start_s_m = 0.0;             // arc length where the ego's centre starts [m]
  double duration_s = 30.0;           // simulated time [s]
  std::uint64_t seed = 1;             // every random draw derives from it
  TrafficConfig traffic;              // SUMO step, lane-change duration, speed profile
  std::vector<VehicleSpec> vehicles;  // start_s_m absolute (start + the vehicle's offset)
  std::string ego = "ego";            // the vehicle carrying the sensors
  std::string target = "van";         // the vehicle the paper's metrics score
  bool lidar_enabled = false;         // a `sensors.lidar` block is present
  LidarConfig lidar;                  // on the ego (mount in the ego's vehicle frame)
  bool gnss_enabled = true;           // an RTK-GNSS receiver on every vehicle
  std::vector<GnssConfig> gnss;       // one per vehicle, in the order of `vehicles`
  std::vector<DetectorSpec> detectors;
  WorldConfig world;  // the `world` block; world.seed = seed unless the block sets its own
  OutputConfig outputs;
  eval::MetricsConfig evaluation;     // the `evaluation` block: warm-up (and defaults)
  RoiConfig roi;                      // evaluation.roi
  bool paper_findings = false;        // evaluation.paper_findings: results.json and the report
                                      // set the run beside the paper's findings (docs/paper.md)
  std::vector<Assertion> assertions;  // checks on results.json after the run (scenario CI)
  // "FILE:LINE: field 'F': why" for what loads but cannot take effect (a step triggered after
  // duration_s, no LiDAR revolution in the run); printed by `run` and `validate`.
  std::vector<std::string> warnings;
};

}  // namespace lb
