// Autoware's object messages in CDR (sensors/include/lb/sensors/ros2_objects.hpp): every field
// written and read back exactly, the byte offsets of XCDR1 alignment, empty messages, every
// truncation refused, and the ros2msg schemas complete (each complex type has its MSG block).
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <iterator>
#include <lb/sensors/ros2_objects.hpp>
#include <random>
#include <set>
#include <sstream>

namespace ros2 = lb::ros2;

namespace {

ros2::DetectedObject full_object() {
  ros2::DetectedObject o;
  o.existence_probability = 0.75f;
  o.classification = {{ros2::ObjectClassification::kCar, 0.25f},
                      {ros2::ObjectClassification::kTruck, 0.5f}};
  ros2::DetectedObjectKinematics& k = o.kinematics;
  k.position = {1.5, -2.25, 0.125};
  k.orientation = {0.0, 0.0, 0.6, 0.8};
  for (std::size_t i = 0; i < 36; ++i) k.pose_covariance[i] = double(i) / 8;
  k.has_position_covariance = true;
  k.orientation_availability = ros2::DetectedObjectKinematics::kSignUnknown;
  k.linear = {3.0, -0.5, 0.0};
  k.angular = {0.0, 0.0, 0.1};
  k.twist_covariance[0] = 4.0;
  k.twist_covariance[35] = 5.0;
  k.has_twist = true;
  k.has_twist_covariance = false;
  o.shape.type = ros2::Shape::kPolygon;
  o.shape.footprint = {{1, 2, 0}, {-1, 2, 0}, {-1, -2, 0.5f}};
  o.shape.dimensions = {4.5, 1.75, 1.5};
  return o;
}

void expect_same(const ros2::DetectedObject& a, const ros2::DetectedObject& b) {
  EXPECT_EQ(a.existence_probability, b.existence_probability);
  ASSERT_EQ(a.classification.size(), b.classification.size());
  for (std::size_t i = 0; i < a.classification.size(); ++i) {
    EXPECT_EQ(a.classification[i].label, b.classification[i].label);
    EXPECT_EQ(a.classification[i].probability, b.classification[i].probability);
  }
  const auto &ka = a.kinematics, &kb = b.kinematics;
  EXPECT_EQ(ka.position.x, kb.position.x);
  EXPECT_EQ(ka.position.y, kb.position.y);
  EXPECT_EQ(ka.position.z, kb.position.z);
  EXPECT_EQ(ka.orientation.z, kb.orientation.z);
  EXPECT_EQ(ka.orientation.w, kb.orientation.w);
  EXPECT_EQ(ka.pose_covariance, kb.pose_covariance);
  EXPECT_EQ(ka.has_position_covariance, kb.has_position_covariance);
  EXPECT_EQ(ka.orientation_availability, kb.orientation_availability);
  EXPECT_EQ(ka.linear.x, kb.linear.x);
  EXPECT_EQ(ka.angular.z, kb.angular.z);
  EXPECT_EQ(ka.twist_covariance, kb.twist_covariance);
  EXPECT_EQ(ka.has_twist, kb.has_twist);
  EXPECT_EQ(ka.has_twist_covariance, kb.has_twist_covariance);
  EXPECT_EQ(a.shape.type, b.shape.type);
  ASSERT_EQ(a.shape.footprint.size(), b.shape.footprint.size());
  for (std::size_t i = 0; i < a.shape.footprint.size(); ++i) {
    EXPECT_EQ(a.shape.footprint[i].x, b.shape.footprint[i].x);
    EXPECT_EQ(a.shape.footprint[i].z, b.shape.footprint[i].z);
  }
  EXPECT_EQ(a.shape.dimensions.x, b.shape.dimensions.x);
  EXPECT_EQ(a.shape.dimensions.z, b.shape.dimensions.z);
}

template <class T>
T read_at(const std::string& b, std::size_t at) {  // little-endian, at a byte offset
  T v;
  std::memcpy(&v, b.data() + at, sizeof v);
  return v;
}

}  // namespace

TEST(Ros2DetectedObjects, EveryFieldBackExactly) {
  const ros2::DetectedObjects m{{{7, 8}, "base_link"}, {full_object(), ros2::DetectedObject{}}};
  const ros2::DetectedObjects back = ros2::decode_detected_objects(ros2::encode(m));
  EXPECT_EQ(back.header.stamp.sec, 7);
  EXPECT_EQ(back.header.stamp.nanosec, 8u);
  EXPECT_EQ(back.header.frame_id, "base_link");
  ASSERT_EQ(back.objects.size(), 2u);
  expect_same(back.objects[0], m.objects[0]);
  expect_same(back.objects[1], m.objects[1]);
}

// XCDR1: offsets from after the 4-byte encapsulation header, each primitive aligned to its size.
TEST(Ros2DetectedObjects, AlignmentByteByByte) {
  ros2::DetectedObject o;
  o.existence_probability = 0.5f;
  o.classification = {{ros2::ObjectClassification::kPedestrian, 0.25f}};
  o.kinematics.position = {1.0, 2.0, 3.0};
  o.kinematics.orientation_availability = 2;
  o.shape.type = ros2::Shape::kCylinder;
  o.shape.dimensions = {0.5, 0.5, 1.8};
  const std::string b = ros2::encode(ros2::DetectedObjects{{{1, 2}, "b"}, {o}});
  const std::size_t h = 4;  // sec 0, nanosec 4, frame_id 8 (len 2) + "b\0" at 12..13
  EXPECT_EQ(read_at<std::uint32_t>(b, h + 16), 1u);          // objects count, aligned to 4
  EXPECT_EQ(read_at<float>(b, h + 20), 0.5f);                // existence_probability
  EXPECT_EQ(read_at<std::uint32_t>(b, h + 24), 1u);          // classification count
  EXPECT_EQ(std::uint8_t(b[h + 28]), 7);                     // label
  EXPECT_EQ(read_at<float>(b, h + 32), 0.25f);               // probability, aligned to 4
  EXPECT_EQ(read_at<double>(b, h + 40), 1.0);                // position.x, aligned to 8
  EXPECT_EQ(read_at<double>(b, h + 40 + 48), 1.0);           // orientation.w
  EXPECT_EQ(std::uint8_t(b[h + 96 + 288]), 0);               // has_position_covariance
  EXPECT_EQ(std::uint8_t(b[h + 96 + 288 + 1]), 2);           // orientation_availability
  const std::size_t twist = h + 392;                         // aligned to 8 after the two bytes
  EXPECT_EQ(read_at<double>(b, twist + 48 + 288 - 8), 0.0);  // the last twist covariance
  const std::size_t shape = twist + 48 + 288 + 2;            // after has_twist, has_twist_cov.
  EXPECT_EQ(std::uint8_t(b[shape]), 1);                      // shape.type CYLINDER
  EXPECT_EQ(read_at<std::uint32_t>(b, shape + 2), 0u);       // footprint count, aligned to 4
  EXPECT_EQ(read_at<double>(b, shape + 6 + 16), 1.8);        // dimensions.z (x at shape + 6)
  EXPECT_EQ(b.size(), shape + 6 + 24);
}

TEST(Ros2DetectedObjects, EmptyMessage) {
  const std::string b = ros2::encode(ros2::DetectedObjects{{{3, 0}, "base_link"}, {}});
  EXPECT_EQ(b.size(), 4u + 8 + 4 + 10 + 2 + 4);  // header, frame_id (+NUL, padding), count
  const ros2::DetectedObjects back = ros2::decode_detected_objects(b);
  EXPECT_TRUE(back.objects.empty());
  EXPECT_EQ(back.header.stamp.sec, 3);
}

// Every cut of a message is refused with the type named: nothing is read past the end.
TEST(Ros2DetectedObjects, EveryTruncationRefused) {
  const std::string b = ros2::encode(ros2::DetectedObjects{{{1, 2}, "base_link"}, {full_object()}});
  for (std::size_t n = 0; n < b.size(); ++n) {
    try {
      ros2::decode_detected_objects(b.substr(0, n));
      ADD_FAILURE() << "accepted " << n << " of " << b.size() << " bytes";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("autoware_perception_msgs/msg/DetectedObjects"),
                std::string::npos)
          << e.what();
    }
  }
  std::string huge = b;  // an object count far beyond the bytes ("base_link\0" ends at 21)
  huge[4 + 24] = '\xff';
  huge[4 + 25] = '\xff';
  EXPECT_THROW(ros2::decode_detected_objects(huge), std::invalid_argument);
}

TEST(Ros2DetectedObjectsWithFeature, ObjectClusterAndRoiBack) {
  ros2::DetectedObjectsWithFeature m;
  m.header = {{4, 5}, "base_link"};
  ros2::DetectedObjectWithFeature f;
  f.object = full_object();
  lb::LidarFrame pts;
  pts.points.resize(3);
  pts.points[1].x = 2.5f;
  f.cluster = ros2::to_point_cloud2(pts, m.header);
  f.roi = {10, 20, 30, 40, true};
  m.feature_objects = {f, ros2::DetectedObjectWithFeature{}};
  const std::string b = ros2::encode(m);
  const ros2::DetectedObjectsWithFeature back = ros2::decode_detected_objects_with_feature(b);
  ASSERT_EQ(back.feature_objects.size(), 2u);
  expect_same(back.feature_objects[0].object, f.object);
  EXPECT_EQ(back.feature_objects[0].cluster.data, f.cluster.data);
  EXPECT_EQ(back.feature_objects[0].cluster.width, 3u);
  EXPECT_EQ(ros2::from_point_cloud2(back.feature_objects[0].cluster).points[1].x, 2.5f);
  EXPECT_EQ(back.feature_objects[0].roi.width, 40u);
  EXPECT_TRUE(back.feature_objects[0].roi.do_rectify);
  EXPECT_EQ(back.feature_objects[1].cluster.width, 0u);
  EXPECT_THROW(ros2::decode_detected_objects_with_feature(b.substr(0, b.size() - 1)),
               std::invalid_argument);
}

// Each complex field type of every block resolves to a "MSG:" block of the schema, as a ros2msg
// parser needs (relative names within the block's package; Header is std_msgs/Header).
TEST(Ros2ObjectSchemas, EveryTypeDefinedOnce) {
  for (const ros2::MessageType& t :
       {ros2::detected_objects_type(), ros2::detected_objects_with_feature_type()}) {
    std::istringstream in(t.definition);
    std::string line, pkg = t.name.substr(0, t.name.find('/'));
    std::set<std::string> defined, used;
    const std::set<std::string> primitive = {"bool",  "uint8",   "int8",    "uint16",
                                             "int16", "uint32",  "int32",   "uint64",
                                             "int64", "float32", "float64", "string"};
    while (std::getline(in, line)) {
      if (line.rfind("MSG: ", 0) == 0) {
        EXPECT_TRUE(defined.insert(line.substr(5)).second) << line;
        pkg = line.substr(5, line.find('/') - 5);
        continue;
      }
      if (line.empty() || line[0] == '=' || line.find('=') != std::string::npos) continue;
      std::string type = line.substr(0, line.find(' '));
      type = type.substr(0, type.find('['));
      if (primitive.count(type)) continue;
      used.insert(type.find('/') == std::string::npos ? pkg + "/" + type : type);
    }
    for (const std::string& u : used) EXPECT_TRUE(defined.count(u)) << t.name << ": " << u;
  }
  EXPECT_EQ(ros2::detected_objects_type().name, "autoware_perception_msgs/msg/DetectedObjects");
  EXPECT_EQ(ros2::detected_objects_with_feature_type().name,
            "tier4_perception_msgs/msg/DetectedObjectsWithFeature");
  EXPECT_EQ(ros2::detected_objects_type().definition.rfind("std_msgs/Header header\n", 0), 0u);
}

// Seeded byte damage anywhere in a message: decoded or refused, never read out of bounds.
TEST(Ros2DetectedObjects, DamagedBytesRefusedOrDecoded) {
  const std::string b = ros2::encode(ros2::DetectedObjects{{{1, 2}, "base_link"}, {full_object()}});
  std::mt19937 rng(22);
  std::size_t refused = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    std::string d = b;
    for (int k = 0; k < 3; ++k) d[rng() % d.size()] = static_cast<char>(rng() & 0xFF);
    try {
      ros2::decode_detected_objects(d);
    } catch (const std::invalid_argument&) {
      ++refused;
    }
  }
  EXPECT_GT(refused, 0u);  // some damage hits a length or the encapsulation header
}

// The fuzz seeds (fuzz/make_corpus.py) are an independent Python encoder of the same layout:
// the decoder reads them to the values the script wrote.
TEST(Ros2DetectedObjects, PythonWrittenFuzzSeedsDecode) {
  const auto read = [](const std::string& name) {
    std::ifstream in(std::string(LB_SOURCE_DIR) + "/fuzz/corpus/ros2_objects/" + name,
                     std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const ros2::DetectedObjects two = ros2::decode_detected_objects(read("two_boxes.cdr"));
  EXPECT_EQ(two.header.frame_id, "base_link");
  ASSERT_EQ(two.objects.size(), 2u);
  EXPECT_EQ(two.objects[0].kinematics.position.x, 10.0);
  EXPECT_EQ(two.objects[1].kinematics.position.y, 3.5);
  EXPECT_EQ(two.objects[1].classification.at(0).label, ros2::ObjectClassification::kTruck);
  EXPECT_EQ(two.objects[0].shape.dimensions.x, 5.0);
  const ros2::DetectedObjects poly = ros2::decode_detected_objects(read("polygon.cdr"));
  ASSERT_EQ(poly.objects.size(), 1u);
  EXPECT_EQ(poly.objects[0].shape.type, ros2::Shape::kPolygon);
  ASSERT_EQ(poly.objects[0].shape.footprint.size(), 3u);
  EXPECT_EQ(poly.objects[0].shape.footprint[1].x, -2.5f);
  EXPECT_TRUE(ros2::decode_detected_objects(read("empty.cdr")).objects.empty());
  const ros2::DetectedObjectsWithFeature wf =
      ros2::decode_detected_objects_with_feature(read("with_feature.cdr"));
  ASSERT_EQ(wf.feature_objects.size(), 1u);
  EXPECT_EQ(wf.feature_objects[0].object.kinematics.position.x, 12.0);
}
