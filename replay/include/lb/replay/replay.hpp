#pragma once
// Replay of recorded point clouds through a detector (`lidarbench detect`, docs/replay.md):
// input discovery (.pcap, .pcd, KITTI .bin, folders of them), intensity normalisation, sensor
// mounting and ring layout, KITTI labels as ground truth, the detections.jsonl writer and
// scoring of labelled frames with the evaluation library.
#include <Eigen/Geometry>
#include <filesystem>
#include <lb/core/types.hpp>
#include <lb/detectors/detector.hpp>
#include <lb/eval/metrics.hpp>
#include <lb/formats/kitti.hpp>
#include <lb/sensors/lidar_spec.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace lb {

enum class CloudFormat { kPcap, kPcd, kKittiBin, kMcap };
const char* to_string(CloudFormat f);

struct ReplayInput {
  std::filesystem::path path;
  CloudFormat format = CloudFormat::kPcd;
  std::string topic;  // .mcap: the sensor_msgs/msg/PointCloud2 topic ("" = the only one)
};

// Files as given, folders expanded to their .pcap/.pcd/.bin/.mcap files (sorted by name, not
// recursive). ConfigError for a missing path, an unknown extension, a folder without clouds,
// no inputs at all, a .bin whose size is not a multiple of 16 bytes or a .pcd with a bad
// header (checked here, cheaply, so a bad run stops before anything is written).
std::vector<ReplayInput> discover_inputs(const std::vector<std::string>& paths);

// Intensity of KITTI .bin files: read_kitti_bin() scales the stored float by 255. The stored
// values are taken as 0..1 when their maximum is <= 1.0 (so the scaled maximum <= 255), else as
// already 0..255 (the scaling is undone). Returns the detected scale.
enum class IntensityScale { kUnit, k255 };
const char* to_string(IntensityScale s);
IntensityScale normalise_kitti_intensity(LidarFrame& frame);

// Sets LidarPoint::ring from the point's elevation (the ring, by elevation, of the spec's nearest
// laser). Only for clouds
// whose rings are all 0 (a file without a ring field); returns false when it left them alone.
bool assign_rings_from_elevation(LidarFrame& frame, const LidarSpec& spec);

struct ReplaySensor {
  std::optional<LidarSpec> spec;         // ring layout (and the pcap decoder's laser table)
  std::optional<double> mount_height_m;  // optical centre over the ground [m]
};

// One frame read from an input: a .pcd/.bin file is one frame, a .pcap one per revolution, an
// .mcap (ROS 2 bag) one per PointCloud2 message of the topic.
struct ReplayFrame {
  std::filesystem::path source;
  std::size_t source_frame = 0;  // index within the source file
  LidarFrame frame;
  std::optional<IntensityScale> intensity_scale;  // .bin only
  bool rings_assigned = false;                    // rings set from elevation
};

// Reads one input (ConfigError for a malformed file) and applies the sensor: mount height
// (height_above_ground_m and T_vehicle_sensor z), rings from elevation when the spec is given.
std::vector<ReplayFrame> read_replay_input(const ReplayInput& in, const ReplaySensor& sensor);

// The PointCloud2 messages of an .mcap input's topic, in file order (the sensor not applied).
// ConfigError naming the file and "--topic" when the topic is missing, not PointCloud2, or
// (topic "") the bag has no or several PointCloud2 topics; naming the message for a bad one.
std::vector<ReplayFrame> read_mcap_clouds(const ReplayInput& in);

// One obstacle per line: {"frame", "source", "source_frame", "id", "centre", "size", "yaw",
// "class", "confidence", "points"}.
nlohmann::json obstacle_json(std::uint64_t frame, const ReplayFrame& rf, const Obstacle& o);

// Centre and size errors of associated (gate) detections by the ground truth's range bin;
// results.json "replay" block (the eval library's by_range needs a target, replay has none).
class RangeErrorAccumulator {
 public:
  explicit RangeErrorAccumulator(eval::MetricsConfig config);
  void add(const std::vector<eval::GtObject>& gt, const std::vector<Obstacle>& det);
  nlohmann::json to_json() const;

 private:
  struct Bin {
    std::size_t gt = 0, matched = 0;
    std::vector<double> dx, dy, dl, dw, dh;
  };
  eval::MetricsConfig config_;
  std::vector<Bin> bins_;
};

// Whether a LiDAR-frame point lies in front of the rectified camera within a horizontal field
// of view (full angle [deg]; <= 0: everywhere). KITTI labels only objects seen by the camera.
bool in_camera_fov(const Eigen::Vector3d& p_velo, const KittiCalib& calib, double fov_deg);

// Ground truth of one labelled frame; n_points = points inside each box.
std::vector<eval::GtObject> replay_ground_truth(const std::vector<KittiObject>& labels,
                                                const KittiCalib& calib, const LidarFrame& frame);

struct ReplayOptions {
  std::string detector;  // registry name
  DetectorParams params;
  std::string sensor;                    // model name or YAML path; "" = none
  std::optional<double> mount_height_m;  // [m]
  std::vector<std::string> inputs;       // files and folders
  std::filesystem::path out_dir;
  std::filesystem::path labels_dir, calib_dir;  // both or neither
  double camera_fov_deg = 90.0;     // scored detections: centre within this camera FOV [deg]; 0 all
  std::string config_file;          // the --config file ("" none)
  bool independent_frames = false;  // the inputs are not one time-ordered sequence (KITTI
                                    // object frames): detectors run without temporal state
  std::string topic;                // .mcap inputs: the PointCloud2 topic ("" = the bag's only one)
};

// Fills `out` from a --config YAML (detector: {name, params}, sensor, mount_height_m);
// ConfigError naming file:line:field.
void read_replay_config(const std::string& file, ReplayOptions& out);

struct ReplaySummary {
  std::size_t frames = 0;
  std::size_t obstacles = 0;
  bool scored = false;
  std::filesystem::path out_dir;
  std::vector<std::string> notes;  // what the user should know: tracking off, no obstacle
};

// Validates everything it can first, then writes into a temporary folder beside out_dir that
// is renamed to out_dir when complete (removed on any error, so a failed run leaves nothing).
// ConfigError for bad input (exit 2), RuntimeError for a failure at run time.
ReplaySummary run_replay(const ReplayOptions& options);

}  // namespace lb
