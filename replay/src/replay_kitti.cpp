// KITTI object benchmark files: calib/NNNNNN.txt and label_2/NNNNNN.txt (Geiger et al., "Are
// we ready for autonomous driving?", CVPR 2012; the devkit's readme), and labels as GtObjects.
#include <cmath>
#include <fstream>
#include <lb/core/error.hpp>
#include <lb/eval/association.hpp>
#include <lb/formats/kitti_classes.hpp>
#include <lb/replay/replay.hpp>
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

std::vector<KittiLabel> read_kitti_labels(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError(file.string(), 0, "", "cannot read the label file");
  std::vector<KittiLabel> out;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    std::istringstream ls(line);
    KittiLabel l;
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
    l.h_m = v[7];
    l.w_m = v[8];
    l.l_m = v[9];
    l.location_cam = Eigen::Vector3d(v[10], v[11], v[12]);
    l.rotation_y_rad = v[13];
    l.line = n;
    if (!(l.h_m > 0 && l.w_m > 0 && l.l_m > 0))
      throw ConfigError(file.string(), n, "dimensions", "h, w and l must be > 0");
    out.push_back(l);
  }
  return out;
}

Box3 kitti_box_velo(const KittiLabel& label, const KittiCalib& calib) {
  // x_rect = R0 * T_cam_velo * x_velo (devkit readme), so x_velo = inv(Tr) * inv(R0) * x_rect.
  const Eigen::Vector3d x_ref = calib.R0_rect.inverse() * label.location_cam;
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

bool in_camera_fov(const Eigen::Vector3d& p_velo, const KittiCalib& calib, double fov_deg) {
  if (fov_deg <= 0.0) return true;
  const Eigen::Vector3d c = calib.R0_rect * (calib.T_cam_velo * p_velo);
  return c.z() > 0.0 && std::abs(std::atan2(c.x(), c.z())) <= fov_deg / 2.0 * M_PI / 180.0;
}

std::vector<eval::GtObject> replay_ground_truth(const std::vector<KittiLabel>& labels,
                                                const KittiCalib& calib, const LidarFrame& frame) {
  std::vector<eval::GtObject> gt;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    eval::GtObject g;
    g.actor_id = static_cast<std::uint32_t>(i + 1);
    g.cls = object_class_of_kitti_type(labels[i].type).value_or(ObjectClass::kUnknown);
    g.box_sensor = kitti_box_velo(labels[i], calib);
    const Box3& b = g.box_sensor;
    const double c = std::cos(b.yaw_rad), s = std::sin(b.yaw_rad);
    for (const LidarPoint& p : frame.points) {
      const Eigen::Vector3d d = Eigen::Vector3d(p.x, p.y, p.z) - b.centre;
      const double u = c * d.x() + s * d.y(), v = -s * d.x() + c * d.y();
      if (std::abs(u) <= b.length_m / 2 && std::abs(v) <= b.width_m / 2 &&
          std::abs(d.z()) <= b.height_m / 2)
        ++g.n_points;
    }
    gt.push_back(g);
  }
  return gt;
}

}  // namespace lb
