// KITTI object benchmark files: calib/NNNNNN.txt and label_2/NNNNNN.txt (Geiger et al., "Are
// we ready for autonomous driving?", CVPR 2012; the devkit's readme), and the tracking
// benchmark's label_02 and calib files (kitti.hpp).
#include <cmath>
#include <cstdio>
#include <fstream>
#include <lb/core/error.hpp>
#include <lb/formats/kitti.hpp>
#include <optional>
#include <sstream>

namespace lb {
namespace fs = std::filesystem;

namespace {

std::vector<double> numbers_of(const std::string& text, const std::string& file, int line,
                               const std::string& field) {
  std::istringstream in(text);
  std::vector<double> v;
  std::string tok;
  while (in >> tok) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(tok, &used));
      if (used != tok.size()) throw std::invalid_argument(tok);
    } catch (const std::exception&) {
      throw ConfigError(file, line, field, "not a number: '" + tok + "'");
    }
  }
  return v;
}

void append_matrix(std::string& out, const char* key, const Eigen::MatrixXd& m) {
  out += key;  // with its ':' where the format has one
  char buf[32];
  for (int r = 0; r < m.rows(); ++r)
    for (int c = 0; c < m.cols(); ++c) {
      std::snprintf(buf, sizeof buf, " %.12e", m(r, c));
      out += buf;
    }
  out += '\n';
}

double wrap_pi(double a) {
  while (a > M_PI) a -= 2.0 * M_PI;
  while (a <= -M_PI) a += 2.0 * M_PI;
  return a;
}

}  // namespace

KittiCalib read_kitti_calib(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError(file.string(), 0, "", "cannot read the calibration file");
  std::optional<std::vector<double>> tr, r0;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    const std::string key = line.substr(0, colon);
    if (key != "Tr_velo_to_cam" && key != "R0_rect") continue;
    auto v = numbers_of(line.substr(colon + 1), file.string(), n, key);
    const std::size_t want = key == "R0_rect" ? 9 : 12;
    if (v.size() != want)
      throw ConfigError(
          file.string(), n, key,
          std::to_string(want) + " numbers expected, got " + std::to_string(v.size()));
    (key == "R0_rect" ? r0 : tr) = std::move(v);
  }
  if (!tr) throw ConfigError(file.string(), 0, "Tr_velo_to_cam", "missing");
  if (!r0) throw ConfigError(file.string(), 0, "R0_rect", "missing");
  KittiCalib c;
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 4; ++k) T(r, k) = (*tr)[std::size_t(r * 4 + k)];
  c.T_cam_velo.matrix() = T;
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) c.R0_rect(r, k) = (*r0)[std::size_t(r * 3 + k)];
  return c;
}

std::vector<KittiObject> read_kitti_labels(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError(file.string(), 0, "", "cannot read the label file");
  std::vector<KittiObject> out;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    std::istringstream ls(line);
    KittiObject l;
    if (!(ls >> l.type)) continue;  // blank line
    if (l.type == "DontCare") continue;
    std::string rest;
    std::getline(ls, rest);
    // truncated occluded alpha bbox(4) h w l x y z rotation_y [score]
    const auto v = numbers_of(rest, file.string(), n, l.type);
    if (v.size() != 14 && v.size() != 15)
      throw ConfigError(file.string(), n, "label",
                        "15 or 16 fields expected (type ... rotation_y [score]), got " +
                            std::to_string(v.size() + 1));
    l.truncated = v[0];
    // An integer 0..3 in KITTI's files; any other value (a cast of which may be undefined) is
    // "unknown", since nothing read from the labels depends on it.
    l.occluded = v[1] >= 0.0 && v[1] <= 3.0 ? static_cast<int>(v[1]) : 3;
    l.alpha_rad = v[2];
    for (int i = 0; i < 4; ++i) l.bbox[i] = v[std::size_t(3 + i)];
    l.h_m = v[7];
    l.w_m = v[8];
    l.l_m = v[9];
    l.location_m = Eigen::Vector3d(v[10], v[11], v[12]);
    l.rotation_y_rad = v[13];
    l.line = n;
    if (!(l.h_m > 0 && l.w_m > 0 && l.l_m > 0))
      throw ConfigError(file.string(), n, "dimensions", "h, w and l must be > 0");
    out.push_back(l);
  }
  return out;
}

std::string format_kitti_calib(const Eigen::Matrix<double, 3, 4>& P, const KittiCalib& calib,
                               const Pose& T_velo_imu, KittiBenchmark benchmark) {
  const bool tracking = benchmark == KittiBenchmark::kTracking;
  std::string out;
  for (const char* key : {"P0:", "P1:", "P2:", "P3:"}) append_matrix(out, key, P);
  append_matrix(out, tracking ? "R_rect" : "R0_rect:", calib.R0_rect);
  append_matrix(
      out, tracking ? "Tr_velo_cam" : "Tr_velo_to_cam:", calib.T_cam_velo.matrix().topRows<3>());
  append_matrix(out,
                tracking ? "Tr_imu_velo" : "Tr_imu_to_velo:", T_velo_imu.matrix().topRows<3>());
  return out;
}

std::string kitti_label_text(const std::vector<KittiObject>& objects) {
  std::string out;
  for (const KittiObject& o : objects) {
    char line[320];
    std::snprintf(line, sizeof line,
                  "%s %.2f %d %.4f %.2f %.2f %.2f %.2f %.4f %.4f %.4f %.4f %.4f %.4f %.4f\n",
                  o.type.c_str(), o.truncated, o.occluded, o.alpha_rad, o.bbox[0], o.bbox[1],
                  o.bbox[2], o.bbox[3], o.h_m, o.w_m, o.l_m, o.location_m.x(), o.location_m.y(),
                  o.location_m.z(), o.rotation_y_rad);
    out += line;
  }
  return out;
}

int kitti_tracking_truncation(double truncated) {
  return truncated <= 0.0 ? 0 : truncated >= 1.0 ? 2 : 1;
}

std::string kitti_tracking_label_text(std::uint64_t frame,
                                      const std::vector<KittiObject>& objects) {
  std::string out;
  for (const KittiObject& o : objects) {
    char line[352];
    std::snprintf(line, sizeof line,
                  "%llu %u %s %d %d %.4f %.2f %.2f %.2f %.2f %.4f %.4f %.4f %.4f %.4f %.4f %.4f\n",
                  static_cast<unsigned long long>(frame), o.actor_id, o.type.c_str(),
                  kitti_tracking_truncation(o.truncated), o.occluded, o.alpha_rad, o.bbox[0],
                  o.bbox[1], o.bbox[2], o.bbox[3], o.h_m, o.w_m, o.l_m, o.location_m.x(),
                  o.location_m.y(), o.location_m.z(), o.rotation_y_rad);
    out += line;
  }
  return out;
}

void set_kitti_box(const Box3& b, const Pose& T_cam_velo, KittiObject& o) {
  o.location_m = T_cam_velo * (b.centre - Eigen::Vector3d(0, 0, b.height_m / 2));
  o.rotation_y_rad = wrap_pi(-b.yaw_rad - M_PI / 2);
  o.alpha_rad = wrap_pi(o.rotation_y_rad - std::atan2(o.location_m.x(), o.location_m.z()));
  o.h_m = b.height_m, o.w_m = b.width_m, o.l_m = b.length_m;
}

Box3 kitti_box_velo(const KittiObject& label, const KittiCalib& calib) {
  // x_rect = R0 * T_cam_velo * x_velo (devkit readme), so x_velo = inv(Tr) * inv(R0) * x_rect.
  const Eigen::Vector3d x_ref = calib.R0_rect.inverse() * label.location_m;
  const Eigen::Vector3d bottom_velo = calib.T_cam_velo.inverse() * x_ref;
  Box3 b;
  b.centre = bottom_velo + Eigen::Vector3d(0, 0, label.h_m / 2.0);
  b.length_m = label.l_m;
  b.width_m = label.w_m;
  b.height_m = label.h_m;
  // rotation_y turns about the camera's y (down) from its x (right); the LiDAR's yaw turns about
  // z (up) from x (forward): yaw = -rotation_y - pi/2, wrapped into (-pi, pi].
  b.yaw_rad = std::remainder(-label.rotation_y_rad - M_PI / 2.0, 2.0 * M_PI);
  return b;
}

}  // namespace lb
