// The run folder as a ROS 2 bag (scenarios/include/lb/runner/mcap_export.hpp): a 1 s run
// with outputs.mcap writes run.mcap; every channel and message count is checked against the run
// folder (and by Foxglove's readers, the DetectedObjects box by box), the export is
// byte-identical, the clouds equal the PCD frames, and `detect --topic` on the bag gives the
// detections the frames give.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <lb/core/error.hpp>
#include <lb/formats/cloud_io.hpp>
#include <lb/offline_eval/offline_eval.hpp>
#include <lb/replay/replay.hpp>
#include <lb/runner/mcap_export.hpp>
#include <lb/runner/runner.hpp>
#include <lb/scenarios/scenario_yaml.hpp>
#include <lb/sensors/mcap.hpp>
#include <lb/sensors/ros2_msgs.hpp>
#include <lb/sensors/ros2_objects.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>

#include "bagged_run.hpp"
#include "test_util.hpp"

namespace fs = std::filesystem;
namespace ros2 = lb::ros2;

namespace {

const fs::path& kDir = lb_test::kBagDir;
const fs::path& kRun = lb_test::kBagRun;

std::map<std::string, std::uint64_t> counts_by_topic(const lb::McapFile& f) {
  std::map<std::string, std::uint64_t> n;
  for (const lb::McapMessage& m : f.messages) ++n[f.channels.at(m.channel_id).topic];
  return n;
}

// Rows of a CSV column's values (no quoting in these files).
std::vector<std::string> column(const fs::path& file, const std::string& name) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  std::size_t c = 0;
  for (std::size_t at = 0, k = 0;; ++k) {
    const std::size_t comma = line.find(',', at);
    if (line.substr(at, comma - at) == name) c = k;
    if (comma == std::string::npos) break;
    at = comma + 1;
  }
  std::vector<std::string> out;
  while (std::getline(in, line)) {
    std::size_t at = 0;
    for (std::size_t k = 0; k < c; ++k) at = line.find(',', at) + 1;
    out.push_back(line.substr(at, line.find(',', at) - at));
  }
  return out;
}

}  // namespace

class McapExport : public lb_test::BaggedRun {};

TEST_F(McapExport, RunWritesABagWithEveryChannel) {
  const lb::McapFile f = lb::read_mcap(kRun / "run.mcap");
  EXPECT_EQ(f.profile, "ros2");
  const lb::RunFrames rf = lb::load_run_frames(kRun);
  ASSERT_GE(rf.frames.size(), 5u);
  std::set<std::string> ticks;
  for (const std::string& t : column(kRun / "trajectories.csv", "t_s")) ticks.insert(t);
  const std::vector<std::string> gnss = column(kRun / "gnss.csv", "vehicle");
  const auto in_gnss = [&](const char* v) { return std::count(gnss.begin(), gnss.end(), v); };
  std::uint64_t matched = 0;
  const std::vector<std::string> m = column(kRun / "per_frame.csv", "matched");
  for (const std::string& v : m) matched += v == "1";
  std::map<std::string, std::uint64_t> expected = {
      {lb::kMcapCloudTopic, rf.frames.size()},
      {"/tf", ticks.size()},
      {"/tf_static", 1},
      {"/perception/ground_truth/markers", rf.frames.size()},
      {"/perception/geometric/markers", rf.frames.size()},
      {"/perception/geometric/objects", rf.frames.size()},
      {"/sensing/gnss/ego/nav_sat_fix", in_gnss("ego")},
      {"/sensing/gnss/van/nav_sat_fix", in_gnss("van")}};
  if (matched) expected["/perception/geometric/target_error"] = matched;
  EXPECT_EQ(counts_by_topic(f), expected);
  // The schemas and encodings of the ros2 profile.
  std::map<std::string, std::string> types;
  for (const auto& [id, ch] : f.channels) {
    EXPECT_EQ(ch.message_encoding, "cdr");
    EXPECT_EQ(f.schemas.at(ch.schema_id).encoding, "ros2msg");
    EXPECT_EQ(ch.metadata.count("offered_qos_profiles"), 1u);
    types[ch.topic] = f.schemas.at(ch.schema_id).name;
  }
  EXPECT_EQ(types[lb::kMcapCloudTopic], "sensor_msgs/msg/PointCloud2");
  EXPECT_EQ(types["/tf"], "tf2_msgs/msg/TFMessage");
  EXPECT_EQ(types["/perception/geometric/markers"], "visualization_msgs/msg/MarkerArray");
  EXPECT_EQ(types["/perception/geometric/objects"], "autoware_perception_msgs/msg/DetectedObjects");
  EXPECT_EQ(types["/sensing/gnss/van/nav_sat_fix"], "sensor_msgs/msg/NavSatFix");
  // Summary: statistics and chunk indexes agree with what was read.
  ASSERT_TRUE(f.statistics);
  EXPECT_EQ(f.statistics->message_count, f.messages.size());
  EXPECT_EQ(f.statistics->chunk_count, f.chunks);
  EXPECT_EQ(f.chunk_indexes.size(), f.chunks);
  EXPECT_GT(f.chunks, 1u);  // ~1 MiB chunks, 0.7 MB a cloud
  for (const auto& [id, n] : f.statistics->channel_message_counts)
    EXPECT_EQ(n, expected[f.channels.at(id).topic]);
  for (std::size_t i = 1; i < f.messages.size(); ++i)
    EXPECT_LE(f.messages[i - 1].log_time_ns, f.messages[i].log_time_ns);
}

// An independent reader: the MCAP authors' @mcap/core and Foxglove's ros2msg/CDR decoders
// (tools/foxglove/check_mcap.mjs; ./lidarbench test installs them) read the bag as Foxglove
// would: summary, chunk and message indexes, CRCs, and every message decoded by its schema.
TEST_F(McapExport, FoxglovesReadersDecodeEveryMessage) {
  const std::string tools = std::string(LB_SOURCE_DIR) + "/tools/foxglove";
  if (std::system("command -v node >/dev/null 2>&1") != 0 ||
      !fs::exists(tools + "/node_modules/@mcap/core"))
    GTEST_SKIP() << "node or tools/foxglove/node_modules missing: ./lidarbench test installs them";
  const lb_test::Captured r =
      lb_test::capture("node " + tools + "/check_mcap.mjs " + (kRun / "run.mcap").string());
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const lb::McapFile f = lb::read_mcap(kRun / "run.mcap");
  EXPECT_EQ(j["profile"], "ros2");
  EXPECT_EQ(j["chunks"].get<std::size_t>(), f.chunks);
  EXPECT_EQ(j["statistics_messages"].get<std::size_t>(), f.messages.size());
  EXPECT_EQ(j["decoded"].get<std::size_t>(), f.messages.size());
  // PointCloud2 datatypes: FLOAT32 = 7, UINT16 = 4 (sensor_msgs/msg/PointField).
  EXPECT_EQ(j["cloud_fields"], "x:0:7 y:4:7 z:8:7 intensity:12:7 ring:16:4 time:20:7");
  std::map<std::string, std::uint64_t> counts;
  for (const auto& [topic, t] : j["topics"].items()) {
    counts[topic] = t["count"].get<std::uint64_t>();
    EXPECT_EQ(t["statistics_count"], t["count"]) << topic;
    EXPECT_EQ(t["encoding"], "cdr") << topic;
  }
  EXPECT_EQ(counts, counts_by_topic(f));
  // The DetectedObjects: as many objects as lidarbench's decoder reads, the first one's box.
  const std::string objects = "/perception/geometric/objects";
  std::size_t n = 0;
  std::optional<ros2::DetectedObject> first;
  for (const lb::McapMessage& m : f.messages) {
    if (f.channels.at(m.channel_id).topic != objects) continue;
    const ros2::DetectedObjects d = ros2::decode_detected_objects(m.data);
    n += d.objects.size();
    if (!first && !d.objects.empty()) first = d.objects[0];
  }
  ASSERT_TRUE(first);
  const nlohmann::json& o = j["topics"][objects];
  EXPECT_EQ(o["objects"].get<std::size_t>(), n);
  const ros2::Vector3& p = first->kinematics.position;
  EXPECT_EQ(o["first_object"]["position"], nlohmann::json({p.x, p.y, p.z}));
  const ros2::Vector3& d = first->shape.dimensions;
  EXPECT_EQ(o["first_object"]["dimensions"], nlohmann::json({d.x, d.y, d.z}));
  EXPECT_EQ(o["first_object"]["existence_probability"].get<double>(),
            double(first->existence_probability));
  // A cut-short copy is refused by the same reader: the check can fail.
  const fs::path cut = kDir / "cut.mcap";
  const std::string bytes = lb_test::slurp(kRun / "run.mcap");
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  EXPECT_EQ(lb_test::capture("node " + tools + "/check_mcap.mjs " + cut.string() + " 2>&1").code,
            1);
}

TEST_F(McapExport, CloudsAreTheFramesWithPointXyzirt) {
  const lb::McapFile f = lb::read_mcap(kRun / "run.mcap", {lb::kMcapCloudTopic, {}});
  const lb::RunFrames rf = lb::load_run_frames(kRun);
  ASSERT_EQ(f.messages.size(), rf.frames.size());
  const ros2::PointCloud2 c = ros2::decode_point_cloud2(f.messages[0].data);
  std::vector<std::string> names;
  for (const ros2::PointField& pf : c.fields) names.push_back(pf.name);
  EXPECT_EQ(names, (std::vector<std::string>{"x", "y", "z", "intensity", "ring", "time"}));
  EXPECT_EQ(c.header.frame_id, lb::kMcapLidarFrame);
  EXPECT_EQ(ros2::ns_of(c.header.stamp), ros2::ns_of_s(rf.sweeps[0].t_start_s));
  EXPECT_EQ(f.messages[0].log_time_ns, ros2::ns_of_s(rf.sweeps[0].t_end_s));
  char name[32];
  std::snprintf(name, sizeof name, "%06llu.pcd",
                static_cast<unsigned long long>(rf.frames[0].frame));
  const lb::LidarFrame pcd = lb::read_pcd(kRun / "frames" / name);
  const lb::LidarFrame back = ros2::from_point_cloud2(c);
  ASSERT_EQ(back.points.size(), pcd.points.size());
  for (std::size_t i = 0; i < pcd.points.size(); i += 97) {
    EXPECT_EQ(back.points[i].x, pcd.points[i].x);
    EXPECT_EQ(back.points[i].ring, pcd.points[i].ring);
    EXPECT_EQ(back.points[i].time_s, pcd.points[i].time_s);
  }
}

TEST_F(McapExport, ExportIsByteIdentical) {
  lb::McapExportOptions o;
  o.run_dir = kRun;
  o.out_file = kDir / "again.mcap";
  o.progress = false;
  const lb::McapExportSummary s = lb::export_mcap(o);
  EXPECT_EQ(s.out_file, kDir / "again.mcap");
  EXPECT_EQ(lb_test::slurp(kDir / "again.mcap"), lb_test::slurp(kRun / "run.mcap"));
  EXPECT_EQ(s.bytes, fs::file_size(kRun / "run.mcap"));
}

TEST_F(McapExport, GroundTruthMarkersStartWithDeleteAll) {
  const lb::McapFile f = lb::read_mcap(kRun / "run.mcap", {"/perception/ground_truth/markers", {}});
  const lb::RunFrames rf = lb::load_run_frames(kRun);
  ASSERT_EQ(f.messages.size(), rf.frames.size());
  const ros2::MarkerArray a = ros2::decode_marker_array(f.messages[0].data);
  ASSERT_EQ(a.markers.size(), 1 + rf.frames[0].gt.size());
  EXPECT_EQ(a.markers[0].action, ros2::Marker::kDeleteAll);
  const lb::Box3& b = rf.frames[0].gt[0].box_sensor;
  EXPECT_EQ(a.markers[1].type, ros2::Marker::kCube);
  EXPECT_EQ(a.markers[1].position.x, b.centre.x());
  EXPECT_EQ(a.markers[1].scale.x, b.length_m);
  EXPECT_EQ(a.markers[1].header.frame_id, lb::kMcapLidarFrame);
}

// detect on the bag's topic and on the run's frames: the same obstacles frame by frame.
TEST_F(McapExport, DetectOnTheBagMatchesTheFrames) {
  lb::ReplayOptions o;
  o.detector = "geometric";
  o.params = {{"tracking", "false"}};
  o.inputs = {(kRun / "run.mcap").string()};
  o.topic = lb::kMcapCloudTopic;
  o.out_dir = kDir / "detect_bag";
  const lb::ReplaySummary bag = lb::run_replay(o);
  o.inputs = {(kRun / "frames").string()};
  o.topic.clear();
  o.out_dir = kDir / "detect_frames";
  const lb::ReplaySummary frames = lb::run_replay(o);
  EXPECT_EQ(bag.frames, frames.frames);
  EXPECT_EQ(bag.obstacles, frames.obstacles);
  EXPECT_GT(bag.obstacles, 0u);
  std::ifstream a(kDir / "detect_bag" / "detections.jsonl"),
      b(kDir / "detect_frames" / "detections.jsonl");
  std::string la, lb_line;
  std::size_t lines = 0;
  while (std::getline(a, la) && std::getline(b, lb_line)) {
    nlohmann::json ja = nlohmann::json::parse(la), jb = nlohmann::json::parse(lb_line);
    for (nlohmann::json* j : {&ja, &jb}) {
      j->erase("source");
      j->erase("source_frame");
    }
    EXPECT_EQ(ja, jb);
    ++lines;
  }
  EXPECT_EQ(lines, bag.obstacles);
}

TEST_F(McapExport, TopicErrors) {
  lb::ReplayInput in{kRun / "run.mcap", lb::CloudFormat::kMcap, "/nope"};
  try {
    lb::read_mcap_clouds(in);
    FAIL();
  } catch (const lb::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--topic"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(lb::kMcapCloudTopic), std::string::npos) << e.what();
  }
  in.topic = "";  // the only PointCloud2 topic
  EXPECT_EQ(lb::read_mcap_clouds(in).size(), lb::load_run_frames(kRun).frames.size());
}

TEST(McapScenario, OutputsMcapNeedsFrames) {
  const fs::path dir = fs::temp_directory_path() / ("lb_mcap_yaml_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::string text = lb_test::slurp(std::string(LB_SOURCE_DIR) + "/scenarios/ci/following.yaml");
  const std::string from = "outputs: {frames: none,";
  text.replace(text.find(from), from.size(), "outputs: {mcap: true, frames: none,");
  std::ofstream(dir / "s.yaml") << text;
  try {
    lb::load_scenario_file((dir / "s.yaml").string());
    ADD_FAILURE() << "accepted outputs.mcap without frames";
  } catch (const lb::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("mcap"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("frames: pcd or bin"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

// eval --format mcap: the bag's geometric boxes scored against the run give the run's figures.
TEST_F(McapExport, EvalOfTheBagMarkersMatchesTheRun) {
  lb::OfflineEvalOptions o;
  o.run_dir = kRun;
  o.detections = kRun / "run.mcap";
  o.format = lb::DetectionsFormat::kMcap;
  o.topic = "/perception/geometric/markers";
  o.name = "bag";
  o.out_dir = kDir / "eval_bag";
  const lb::OfflineEvalSummary s = lb::run_offline_eval(o);
  const nlohmann::json run = nlohmann::json::parse(lb_test::slurp(kRun / "results.json"));
  const auto& bag = s.metrics.detectors.at("bag").exact.target;
  const auto& own = run["detectors"]["geometric"]["exact"];
  EXPECT_EQ(bag.frames, own["frames"].get<std::size_t>());
  EXPECT_EQ(bag.detected, own["detected"].get<std::size_t>());
  EXPECT_GT(bag.detected, 0u);
  ASSERT_TRUE(bag.x_loc.mean);
  // A marker has no "unknown yaw": the geometric boxes (no yaw) come back with yaw 0, which
  // moves the estimate by micrometres.
  EXPECT_NEAR(*bag.x_loc.mean, own["x_loc"]["mean_offset_m"].get<double>(), 1e-4);
  o.topic = lb::kMcapCloudTopic;  // not a MarkerArray
  EXPECT_THROW(lb::run_offline_eval(o), lb::ConfigError);
}
