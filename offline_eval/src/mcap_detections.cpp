// Offline evaluation input from a ROS 2 bag, per run frame (offline_eval.hpp,
// DetectionsFormat::kMcap; docs/ros2.md): the boxes of one topic, found by the channel's schema
// name: Autoware's DetectedObjects (autoware_perception_msgs, the older
// autoware_auto_perception_msgs, tier4_perception_msgs' DetectedObjectsWithFeature) or
// visualization_msgs MarkerArray CUBEs.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <lb/core/error.hpp>
#include <lb/offline_eval/offline_eval.hpp>
#include <lb/runner/mcap_export.hpp>
#include <lb/sensors/mcap.hpp>
#include <lb/sensors/ros2_msgs.hpp>
#include <lb/sensors/ros2_objects.hpp>
#include <vector>

#include <lb/sensors/ros2_boxes.hpp>

namespace lb {
namespace {

constexpr std::int64_t kStampTolerance_ns = 1000000;  // a stamp within 1 ms names a frame

// The run frame whose sweep end or start is `stamp_ns`, the start tried first when
// `start_first` (Autoware's detectors copy the cloud's stamp, the sweep start; consecutive
// sweeps share an instant, the end of one being the start of the next); -1 when none.
long frame_of(const RunFrames& rf, std::uint64_t stamp_ns, bool start_first) {
  for (const bool end : {!start_first, start_first})
    for (std::size_t i = 0; i < rf.frames.size(); ++i) {
      const double t = end ? rf.sweeps[i].t_end_s : rf.sweeps[i].t_start_s;
      const auto d = std::int64_t(ros2::ns_of_s(t)) - std::int64_t(stamp_ns);
      if (std::llabs(d) <= kStampTolerance_ns) return static_cast<long>(i);
    }
  return -1;
}

Obstacle obstacle_of(const ros2::Marker& m) {
  Obstacle o;
  o.id = m.id;
  o.centre = {m.position.x, m.position.y, m.position.z};
  o.length_m = m.scale.x;
  o.width_m = m.scale.y;
  o.height_m = m.scale.z;
  o.yaw_rad = ros2::yaw_of(m.orientation);
  return o;
}

// Where a message's boxes go: the frame its stamp names, moved into the LiDAR frame.
class Placer {
 public:
  Placer(const std::string& file, const RunFrames& rf, ExternalDetections& out)
      : file_(file), rf_(rf), out_(out), T_sensor_vehicle_(rf.mount.T_vehicle_sensor.inverse()) {}

  // The frame index of `h`'s stamp; ConfigError naming `where` when it is none.
  std::uint64_t frame(const ros2::Header& h, const std::string& where, bool start_first) const {
    const long k = frame_of(rf_, ros2::ns_of(h.stamp), start_first);
    if (k < 0)
      throw ConfigError(
          file_, 0, where,
          "stamp " + std::to_string(ros2::ns_of(h.stamp)) + " ns is no frame's sweep end or start");
    return rf_.frames[std::size_t(k)].frame;
  }

  void add(std::uint64_t frame, const std::string& frame_id, const std::string& where, Obstacle o) {
    if (frame_id == kMcapBaseFrame) {
      o.centre = T_sensor_vehicle_ * o.centre;
      if (o.yaw_rad)
        *o.yaw_rad +=
            std::atan2(T_sensor_vehicle_.rotation()(1, 0), T_sensor_vehicle_.rotation()(0, 0));
    } else if (frame_id != kMcapLidarFrame) {
      throw ConfigError(file_, 0, where,
                        "frame_id '" + frame_id + "': " + kMcapLidarFrame + " or " +
                            kMcapBaseFrame + " expected");
    }
    out_.by_frame[frame].push_back(o);
    out_.origin.emplace(frame, ExternalDetections::Origin{file_, 0});
    ++out_.n_obstacles;
  }

 private:
  const std::string& file_;
  const RunFrames& rf_;
  ExternalDetections& out_;
  Pose T_sensor_vehicle_;
};

const std::string kMarkers = "visualization_msgs/msg/MarkerArray";
const std::string kWithFeature = "tier4_perception_msgs/msg/DetectedObjectsWithFeature";

// The message's boxes into `placer`; std::invalid_argument from the CDR decoders, ConfigError
// for a box lidarbench cannot score.
void place_message(const std::string& type, const std::string& cdr, const std::string& where,
                   Placer& placer) {
  if (type == kMarkers) {
    for (const ros2::Marker& m : ros2::decode_marker_array(cdr).markers) {
      if (m.action != ros2::Marker::kAdd || m.type != ros2::Marker::kCube) continue;
      placer.add(placer.frame(m.header, where, false), m.header.frame_id, where, obstacle_of(m));
    }
    return;
  }
  ros2::DetectedObjects msg;
  std::vector<const ros2::PointCloud2*> clusters;
  ros2::DetectedObjectsWithFeature with_feature;
  if (type == kWithFeature) {
    with_feature = ros2::decode_detected_objects_with_feature(cdr);
    msg.header = with_feature.header;
    for (const ros2::DetectedObjectWithFeature& f : with_feature.feature_objects) {
      msg.objects.push_back(f.object);
      clusters.push_back(&f.cluster);
    }
  } else {
    msg = ros2::decode_detected_objects(cdr);
  }
  const std::uint64_t frame = placer.frame(msg.header, where, true);
  for (std::size_t i = 0; i < msg.objects.size(); ++i) {
    const std::string at = "object " + std::to_string(i);
    Obstacle o;
    try {
      o = ros2::obstacle_of(msg.objects[i], clusters.empty() ? nullptr : clusters[i]);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(at + " " + e.what());
    }
    o.id = static_cast<int>(i);
    placer.add(frame, msg.header.frame_id, where + " " + at, o);
  }
}

// A .mcap file, or a folder holding exactly one (what `ros2 bag record -s mcap -o DIR` makes).
std::filesystem::path bag_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_directory(path, ec)) return path;
  std::vector<std::filesystem::path> found;
  for (const auto& e : std::filesystem::directory_iterator(path, ec))
    if (e.path().extension() == ".mcap") found.push_back(e.path());
  if (found.size() != 1)
    throw ConfigError(path.string(), 0, "--detections",
                      "a folder holding " + std::to_string(found.size()) +
                          " .mcap files: one expected (or name the bag file)");
  return found[0];
}

}  // namespace

ExternalDetections read_mcap_detections(const std::filesystem::path& path, const std::string& topic,
                                        const RunFrames& rf) {
  const std::filesystem::path bag = bag_file(path);
  const std::string file = bag.string();
  const std::string supported = "autoware_perception_msgs/msg/DetectedObjects, " +
                                std::string(ros2::kAutoDetectedObjectsName) + ", " + kWithFeature +
                                " or " + kMarkers;
  if (topic.empty())
    throw ConfigError(file, 0, "--topic", "missing: the topic of boxes (" + supported + ")");
  McapReadOptions opt;
  opt.topic = topic;
  const McapFile f = read_mcap(bag, opt);
  const McapChannel* ch = find_channel(f, topic);
  if (!ch) throw ConfigError(file, 0, "--topic", "no topic '" + topic + "' in the bag");
  const auto s = f.schemas.find(ch->schema_id);
  const std::string type = s == f.schemas.end() ? std::string("no schema") : s->second.name;
  if (type != ros2::detected_objects_type().name && type != ros2::kAutoDetectedObjectsName &&
      type != kWithFeature && type != kMarkers)
    throw ConfigError(file, 0, "--topic",
                      "'" + topic + "' is " + type + ", not one of " + supported);
  ExternalDetections out;
  Placer placer(file, rf, out);
  for (std::size_t i = 0; i < f.messages.size(); ++i) {
    const std::string where = "message " + std::to_string(i) + " of " + topic;
    try {
      place_message(type, f.messages[i].data, where, placer);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(file, 0, where, e.what());
    }
  }
  return out;
}

}  // namespace lb
