// The run folder's CSV and JSON Lines files as ROS 2 messages (mcap_export_inputs.hpp).
#include "mcap_export_inputs.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <lb/core/error.hpp>
#include <lb/formats/kitti_classes.hpp>
#include <lb/runner/mcap_export.hpp>
#include <map>
#include <nlohmann/json.hpp>

#include <lb/sensors/ros2_boxes.hpp>
#include "csv_table.hpp"

namespace lb::detail {
namespace fs = std::filesystem;

namespace {

ros2::Header header(double t_s, const std::string& frame) {
  return {ros2::time_of_ns(ros2::ns_of_s(t_s)), frame};
}

ros2::Quaternion yaw_quaternion(double yaw) { return {0, 0, std::sin(yaw / 2), std::cos(yaw / 2)}; }

ros2::Marker cube(const ros2::Header& h, const std::string& ns, int id, const Box3& b,
                  ros2::ColorRGBA color) {
  ros2::Marker m;
  m.header = h;
  m.ns = ns;
  m.id = id;
  m.type = ros2::Marker::kCube;
  m.position = {b.centre.x(), b.centre.y(), b.centre.z()};
  m.orientation = yaw_quaternion(b.yaw_rad);
  m.scale = {b.length_m, b.width_m, b.height_m};
  m.color = color;
  return m;
}

// The first marker of every array: DELETEALL, so the previous frame's boxes go.
ros2::MarkerArray cleared(const ros2::Header& h, const std::string& ns) {
  ros2::Marker m;
  m.header = h;
  m.ns = ns;
  m.action = ros2::Marker::kDeleteAll;
  return {{m}};
}

// Fixed colours per detector, in name order (the ground truth is green).
ros2::ColorRGBA palette(std::size_t i) {
  static const ros2::ColorRGBA c[] = {{1.0f, 0.3f, 0.2f, 0.6f},
                                      {0.2f, 0.5f, 1.0f, 0.6f},
                                      {1.0f, 0.8f, 0.1f, 0.6f},
                                      {0.8f, 0.3f, 1.0f, 0.6f}};
  return c[i % 4];
}

std::map<std::uint64_t, std::vector<Obstacle>> read_jsonl(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError(file.string(), 0, "", "cannot read");
  std::map<std::uint64_t, std::vector<Obstacle>> by_frame;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    const auto j = nlohmann::json::parse(line, nullptr, false);
    const char* field = "line";
    try {
      if (j.is_discarded() || !j.is_object())
        throw ConfigError(file.string(), n, "line", "not JSON");
      Obstacle o;
      field = "frame";
      const auto frame = j.at("frame").get<std::uint64_t>();
      field = "id";
      o.id = j.at("id").get<int>();
      field = "centre";
      const auto c = j.at("centre").get<std::vector<double>>();
      field = "size";
      const auto s = j.at("size").get<std::vector<double>>();
      if (c.size() != 3 || s.size() != 3) throw std::invalid_argument("3 numbers expected");
      o.centre = {c[0], c[1], c[2]};
      o.length_m = s[0];
      o.width_m = s[1];
      o.height_m = s[2];
      field = "yaw";
      if (!j.at("yaw").is_null()) o.yaw_rad = j.at("yaw").get<double>();
      field = "class";  // class and confidence: optional (older runs)
      if (j.contains("class"))
        o.cls = object_class_from_string(j["class"].get<std::string>()).value_or(o.cls);
      field = "confidence";
      if (j.contains("confidence")) o.confidence = j["confidence"].get<double>();
      by_frame[frame].push_back(o);
    } catch (const ConfigError&) {
      throw;
    } catch (const std::exception& e) {
      throw ConfigError(file.string(), n, field, "missing or malformed");
    }
  }
  return by_frame;
}

BagMessage message(double t_s, std::string topic, ros2::MessageType (*type)(), std::string cdr) {
  return {ros2::ns_of_s(t_s), std::move(topic), type, std::move(cdr)};
}

}  // namespace

std::string ros_token(const std::string& name) {
  std::string out;
  for (const char c : name)
    out += std::isalnum(static_cast<unsigned char>(c)) || c == '_' ? c : '_';
  if (out.empty() || std::isdigit(static_cast<unsigned char>(out[0]))) out = "_" + out;
  return out;
}

std::vector<BagMessage> tf_messages(const fs::path& file, const std::string& ego) {
  std::vector<BagMessage> out;
  if (!fs::exists(file)) return out;
  const Csv csv = read_csv(file);
  const std::size_t c_t = csv.index("t_s"), c_v = csv.index("vehicle"), c_x = csv.index("x_m"),
                    c_y = csv.index("y_m"), c_z = csv.index("z_m"), c_yaw = csv.index("yaw_rad");
  ros2::TFMessage tf;
  double t_s = 0.0;
  const auto flush = [&] {
    if (!tf.transforms.empty())
      out.push_back(message(t_s, "/tf", ros2::tf_message_type, ros2::encode(tf)));
    tf.transforms.clear();
  };
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    const double t = csv.num(r, c_t, "t_s");
    if (r == 0 || t != t_s) flush();
    t_s = t;
    const std::string& v = csv.rows[r][c_v];
    ros2::TransformStamped ts;
    ts.header = header(t, kMcapMapFrame);
    ts.child_frame_id = v == ego ? std::string(kMcapBaseFrame) : v;
    ts.translation = {csv.num(r, c_x, "x_m"), csv.num(r, c_y, "y_m"), csv.num(r, c_z, "z_m")};
    ts.rotation = yaw_quaternion(csv.num(r, c_yaw, "yaw_rad"));
    tf.transforms.push_back(ts);
  }
  flush();
  return out;
}

BagMessage tf_static_message(const SensorMount& mount) {
  ros2::TransformStamped ts;
  ts.header = header(0.0, kMcapBaseFrame);
  ts.child_frame_id = kMcapLidarFrame;
  const Eigen::Vector3d p = mount.T_vehicle_sensor.translation();
  const Eigen::Quaterniond q(mount.T_vehicle_sensor.rotation());
  ts.translation = {p.x(), p.y(), p.z()};
  ts.rotation = {q.x(), q.y(), q.z(), q.w()};
  return message(0.0, "/tf_static", ros2::tf_message_type, ros2::encode(ros2::TFMessage{{ts}}));
}

std::vector<BagMessage> ground_truth_markers(const RunFrames& rf) {
  std::vector<BagMessage> out;
  for (const eval::EvalFrame& f : rf.frames) {
    const ros2::Header h = header(f.t_s, kMcapLidarFrame);
    ros2::MarkerArray a = cleared(h, "ground_truth");
    for (const eval::GtObject& g : f.gt)
      a.markers.push_back(cube(h, "ground_truth", static_cast<int>(g.actor_id), g.box_sensor,
                               g.is_target ? ros2::ColorRGBA{0.1f, 0.9f, 0.2f, 0.5f}
                                           : ros2::ColorRGBA{0.5f, 0.8f, 0.5f, 0.4f}));
    out.push_back(message(f.t_s, "/perception/ground_truth/markers", ros2::marker_array_type,
                          ros2::encode(a)));
  }
  return out;
}

std::vector<BagMessage> detector_messages(const fs::path& run_dir, const RunFrames& rf) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(run_dir / "detections", ec))
    if (e.path().extension() == ".jsonl") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  std::vector<BagMessage> out;
  for (std::size_t k = 0; k < files.size(); ++k) {
    const std::string name = files[k].stem().string();
    const std::string topic = "/perception/" + ros_token(name);
    const auto by_frame = read_jsonl(files[k]);
    for (std::size_t i = 0; i < rf.frames.size(); ++i) {
      const eval::EvalFrame& f = rf.frames[i];
      const ros2::Header h = header(f.t_s, kMcapLidarFrame);
      ros2::MarkerArray a = cleared(h, name);
      // As Autoware's detectors publish: base_link, stamped with the cloud (the sweep start).
      ros2::DetectedObjects objects{header(rf.sweeps[i].t_start_s, kMcapBaseFrame), {}};
      const auto it = by_frame.find(f.frame);
      if (it != by_frame.end())
        for (std::size_t j = 0; j < it->second.size(); ++j) {
          const Obstacle& o = it->second[j];
          const Box3 b{o.centre, o.length_m, o.width_m, o.height_m, o.yaw_rad.value_or(0.0)};
          a.markers.push_back(cube(h, name, static_cast<int>(j), b, palette(k)));
          objects.objects.push_back(ros2::detected_object_of(o, rf.mount.T_vehicle_sensor));
        }
      out.push_back(message(f.t_s, topic + "/markers", ros2::marker_array_type, ros2::encode(a)));
      out.push_back(
          message(f.t_s, topic + "/objects", ros2::detected_objects_type, ros2::encode(objects)));
    }
  }
  return out;
}

std::vector<BagMessage> gnss_fixes(const fs::path& file, const std::string& ego) {
  std::vector<BagMessage> out;
  if (!fs::exists(file)) return out;
  const Csv csv = read_csv(file);
  const std::size_t c_v = csv.index("vehicle"), c_t = csv.index("epoch_s"),
                    c_out = csv.index("output_s"), c_q = csv.index("quality"),
                    c_lat = csv.index("lat_deg"), c_lon = csv.index("lon_deg"),
                    c_h = csv.index("height_m"), c_sh = csv.index("sigma_h_m"),
                    c_sv = csv.index("sigma_v_m");
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    const std::string& v = csv.rows[r][c_v];
    ros2::NavSatFix f;
    f.header = header(csv.num(r, c_t, "epoch_s"), v == ego ? "gnss_link" : v);
    // GGA quality (NMEA 0183): 0 invalid, 1 GPS, 2 DGPS, 4 RTK fixed, 5 RTK float.
    const auto q = csv.count(r, c_q, "quality", 9);
    f.status = q == 0   ? ros2::NavSatFix::kNoFix
               : q == 1 ? ros2::NavSatFix::kFix
               : q == 2 ? ros2::NavSatFix::kSbasFix
                        : ros2::NavSatFix::kGbasFix;
    f.latitude = csv.num(r, c_lat, "lat_deg");
    f.longitude = csv.num(r, c_lon, "lon_deg");
    f.altitude = csv.num(r, c_h, "height_m");
    const double sh = csv.num(r, c_sh, "sigma_h_m"), sv = csv.num(r, c_sv, "sigma_v_m");
    f.position_covariance = {sh * sh, 0, 0, 0, sh * sh, 0, 0, 0, sv * sv};
    f.position_covariance_type = ros2::NavSatFix::kDiagonalKnown;
    out.push_back(message(csv.num(r, c_out, "output_s"),
                          "/sensing/gnss/" + ros_token(v) + "/nav_sat_fix", ros2::nav_sat_fix_type,
                          ros2::encode(f)));
  }
  return out;
}

std::vector<BagMessage> target_errors(const fs::path& file) {
  std::vector<BagMessage> out;
  if (!fs::exists(file)) return out;
  const Csv csv = read_csv(file);
  const std::size_t c_t = csv.index("t_s"), c_d = csv.index("detector"), c_m = csv.index("matched"),
                    c_xe = csv.index("x_est_m"), c_xg = csv.index("x_gt_m"),
                    c_ye = csv.index("y_est_m"), c_yg = csv.index("y_gt_m");
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    if (csv.rows[r][c_m] != "1" || csv.rows[r][c_xe].empty() || csv.rows[r][c_xg].empty()) continue;
    const double t = csv.num(r, c_t, "t_s");
    ros2::Vector3Stamped e;
    e.header = header(t, kMcapLidarFrame);
    e.vector = {csv.num(r, c_xe, "x_est_m") - csv.num(r, c_xg, "x_gt_m"),
                csv.num(r, c_ye, "y_est_m") - csv.num(r, c_yg, "y_gt_m"), 0.0};
    out.push_back(message(t, "/perception/" + ros_token(csv.rows[r][c_d]) + "/target_error",
                          ros2::vector3_stamped_type, ros2::encode(e)));
  }
  return out;
}

}  // namespace lb::detail
