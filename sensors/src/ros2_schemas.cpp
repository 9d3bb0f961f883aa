// The "ros2msg" schema texts (https://mcap.dev/spec/registry, "ros2msg"): the message's .msg
// definition followed by each type it depends on, every one after a line of 80 '=' and
// "MSG: pkg/Type", as rosbag2_storage_mcap writes them. Definitions of ROS 2 Humble without the
// comments; constants kept (Foxglove shows them).
#include <lb/sensors/ros2_msgs.hpp>
#include <lb/sensors/ros2_objects.hpp>
#include <map>

namespace lb::ros2 {
namespace {

const std::map<std::string, std::string>& definitions() {
  static const std::map<std::string, std::string> d = {
      {"builtin_interfaces/Time", "int32 sec\nuint32 nanosec\n"},
      {"builtin_interfaces/Duration", "int32 sec\nuint32 nanosec\n"},
      {"std_msgs/Header", "builtin_interfaces/Time stamp\nstring frame_id\n"},
      {"std_msgs/ColorRGBA", "float32 r\nfloat32 g\nfloat32 b\nfloat32 a\n"},
      {"geometry_msgs/Vector3", "float64 x\nfloat64 y\nfloat64 z\n"},
      {"geometry_msgs/Point", "float64 x\nfloat64 y\nfloat64 z\n"},
      {"geometry_msgs/Quaternion", "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n"},
      {"geometry_msgs/Pose", "Point position\nQuaternion orientation\n"},
      {"geometry_msgs/Transform", "Vector3 translation\nQuaternion rotation\n"},
      {"geometry_msgs/TransformStamped",
       "std_msgs/Header header\nstring child_frame_id\nTransform transform\n"},
      {"geometry_msgs/Vector3Stamped", "std_msgs/Header header\nVector3 vector\n"},
      {"tf2_msgs/TFMessage", "geometry_msgs/TransformStamped[] transforms\n"},
      {"sensor_msgs/PointField",
       "uint8 INT8    = 1\nuint8 UINT8   = 2\nuint8 INT16   = 3\nuint8 UINT16  = 4\n"
       "uint8 INT32   = 5\nuint8 UINT32  = 6\nuint8 FLOAT32 = 7\nuint8 FLOAT64 = 8\n"
       "string name\nuint32 offset\nuint8  datatype\nuint32 count\n"},
      {"sensor_msgs/PointCloud2",
       "std_msgs/Header header\nuint32 height\nuint32 width\nPointField[] fields\n"
       "bool    is_bigendian\nuint32  point_step\nuint32  row_step\nuint8[] data\n"
       "bool is_dense\n"},
      {"sensor_msgs/NavSatStatus",
       "int8 STATUS_NO_FIX =  -1\nint8 STATUS_FIX =      0\nint8 STATUS_SBAS_FIX = 1\n"
       "int8 STATUS_GBAS_FIX = 2\nint8 status\nuint16 SERVICE_GPS =     1\n"
       "uint16 SERVICE_GLONASS = 2\nuint16 SERVICE_COMPASS = 4\nuint16 SERVICE_GALILEO = 8\n"
       "uint16 service\n"},
      {"sensor_msgs/NavSatFix",
       "std_msgs/Header header\nNavSatStatus status\nfloat64 latitude\nfloat64 longitude\n"
       "float64 altitude\nfloat64[9] position_covariance\n"
       "uint8 COVARIANCE_TYPE_UNKNOWN = 0\nuint8 COVARIANCE_TYPE_APPROXIMATED = 1\n"
       "uint8 COVARIANCE_TYPE_DIAGONAL_KNOWN = 2\nuint8 COVARIANCE_TYPE_KNOWN = 3\n"
       "uint8 position_covariance_type\n"},
      {"sensor_msgs/CompressedImage", "std_msgs/Header header\nstring format\nuint8[] data\n"},
      {"visualization_msgs/UVCoordinate", "float32 u\nfloat32 v\n"},
      {"visualization_msgs/MeshFile", "string filename\nuint8[] data\n"},
      {"visualization_msgs/Marker",
       "int32 ARROW=0\nint32 CUBE=1\nint32 SPHERE=2\nint32 CYLINDER=3\nint32 LINE_STRIP=4\n"
       "int32 LINE_LIST=5\nint32 CUBE_LIST=6\nint32 SPHERE_LIST=7\nint32 POINTS=8\n"
       "int32 TEXT_VIEW_FACING=9\nint32 MESH_RESOURCE=10\nint32 TRIANGLE_LIST=11\n"
       "int32 ADD=0\nint32 MODIFY=0\nint32 DELETE=2\nint32 DELETEALL=3\n"
       "std_msgs/Header header\nstring ns\nint32 id\nint32 type\nint32 action\n"
       "geometry_msgs/Pose pose\ngeometry_msgs/Vector3 scale\nstd_msgs/ColorRGBA color\n"
       "builtin_interfaces/Duration lifetime\nbool frame_locked\n"
       "geometry_msgs/Point[] points\nstd_msgs/ColorRGBA[] colors\n"
       "string texture_resource\nsensor_msgs/CompressedImage texture\n"
       "UVCoordinate[] uv_coordinates\nstring text\nstring mesh_resource\n"
       "MeshFile mesh_file\nbool mesh_use_embedded_materials\n"},
      {"visualization_msgs/MarkerArray", "Marker[] markers\n"},
      // Autoware (autowarefoundation/autoware_msgs, autoware_perception_msgs/msg/*.msg).
      {"geometry_msgs/Point32", "float32 x\nfloat32 y\nfloat32 z\n"},
      {"geometry_msgs/Polygon", "Point32[] points\n"},
      {"geometry_msgs/Twist", "Vector3  linear\nVector3  angular\n"},
      {"geometry_msgs/PoseWithCovariance", "Pose pose\nfloat64[36] covariance\n"},
      {"geometry_msgs/TwistWithCovariance", "Twist twist\nfloat64[36] covariance\n"},
      {"autoware_perception_msgs/ObjectClassification",
       "uint8 UNKNOWN = 0\nuint8 CAR = 1\nuint8 TRUCK = 2\nuint8 BUS = 3\nuint8 TRAILER = 4\n"
       "uint8 MOTORCYCLE = 5\nuint8 BICYCLE = 6\nuint8 PEDESTRIAN = 7\nuint8 ANIMAL = 8\n"
       "uint8 HAZARD = 9\nuint8 OVER_DRIVABLE = 10\nuint8 UNDER_DRIVABLE = 11\n"
       "uint8 label\nfloat32 probability\n"},
      {"autoware_perception_msgs/DetectedObjectKinematics",
       "uint8 UNAVAILABLE=0\nuint8 SIGN_UNKNOWN=1\nuint8 AVAILABLE=2\n"
       "geometry_msgs/PoseWithCovariance pose_with_covariance\nbool has_position_covariance\n"
       "uint8 orientation_availability\ngeometry_msgs/TwistWithCovariance twist_with_covariance\n"
       "bool has_twist\nbool has_twist_covariance\n"},
      {"autoware_perception_msgs/Shape",
       "uint8 BOUNDING_BOX=0\nuint8 CYLINDER=1\nuint8 POLYGON=2\nuint8 type\n"
       "geometry_msgs/Polygon footprint\ngeometry_msgs/Vector3 dimensions\n"},
      {"autoware_perception_msgs/DetectedObject",
       "float32 existence_probability\nObjectClassification[] classification\n"
       "DetectedObjectKinematics kinematics\nShape shape\n"},
      {"autoware_perception_msgs/DetectedObjects",
       "std_msgs/Header header\nDetectedObject[] objects\n"},
      // tier4/tier4_autoware_msgs, tier4_perception_msgs/msg/object_recognition/*.msg.
      {"sensor_msgs/RegionOfInterest",
       "uint32 x_offset\nuint32 y_offset\nuint32 height\nuint32 width\nbool do_rectify\n"},
      {"tier4_perception_msgs/Feature",
       "sensor_msgs/PointCloud2 cluster\nsensor_msgs/RegionOfInterest roi\n"},
      {"tier4_perception_msgs/DetectedObjectWithFeature",
       "autoware_perception_msgs/DetectedObject object\nFeature feature\n"},
      {"tier4_perception_msgs/DetectedObjectsWithFeature",
       "std_msgs/Header header\nDetectedObjectWithFeature[] feature_objects\n"},
  };
  return d;
}

// The message's definition, then its dependencies in depth-first order of first use.
MessageType compose(const std::string& pkg, const std::string& type,
                    const std::vector<std::string>& deps) {
  std::string text = definitions().at(pkg + "/" + type);
  for (const std::string& dep : deps)
    text += std::string(80, '=') + "\nMSG: " + dep + "\n" + definitions().at(dep);
  return {pkg + "/msg/" + type, text};
}

}  // namespace

MessageType point_cloud2_type() {
  return compose("sensor_msgs", "PointCloud2",
                 {"std_msgs/Header", "builtin_interfaces/Time", "sensor_msgs/PointField"});
}

MessageType tf_message_type() {
  return compose("tf2_msgs", "TFMessage",
                 {"geometry_msgs/TransformStamped", "std_msgs/Header", "builtin_interfaces/Time",
                  "geometry_msgs/Transform", "geometry_msgs/Vector3", "geometry_msgs/Quaternion"});
}

MessageType marker_array_type() {
  return compose("visualization_msgs", "MarkerArray",
                 {"visualization_msgs/Marker", "std_msgs/Header", "builtin_interfaces/Time",
                  "geometry_msgs/Pose", "geometry_msgs/Point", "geometry_msgs/Quaternion",
                  "geometry_msgs/Vector3", "std_msgs/ColorRGBA", "builtin_interfaces/Duration",
                  "sensor_msgs/CompressedImage", "visualization_msgs/UVCoordinate",
                  "visualization_msgs/MeshFile"});
}

MessageType nav_sat_fix_type() {
  return compose("sensor_msgs", "NavSatFix",
                 {"std_msgs/Header", "builtin_interfaces/Time", "sensor_msgs/NavSatStatus"});
}

MessageType vector3_stamped_type() {
  return compose("geometry_msgs", "Vector3Stamped",
                 {"std_msgs/Header", "builtin_interfaces/Time", "geometry_msgs/Vector3"});
}

namespace {

// The DetectedObject's dependencies in depth-first order of first use.
const std::vector<std::string>& detected_object_deps() {
  static const std::vector<std::string> d = {"autoware_perception_msgs/DetectedObject",
                                             "autoware_perception_msgs/ObjectClassification",
                                             "autoware_perception_msgs/DetectedObjectKinematics",
                                             "geometry_msgs/PoseWithCovariance",
                                             "geometry_msgs/Pose",
                                             "geometry_msgs/Point",
                                             "geometry_msgs/Quaternion",
                                             "geometry_msgs/TwistWithCovariance",
                                             "geometry_msgs/Twist",
                                             "geometry_msgs/Vector3",
                                             "autoware_perception_msgs/Shape",
                                             "geometry_msgs/Polygon",
                                             "geometry_msgs/Point32"};
  return d;
}

}  // namespace

MessageType detected_objects_type() {
  std::vector<std::string> deps = {"std_msgs/Header", "builtin_interfaces/Time"};
  deps.insert(deps.end(), detected_object_deps().begin(), detected_object_deps().end());
  return compose("autoware_perception_msgs", "DetectedObjects", deps);
}

MessageType detected_objects_with_feature_type() {
  std::vector<std::string> deps = {"std_msgs/Header", "builtin_interfaces/Time",
                                   "tier4_perception_msgs/DetectedObjectWithFeature"};
  deps.insert(deps.end(), detected_object_deps().begin(), detected_object_deps().end());
  for (const char* d : {"tier4_perception_msgs/Feature", "sensor_msgs/PointCloud2",
                        "sensor_msgs/PointField", "sensor_msgs/RegionOfInterest"})
    deps.emplace_back(d);
  return compose("tier4_perception_msgs", "DetectedObjectsWithFeature", deps);
}

}  // namespace lb::ros2
