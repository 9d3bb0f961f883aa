// KITTI labels as a replay's ground truth: the camera's field of view and the labels as
// GtObjects (the files themselves are formats' kitti.hpp).
#include <cmath>
#include <lb/eval/association.hpp>
#include <lb/formats/kitti_classes.hpp>
#include <lb/replay/replay.hpp>

namespace lb {

bool in_camera_fov(const Eigen::Vector3d& p_velo, const KittiCalib& calib, double fov_deg) {
  if (fov_deg <= 0.0) return true;
  const Eigen::Vector3d c = calib.R0_rect * (calib.T_cam_velo * p_velo);
  return c.z() > 0.0 && std::abs(std::atan2(c.x(), c.z())) <= fov_deg / 2.0 * M_PI / 180.0;
}

std::vector<eval::GtObject> replay_ground_truth(const std::vector<KittiObject>& labels,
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
