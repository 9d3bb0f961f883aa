// Autoware's DetectedObjects scored by `eval --format mcap` and written by the MCAP export
// (sensors/src/ros2_boxes.cpp, offline_eval/src/mcap_detections.cpp; docs/ros2.md): the box rules
// one by one; a 1 s run's bag, whose /perception/geometric/objects (base_link, stamped at the
// sweep start) give the run's own figures, also as the older autoware_auto type and as tier4's
// DetectedObjectsWithFeature; empty messages, a truncated one, an unsupported type; and a bag
// of all three types written with lidarbench's writer, read by Foxglove's own readers.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <lb/core/error.hpp>
#include <lb/offline_eval/offline_eval.hpp>
#include <lb/runner/mcap_export.hpp>
#include <lb/runner/runner.hpp>
#include <lb/scenarios/scenario_yaml.hpp>
#include <lb/sensors/mcap.hpp>
#include <lb/sensors/ros2_objects.hpp>
#include <nlohmann/json.hpp>

#include <lb/sensors/ros2_boxes.hpp>
#include "bagged_run.hpp"
#include "test_util.hpp"

namespace fs = std::filesystem;
namespace ros2 = lb::ros2;
using lb::ros2::detected_object_of;
using lb::ros2::obstacle_of;

namespace {

const fs::path& kDir = lb_test::kBagDir;
const fs::path& kRun = lb_test::kBagRun;
const std::string kObjects = "/perception/geometric/objects";

// A bag of one topic: `schema` names the type, every message its log time and CDR.
void write_bag(const fs::path& file, const std::string& topic, const ros2::MessageType& schema,
               const std::vector<std::pair<std::uint64_t, std::string>>& messages) {
  std::ofstream out(file, std::ios::binary);
  lb::McapWriter w(out);
  const std::uint16_t ch =
      w.add_channel(w.add_schema(schema.name, "ros2msg", schema.definition), topic, "cdr");
  for (const auto& [t, cdr] : messages) w.write(ch, t, t, cdr);
  w.finish();
}

// The messages of the run bag's objects topic.
std::vector<lb::McapMessage> objects_messages() {
  return lb::read_mcap(kRun / "run.mcap", {kObjects, {}}).messages;
}

lb::OfflineEvalSummary eval(const fs::path& bag, const std::string& topic, const char* out) {
  lb::OfflineEvalOptions o;
  o.run_dir = kRun;
  o.detections = bag;
  o.format = lb::DetectionsFormat::kMcap;
  o.topic = topic;
  o.name = "bag";
  o.out_dir = kDir / out;
  return lb::run_offline_eval(o);
}

// The figures of the bag's scoring against the run's own (results.json), and against the
// same boxes scored from the bag's MarkerArray topic with the same offline ground truth.
void expect_run_figures(const lb::OfflineEvalSummary& s) {
  const nlohmann::json run = nlohmann::json::parse(lb_test::slurp(kRun / "results.json"));
  const nlohmann::json& own = run["detectors"]["geometric"]["exact"];
  const lb::eval::GtMetrics& bag = s.metrics.detectors.at("bag").exact;
  EXPECT_EQ(bag.target.frames, own["frames"].get<std::size_t>());
  EXPECT_EQ(bag.target.detected, own["detected"].get<std::size_t>());
  EXPECT_GT(bag.target.detected, 0u);
  EXPECT_EQ(bag.hits, own["hits"].get<std::size_t>());
  EXPECT_EQ(bag.false_positives, own["false_positives"].get<std::size_t>());
  ASSERT_TRUE(bag.target.x_loc.mean && bag.target.y_loc.mean);
  // gt.csv holds the boxes to 0.1 mm: the offline ground truth differs from the in-process one.
  EXPECT_NEAR(*bag.target.x_loc.mean, own["x_loc"]["mean_offset_m"].get<double>(), 1e-4);
  EXPECT_NEAR(*bag.target.y_loc.mean, own["y_loc"]["mean_offset_m"].get<double>(), 1e-4);
  EXPECT_EQ(bag.yaw_error_rad.n, 0u);  // the geometric boxes have no yaw, nor have these
  static const lb::OfflineEvalSummary markers =
      eval(kRun / "run.mcap", "/perception/geometric/markers", "eval_markers");
  const lb::eval::GtMetrics& m = markers.metrics.detectors.at("bag").exact;
  EXPECT_EQ(bag.target.detected, m.target.detected);
  // base_link and back: the mount's transform twice, rounding at 1e-15 m.
  EXPECT_NEAR(*bag.target.x_loc.mean, *m.target.x_loc.mean, 1e-12);
  EXPECT_NEAR(*bag.target.y_loc.mean, *m.target.y_loc.mean, 1e-12);
  EXPECT_NEAR(*bag.target.length.mean_m, *m.target.length.mean_m, 1e-12);
  EXPECT_EQ(s.obstacles, markers.obstacles);
}

}  // namespace

class EvalObjects : public lb_test::BaggedRun {};

TEST(ObstacleOfDetectedObject, BoxRules) {
  ros2::DetectedObject d;
  d.existence_probability = 0.5f;
  d.kinematics.position = {10, 2, -1};
  d.shape.dimensions = {4, 2, 1.5};
  lb::Obstacle o = obstacle_of(d, nullptr);
  EXPECT_EQ(o.centre, Eigen::Vector3d(10, 2, -1));
  EXPECT_EQ(o.length_m, 4.0);
  EXPECT_EQ(o.width_m, 2.0);
  EXPECT_EQ(o.height_m, 1.5);
  EXPECT_FALSE(o.yaw_rad);  // UNAVAILABLE and no orientation
  EXPECT_EQ(o.confidence, 0.5);
  EXPECT_EQ(o.cls, lb::ObjectClass::kUnknown);  // no classification
  // A quarter turn: the yaw, whatever the availability says.
  d.kinematics.orientation = {0, 0, std::sqrt(0.5), std::sqrt(0.5)};
  EXPECT_NEAR(*obstacle_of(d, nullptr).yaw_rad, M_PI / 2, 1e-15);
  d.classification = {{ros2::ObjectClassification::kCar, 0.3f},
                      {ros2::ObjectClassification::kBus, 0.6f},
                      {ros2::ObjectClassification::kPedestrian, 0.1f}};
  EXPECT_EQ(obstacle_of(d, nullptr).cls, lb::ObjectClass::kBigMotor);  // the most probable
  d.shape.type = ros2::Shape::kCylinder;
  o = obstacle_of(d, nullptr);
  EXPECT_EQ(o.length_m, 4.0);
  EXPECT_EQ(o.width_m, 4.0);  // the diameter both ways
  // POLYGON: the footprint's extent in the object's frame, the centre moved to its middle
  // (turned by the quarter turn: object x is sensor y).
  d.shape.type = ros2::Shape::kPolygon;
  d.shape.footprint = {{1, -1, 0}, {3, -1, 0}, {3, 0, 0}, {2, 0.5f, 0}};
  o = obstacle_of(d, nullptr);
  EXPECT_EQ(o.length_m, 2.0);
  EXPECT_EQ(o.width_m, 1.5);
  EXPECT_EQ(o.height_m, 1.5);
  EXPECT_NEAR(o.centre.x(), 10 - (-0.25), 1e-12);
  EXPECT_NEAR(o.centre.y(), 2 + 2.0, 1e-12);
  d.shape.footprint.clear();
  EXPECT_THROW(obstacle_of(d, nullptr), std::invalid_argument);
  d.shape.type = 7;
  EXPECT_THROW(obstacle_of(d, nullptr), std::invalid_argument);
  d.shape.type = ros2::Shape::kBoundingBox;
  d.existence_probability = 1.5f;
  try {
    obstacle_of(d, nullptr);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("existence_probability"), std::string::npos);
  }
}

// euclidean_cluster's objects: no size, the cluster's points. Their extent is the box.
TEST(ObstacleOfDetectedObject, ClusterWithoutSize) {
  ros2::DetectedObject d;
  d.kinematics.position = {5, 5, 0};
  lb::LidarFrame pts;
  for (const auto& [x, y, z] : {std::tuple{1.0f, 2.0f, -1.0f}, {3.0f, 2.5f, 0.0f}}) {
    lb::LidarPoint p;
    p.x = x, p.y = y, p.z = z;
    pts.points.push_back(p);
  }
  const ros2::PointCloud2 cluster = ros2::to_point_cloud2(pts, {{0, 0}, "base_link"});
  const lb::Obstacle o = obstacle_of(d, &cluster);
  EXPECT_EQ(o.centre, Eigen::Vector3d(2, 2.25, -0.5));
  EXPECT_EQ(o.length_m, 2.0);
  EXPECT_EQ(o.width_m, 0.5);
  EXPECT_EQ(o.height_m, 1.0);
  const ros2::PointCloud2 none = ros2::to_point_cloud2(lb::LidarFrame{}, {{0, 0}, "base_link"});
  EXPECT_EQ(obstacle_of(d, &none).centre, Eigen::Vector3d(5, 5, 0));  // as published
}

// Written as Autoware publishes (base_link) and read back into the sensor frame.
TEST(ObstacleOfDetectedObject, WrittenAndReadBack) {
  lb::Pose mount = lb::Pose::Identity();
  mount.translation() = Eigen::Vector3d(1.2, 0.0, 1.9);
  lb::Obstacle o;
  o.centre = {20, -3, -1};
  o.length_m = 4.5;
  o.width_m = 1.8;
  o.height_m = 1.5;
  o.cls = lb::ObjectClass::kNonMotor;
  o.confidence = 0.625;
  ros2::DetectedObject d = detected_object_of(o, mount);
  EXPECT_DOUBLE_EQ(d.kinematics.position.x, 21.2);
  EXPECT_DOUBLE_EQ(d.kinematics.position.z, 0.9);
  EXPECT_EQ(d.kinematics.orientation_availability, ros2::DetectedObjectKinematics::kUnavailable);
  EXPECT_EQ(d.classification[0].label, ros2::ObjectClassification::kBicycle);
  EXPECT_EQ(d.existence_probability, 0.625f);
  lb::Obstacle back = obstacle_of(d, nullptr);
  EXPECT_FALSE(back.yaw_rad);
  EXPECT_EQ(back.cls, lb::ObjectClass::kNonMotor);
  o.yaw_rad = 0.5;
  d = detected_object_of(o, mount);
  EXPECT_EQ(d.kinematics.orientation_availability, ros2::DetectedObjectKinematics::kSignUnknown);
  EXPECT_NEAR(*obstacle_of(d, nullptr).yaw_rad, 0.5, 1e-15);
}

// The run's own boxes, as DetectedObjects in base_link stamped at the sweep start, give the
// run's figures: frames, detections, hits, false positives, x_loc and y_loc.
TEST_F(EvalObjects, BagObjectsGiveTheRunsFigures) {
  const lb::McapFile f = lb::read_mcap(kRun / "run.mcap", {kObjects, {}});
  const lb::McapChannel* ch = lb::find_channel(f, kObjects);
  ASSERT_TRUE(ch);
  EXPECT_EQ(f.schemas.at(ch->schema_id).name, "autoware_perception_msgs/msg/DetectedObjects");
  const lb::RunFrames rf = lb::load_run_frames(kRun);
  ASSERT_EQ(f.messages.size(), rf.frames.size());
  const ros2::DetectedObjects m = ros2::decode_detected_objects(f.messages[0].data);
  EXPECT_EQ(m.header.frame_id, lb::kMcapBaseFrame);
  EXPECT_EQ(ros2::ns_of(m.header.stamp), ros2::ns_of_s(rf.sweeps[0].t_start_s));
  EXPECT_EQ(f.messages[0].log_time_ns, ros2::ns_of_s(rf.sweeps[0].t_end_s));
  expect_run_figures(eval(kRun / "run.mcap", kObjects, "eval_objects"));
}

// The older package name (same bytes) and tier4's DetectedObjectsWithFeature score the same.
TEST_F(EvalObjects, AutoAndWithFeatureTypesScoreTheSame) {
  std::vector<std::pair<std::uint64_t, std::string>> as_is, with_feature;
  for (const lb::McapMessage& m : objects_messages()) {
    as_is.emplace_back(m.log_time_ns, m.data);
    const ros2::DetectedObjects d = ros2::decode_detected_objects(m.data);
    ros2::DetectedObjectsWithFeature wf{d.header, {}};
    for (const ros2::DetectedObject& o : d.objects) wf.feature_objects.push_back({o, {}, {}});
    with_feature.emplace_back(m.log_time_ns, ros2::encode(wf));
  }
  ros2::MessageType autotype = ros2::detected_objects_type();
  autotype.name = ros2::kAutoDetectedObjectsName;
  // In a folder as `ros2 bag record -s mcap -o DIR` leaves it: the folder names the bag.
  fs::create_directories(kDir / "recorded");
  write_bag(kDir / "recorded" / "recorded_0.mcap", "/objects", autotype, as_is);
  expect_run_figures(eval(kDir / "recorded", "/objects", "eval_auto"));
  fs::create_directories(kDir / "no_bag");
  EXPECT_THROW(eval(kDir / "no_bag", "/objects", "eval_no_bag"), lb::ConfigError);
  write_bag(kDir / "feature.mcap", "/clusters", ros2::detected_objects_with_feature_type(),
            with_feature);
  expect_run_figures(eval(kDir / "feature.mcap", "/clusters", "eval_feature"));
}

// Empty messages are frames without detections; a cut message is one clear error.
TEST_F(EvalObjects, EmptyAndTruncatedMessages) {
  const lb::RunFrames rf = lb::load_run_frames(kRun);
  std::vector<std::pair<std::uint64_t, std::string>> empty;
  for (const auto& s : rf.sweeps) {
    const ros2::Header h{ros2::time_of_ns(ros2::ns_of_s(s.t_start_s)), lb::kMcapBaseFrame};
    empty.emplace_back(ros2::ns_of_s(s.t_end_s), ros2::encode(ros2::DetectedObjects{h, {}}));
  }
  write_bag(kDir / "empty.mcap", "/objects", ros2::detected_objects_type(), empty);
  const lb::OfflineEvalSummary s = eval(kDir / "empty.mcap", "/objects", "eval_empty");
  EXPECT_EQ(s.frames, rf.frames.size());
  EXPECT_EQ(s.obstacles, 0u);
  EXPECT_EQ(s.frames_with_detections, 0u);
  EXPECT_EQ(s.metrics.detectors.at("bag").exact.target.detected, 0u);
  // The first non-empty message, cut in the middle of its first object.
  for (const lb::McapMessage& m : objects_messages()) {
    if (ros2::decode_detected_objects(m.data).objects.empty()) continue;
    write_bag(kDir / "cut.mcap", "/objects", ros2::detected_objects_type(),
              {{m.log_time_ns, m.data.substr(0, m.data.size() - 100)}});
    break;
  }
  try {
    eval(kDir / "cut.mcap", "/objects", "eval_cut");
    ADD_FAILURE() << "a truncated message was accepted";
  } catch (const lb::ConfigError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("cut.mcap"), std::string::npos) << w;
    EXPECT_NE(w.find("message 0 of /objects"), std::string::npos) << w;
    EXPECT_NE(w.find("truncated"), std::string::npos) << w;
    EXPECT_EQ(w.find('\n'), std::string::npos) << w;
  }
  EXPECT_FALSE(fs::exists(kDir / "eval_cut"));
  // A stamp that is no frame of the run.
  write_bag(kDir / "late.mcap", "/objects", ros2::detected_objects_type(),
            {{0, ros2::encode(ros2::DetectedObjects{{{9999, 0}, "base_link"}, {}})}});
  EXPECT_THROW(eval(kDir / "late.mcap", "/objects", "eval_late"), lb::ConfigError);
}

// Another type on the topic: one line naming the bag, the topic and the supported types, exit 2.
TEST_F(EvalObjects, UnsupportedTypeOneLine) {
  try {
    eval(kRun / "run.mcap", "/tf", "eval_tf");
    ADD_FAILURE();
  } catch (const lb::ConfigError& e) {
    const std::string w = e.what();
    for (const char* s : {"run.mcap", "/tf", "tf2_msgs/msg/TFMessage",
                          "autoware_perception_msgs/msg/DetectedObjects",
                          "autoware_auto_perception_msgs/msg/DetectedObjects",
                          "tier4_perception_msgs/msg/DetectedObjectsWithFeature",
                          "visualization_msgs/msg/MarkerArray"})
      EXPECT_NE(w.find(s), std::string::npos) << s << " not in: " << w;
  }
}

// A bag of the three types written with lidarbench's writer, read by the MCAP authors' reader
// and decoded by Foxglove's ros2msg parser and CDR reader (tools/foxglove/check_mcap.mjs) from
// the bag's own schema texts: every field of the first object as written.
TEST(EvalObjectsFoxglove, ReadersDecodeEveryType) {
  const std::string tools = std::string(LB_SOURCE_DIR) + "/tools/foxglove";
  if (std::system("command -v node >/dev/null 2>&1") != 0 ||
      !fs::exists(tools + "/node_modules/@mcap/core"))
    GTEST_SKIP() << "node or tools/foxglove/node_modules missing: ./lidarbench test installs them";
  ros2::DetectedObject o;
  o.existence_probability = 0.7f;
  o.classification = {{ros2::ObjectClassification::kTruck, 0.9f}};
  o.kinematics.position = {12.5, -3.25, 0.75};
  o.kinematics.orientation = {0, 0, 0.6, 0.8};
  o.kinematics.pose_covariance[35] = 0.01;
  o.kinematics.has_position_covariance = true;
  o.kinematics.orientation_availability = ros2::DetectedObjectKinematics::kAvailable;
  o.kinematics.linear = {4.5, -0.5, 0};
  o.kinematics.twist_covariance[0] = 0.2;
  o.kinematics.has_twist = true;
  o.shape.type = ros2::Shape::kPolygon;
  o.shape.footprint = {{2.25f, 1, 0}, {-2.25f, 1, 0}, {-2.25f, -1, 0}};
  o.shape.dimensions = {4.5, 2, 1.6};
  const ros2::Header h{{3, 500}, "base_link"};
  lb::LidarFrame pts;
  pts.points.resize(5);
  ros2::DetectedObjectsWithFeature wf{h, {{o, ros2::to_point_cloud2(pts, h), {1, 2, 3, 4, true}}}};
  ros2::MessageType autotype = ros2::detected_objects_type();
  autotype.name = ros2::kAutoDetectedObjectsName;
  fs::create_directories(kDir);
  const fs::path bag = kDir / "three_types.mcap";
  {
    std::ofstream out(bag, std::ios::binary);
    lb::McapWriter w(out);
    const auto channel = [&w](const ros2::MessageType& t, const std::string& topic) {
      return w.add_channel(w.add_schema(t.name, "ros2msg", t.definition), topic, "cdr");
    };
    const std::uint16_t a = channel(ros2::detected_objects_type(), "/objects"),
                        b = channel(autotype, "/auto_objects"),
                        c = channel(ros2::detected_objects_with_feature_type(), "/clusters");
    w.write(a, 1, 1, ros2::encode(ros2::DetectedObjects{h, {}}));  // empty first
    w.write(a, 2, 2, ros2::encode(ros2::DetectedObjects{h, {o, o}}));
    w.write(b, 3, 3, ros2::encode(ros2::DetectedObjects{h, {o}}));
    w.write(c, 4, 4, ros2::encode(wf));
    w.finish();
  }
  const lb_test::Captured r = lb_test::capture("node " + tools + "/check_mcap.mjs " + bag.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["decoded"], 4);
  EXPECT_EQ(j["topics"]["/objects"]["objects"], 2);
  EXPECT_EQ(j["topics"]["/auto_objects"]["objects"], 1);
  EXPECT_EQ(j["topics"]["/clusters"]["objects"], 1);
  for (const char* topic : {"/objects", "/auto_objects", "/clusters"}) {
    const nlohmann::json& f = j["topics"][topic]["first_object"];
    EXPECT_EQ(f["existence_probability"].get<double>(), double(0.7f)) << topic;
    EXPECT_EQ(f["classification"],
              nlohmann::json::parse("[[2, " + nlohmann::json(double(0.9f)).dump() + "]]"));
    EXPECT_EQ(f["position"], nlohmann::json({12.5, -3.25, 0.75}));
    EXPECT_EQ(f["orientation"], nlohmann::json({0.0, 0.0, 0.6, 0.8}));
    EXPECT_EQ(f["pose_covariance_35"], 0.01);
    EXPECT_EQ(f["has_position_covariance"], true);
    EXPECT_EQ(f["orientation_availability"], 2);
    EXPECT_EQ(f["linear"], nlohmann::json({4.5, -0.5}));
    EXPECT_EQ(f["twist_covariance_0"], 0.2);
    EXPECT_EQ(f["has_twist"], true);
    EXPECT_EQ(f["has_twist_covariance"], false);
    EXPECT_EQ(f["shape_type"], 2);
    EXPECT_EQ(f["footprint"], nlohmann::json::parse("[[2.25,1,0],[-2.25,1,0],[-2.25,-1,0]]"));
    EXPECT_EQ(f["dimensions"], nlohmann::json({4.5, 2.0, 1.6}));
  }
  EXPECT_EQ(j["topics"]["/clusters"]["first_object"]["cluster_points"], 5);
  EXPECT_EQ(j["topics"]["/clusters"]["first_object"]["roi"], nlohmann::json({1, 2, 3, 4, true}));
  EXPECT_EQ(lb::read_mcap(bag).messages.size(), 4u);
  fs::remove_all(kDir);
}
