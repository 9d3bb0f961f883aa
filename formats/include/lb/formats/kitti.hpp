#pragma once
// KITTI's text files (Geiger et al., "Are we ready for autonomous driving?", CVPR 2012; the
// devkit's readme): the object benchmark's calib/NNNNNN.txt and label_2/NNNNNN.txt, read
// (`lidarbench detect`) and written (the dataset export), the tracking benchmark's label_02 and
// calib files written (outputs.kitti_tracking), and a label's box in the LiDAR frame. The
// point clouds (velodyne/NNNNNN.bin) are in cloud_io.hpp, the types' table in kitti_classes.hpp.
#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <lb/core/types.hpp>
#include <string>
#include <vector>

namespace lb {

// The calibration a LiDAR reader needs: x_rect = R0_rect * T_cam_velo * x_velo.
struct KittiCalib {
  Eigen::Isometry3d T_cam_velo = Eigen::Isometry3d::Identity();  // Tr_velo_to_cam
  Eigen::Matrix3d R0_rect = Eigen::Matrix3d::Identity();         // rectifying rotation
};
// Tr_velo_to_cam and R0_rect of an object benchmark calib file (other keys ignored).
// ConfigError naming the file, line and key for a missing key or a bad number.
KittiCalib read_kitti_calib(const std::filesystem::path& file);

// Which benchmark's keys a calib file has: the object benchmark's P0..P3, R0_rect:,
// Tr_velo_to_cam:, Tr_imu_to_velo:, or the tracking benchmark's R_rect, Tr_velo_cam, Tr_imu_velo
// (without a colon after the last three).
enum class KittiBenchmark { kObject, kTracking };
// A calib file: `P` (one camera) as P0..P3, then R0_rect, T_cam_velo and T_velo_imu, each
// value "%.12e".
std::string format_kitti_calib(const Eigen::Matrix<double, 3, 4>& P, const KittiCalib& calib,
                               const Pose& T_velo_imu, KittiBenchmark benchmark);

// One label_2 object (KITTI devkit readme): camera frame x right, y down, z forward.
struct KittiObject {
  std::string type;                  // Car, Van, Truck, Pedestrian, Person_sitting, Cyclist, ...
  std::uint32_t actor_id = 0;        // the track id of the tracking layout
  double truncated = 0.0;            // fraction of the projected box outside the image [0..1]
  int occluded = 3;                  // 0 fully visible, 1 partly, 2 largely occluded, 3 unknown
  double alpha_rad = 0.0;            // observation angle [rad]
  double bbox[4] = {0, 0, 0, 0};     // left, top, right, bottom, clipped to the image [px]
  double h_m = 0, w_m = 0, l_m = 0;  // box height, width, length [m]
  Eigen::Vector3d location_m = Eigen::Vector3d::Zero();  // bottom-face centre, camera [m]
  double rotation_y_rad = 0.0;                           // about the camera's y axis [rad]
  int line = 0;  // read_kitti_labels: 1-based line in its file, for error messages
};

// The lines of a label_2 file; DontCare lines are dropped, an optional 16th field (a
// detection's score) is accepted. ConfigError naming the file, line and field for a bad line.
std::vector<KittiObject> read_kitti_labels(const std::filesystem::path& file);
// label_2 lines ("%.2f" truncation and bbox as KITTI writes them).
std::string kitti_label_text(const std::vector<KittiObject>& objects);

// The tracking benchmark's integer truncation: 0 wholly in the image, 1 partly, 2 wholly out.
int kitti_tracking_truncation(double truncated);
// label_02 lines of one frame: frame, track id (= actor id), then the object's fields with the
// integer truncation.
std::string kitti_tracking_label_text(std::uint64_t frame, const std::vector<KittiObject>& objects);

// Sets the object's location, size, rotation_y and alpha from a LiDAR-frame box: the location
// is the bottom-face centre in the camera (T_cam_velo; no rectification), rotation_y about the
// camera's y (down) axis ry = -yaw - pi/2, alpha = ry - atan2(x_cam, z_cam), both in (-pi, pi].
void set_kitti_box(const Box3& box_velo, const Pose& T_cam_velo, KittiObject& object);
// The label's box in the LiDAR frame: x_velo = inv(Tr) * inv(R0) * x_cam; centre z = bottom +
// h/2; yaw_velo = -rotation_y - pi/2.
Box3 kitti_box_velo(const KittiObject& label, const KittiCalib& calib);

}  // namespace lb
