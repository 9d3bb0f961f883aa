// Replay input from a ROS 2 bag in MCAP: the PointCloud2 messages of one topic as frames
// (docs/ros2.md, "Your own recording").
#include <lb/core/error.hpp>
#include <lb/replay/replay.hpp>
#include <lb/sensors/mcap.hpp>
#include <lb/sensors/ros2_msgs.hpp>
#include <set>

namespace lb {

std::vector<ReplayFrame> read_mcap_clouds(const ReplayInput& in) {
  const std::string file = in.path.string();
  const std::string kType = ros2::point_cloud2_type().name;
  McapReadOptions opt;
  if (in.topic.empty())
    opt.schema_name = kType;
  else
    opt.topic = in.topic;
  const McapFile bag = read_mcap(in.path, opt);
  std::set<std::string> clouds;  // every PointCloud2 topic, for the messages below
  for (const auto& [id, ch] : bag.channels) {
    const auto s = bag.schemas.find(ch.schema_id);
    if (s != bag.schemas.end() && s->second.name == kType) clouds.insert(ch.topic);
  }
  std::string known;
  for (const std::string& t : clouds) known += (known.empty() ? "" : ", ") + t;
  if (in.topic.empty() && clouds.size() != 1)
    throw ConfigError(file, 0, "--topic",
                      clouds.empty() ? "the bag has no sensor_msgs/msg/PointCloud2 topic"
                                     : "the bag has several PointCloud2 topics: " + known);
  if (!in.topic.empty() && !clouds.count(in.topic))
    throw ConfigError(file, 0, "--topic",
                      "no PointCloud2 topic '" + in.topic + "' in the bag" +
                          (known.empty() ? std::string() : " (it has " + known + ")"));
  std::vector<ReplayFrame> out;
  for (std::size_t i = 0; i < bag.messages.size(); ++i) {
    const McapMessage& m = bag.messages[i];
    ReplayFrame rf;
    rf.source = in.path;
    rf.source_frame = i;
    try {
      rf.frame = ros2::from_point_cloud2(ros2::decode_point_cloud2(m.data));
    } catch (const std::invalid_argument& e) {
      throw ConfigError(
          file, 0,
          "message " + std::to_string(i) + " (log time " + std::to_string(m.log_time_ns) + " ns)",
          e.what());
    }
    out.push_back(std::move(rf));
  }
  return out;
}

}  // namespace lb
