// export_mcap: a run folder as a ROS 2 bag (mcap_export.hpp, docs/ros2.md). The small messages
// (tf, markers, GNSS, errors) are gathered first and merged by log time with the clouds, which
// are read and written one frame at a time so a long run does not sit in memory.
#include <algorithm>
#include <cstdio>
#include <lb/core/atomic_file.hpp>
#include <lb/core/error.hpp>
#include <lb/core/progress.hpp>
#include <lb/formats/cloud_io.hpp>
#include <lb/runner/mcap_export.hpp>

#include "mcap_export_inputs.hpp"

namespace lb {
namespace fs = std::filesystem;
using detail::BagMessage;

namespace {

// rosbag2's offered_qos_profiles (YAML, Humble layout): reliable, keep-last; /tf_static
// transient-local so that `ros2 bag play` latches it as tf2 expects. Durations: "infinite".
std::string qos_profile(bool transient_local) {
  const char* inf = "    sec: 9223372036\n    nsec: 854775807\n";
  return std::string("- history: 3\n  depth: ") + (transient_local ? "1" : "10") +
         "\n  reliability: 1\n  durability: " + (transient_local ? "1" : "2") + "\n  deadline:\n" +
         inf + "  lifespan:\n" + inf + "  liveliness: 1\n" + "  liveliness_lease_duration:\n" +
         inf + "  avoid_ros_namespace_conventions: false\n";
}

// The writer with one schema per type and one channel per topic, created at first use.
class Bag {
 public:
  Bag(std::ostream& out, const McapExportOptions& o)
      : w_(out,
           McapWriterConfig{"ros2", "lidarbench 0.1.0", o.chunk_size_bytes, o.compression, 3}) {}
  void write(const BagMessage& m) {
    w_.write(channel(m.topic, m.type), m.log_ns, m.log_ns, m.data);
    ++counts_[m.topic];
  }
  void finish() { w_.finish(); }
  std::uint64_t bytes() const { return w_.bytes_written(); }
  const std::map<std::string, std::uint64_t>& counts() const { return counts_; }

 private:
  std::uint16_t channel(const std::string& topic, ros2::MessageType (*type)()) {
    const auto it = channels_.find(topic);
    if (it != channels_.end()) return it->second;
    const ros2::MessageType t = type();
    auto s = schemas_.find(t.name);
    if (s == schemas_.end())
      s = schemas_.emplace(t.name, w_.add_schema(t.name, "ros2msg", t.definition)).first;
    const std::uint16_t id = w_.add_channel(
        s->second, topic, "cdr", {{"offered_qos_profiles", qos_profile(topic == "/tf_static")}});
    channels_[topic] = id;
    return id;
  }

  McapWriter w_;
  std::map<std::string, std::uint16_t> schemas_, channels_;
  std::map<std::string, std::uint64_t> counts_;
};

std::vector<BagMessage> small_messages(const fs::path& dir, const RunFrames& rf) {
  std::vector<BagMessage> all;
  const auto add = [&all](std::vector<BagMessage> v) {
    all.insert(all.end(), std::make_move_iterator(v.begin()), std::make_move_iterator(v.end()));
  };
  all.push_back(detail::tf_static_message(rf.mount));
  add(detail::tf_messages(dir / "trajectories.csv", rf.ego));
  add(detail::ground_truth_markers(rf));
  add(detail::detector_messages(dir, rf));
  add(detail::gnss_fixes(dir / "gnss.csv", rf.ego));
  add(detail::target_errors(dir / "per_frame.csv"));
  // By log time; ties keep the order above (stable), so the file is the same every time.
  std::stable_sort(all.begin(), all.end(),
                   [](const BagMessage& a, const BagMessage& b) { return a.log_ns < b.log_ns; });
  return all;
}

fs::path frame_file(const fs::path& dir, const std::string& format, std::uint64_t frame) {
  char name[48];
  std::snprintf(name, sizeof name, "%06llu.%s", static_cast<unsigned long long>(frame),
                format.c_str());
  return dir / "frames" / name;
}

// Checks every frame file is there before anything is written.
bool check_frames(const fs::path& dir, const RunFrames& rf) {
  if (rf.frames_format != "pcd" && rf.frames_format != "bin") return false;
  for (const eval::EvalFrame& f : rf.frames) {
    const fs::path p = frame_file(dir, rf.frames_format, f.frame);
    if (!fs::is_regular_file(p))
      throw ConfigError(p.string(), 0, "", "missing: the run's lidar_frames.json lists this frame");
  }
  return true;
}

BagMessage cloud_message(const fs::path& dir, const RunFrames& rf, std::size_t i) {
  const fs::path p = frame_file(dir, rf.frames_format, rf.frames[i].frame);
  const LidarFrame f = rf.frames_format == "pcd" ? read_pcd(p) : read_kitti_bin(p);
  // Stamped at the sweep start (point time is since then, as velodyne_pointcloud stamps);
  // logged at the sweep end, when the whole revolution exists.
  const ros2::Header h{ros2::time_of_ns(ros2::ns_of_s(rf.sweeps[i].t_start_s)), kMcapLidarFrame};
  return {ros2::ns_of_s(rf.sweeps[i].t_end_s), kMcapCloudTopic, ros2::point_cloud2_type,
          ros2::encode(ros2::to_point_cloud2(f, h))};
}

}  // namespace

McapExportSummary export_mcap(const McapExportOptions& o) {
  const RunFrames rf = load_run_frames(o.run_dir);
  const bool clouds = check_frames(o.run_dir, rf);
  const std::vector<BagMessage> small = small_messages(o.run_dir, rf);
  McapExportSummary s;
  s.out_file = o.out_file.empty() ? o.run_dir / "run.mcap" : o.out_file;
  AtomicOfstream out(s.out_file, true);
  Bag bag(out.stream(), o);
  Progress progress("export mcap", double(rf.frames.size()), "frames", o.progress && clouds);
  std::size_t next = 0;
  for (std::size_t i = 0; clouds && i < rf.frames.size(); ++i) {
    BagMessage cloud = cloud_message(o.run_dir, rf, i);
    for (; next < small.size() && small[next].log_ns <= cloud.log_ns; ++next)
      bag.write(small[next]);
    bag.write(cloud);
    ++s.frames;
    progress.update(double(i + 1));
  }
  for (; next < small.size(); ++next) bag.write(small[next]);
  progress.finish();
  bag.finish();
  out.commit();
  s.messages = bag.counts();
  s.bytes = bag.bytes();
  return s;
}

}  // namespace lb
