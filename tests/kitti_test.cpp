// KITTI's text files (formats' kitti.hpp): calib and label_2 written and read back, labels'
// boxes in the LiDAR frame, malformed files.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <lb/core/error.hpp>
#include <lb/formats/kitti.hpp>
#include <string>

namespace fs = std::filesystem;

namespace {

// A file of the test's own folder with `text` in it (ctest runs each test as its own process:
// the folder is shared, the names are not).
fs::path file_with(const std::string& name, const std::string& text) {
  const fs::path d = fs::temp_directory_path() / "lb_kitti_test";
  fs::create_directories(d);
  std::ofstream(d / name) << text;
  return d / name;
}

// KITTI's axes: camera x = -velo y, y = -velo z, z = velo x, then translation t.
lb::KittiCalib calib_of(const Eigen::Vector3d& t, const Eigen::Matrix3d& R0) {
  lb::KittiCalib c;
  c.T_cam_velo.linear() << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  c.T_cam_velo.translation() = t;
  c.R0_rect = R0;
  return c;
}

fs::path calib_file(const std::string& name, const lb::KittiCalib& c) {
  const Eigen::Matrix<double, 3, 4> P = Eigen::Matrix<double, 3, 4>::Identity();
  return file_with(name,
                   lb::format_kitti_calib(P, c, lb::Pose::Identity(), lb::KittiBenchmark::kObject));
}

}  // namespace

TEST(KittiFiles, CalibAndLabelToLidarFrame) {
  const lb::KittiCalib written = calib_of({0.1, -0.2, -0.3}, Eigen::Matrix3d::Identity());
  const lb::KittiCalib c = lb::read_kitti_calib(calib_file("calib.txt", written));
  EXPECT_TRUE(c.T_cam_velo.isApprox(written.T_cam_velo, 1e-15));
  const auto labels = lb::read_kitti_labels(
      file_with("label.txt",
                "Car 0.00 0 -1.5 600 170 700 250 1.50 1.60 3.90 1.00 1.50 10.00 0.30\n"
                "DontCare -1 -1 -10 500 170 520 190 -1 -1 -1 -1000 -1000 -1000 -10\n"
                "Pedestrian 0.00 1 0.2 100 100 120 200 1.80 0.60 0.80 -2.00 1.60 8.00 0.00 0.9\n"));
  ASSERT_EQ(labels.size(), 2u);  // DontCare dropped
  EXPECT_EQ(labels[0].type, "Car");
  EXPECT_EQ(labels[1].type, "Pedestrian");
  EXPECT_EQ(labels[1].occluded, 1);
  EXPECT_EQ(labels[1].line, 3);
  // x_velo = R^T (x_cam - t) = (z - tz, -(x - tx), -(y - ty)) = (10.3, -0.9, -1.7) for the
  // bottom centre; the box centre is h/2 = 0.75 higher; yaw = -0.3 - pi/2.
  const lb::Box3 b = lb::kitti_box_velo(labels[0], c);
  EXPECT_NEAR(b.centre.x(), 10.3, 1e-12);
  EXPECT_NEAR(b.centre.y(), -0.9, 1e-12);
  EXPECT_NEAR(b.centre.z(), -0.95, 1e-12);
  EXPECT_NEAR(b.yaw_rad, -0.3 - M_PI / 2, 1e-12);
  EXPECT_DOUBLE_EQ(b.length_m, 3.9);
  EXPECT_DOUBLE_EQ(b.width_m, 1.6);
  EXPECT_DOUBLE_EQ(b.height_m, 1.5);
  const lb::Box3 p = lb::kitti_box_velo(labels[1], c);  // (8.3, 2.1, -1.8) bottom, +0.9
  EXPECT_NEAR(p.centre.x(), 8.3, 1e-12);
  EXPECT_NEAR(p.centre.y(), 2.1, 1e-12);
  EXPECT_NEAR(p.centre.z(), -0.9, 1e-12);
  EXPECT_NEAR(p.yaw_rad, -M_PI / 2, 1e-12);
}

TEST(KittiFiles, RectificationIsUndone) {
  // R0 maps reference (x, y, z) to rectified (z, y, -x); its inverse maps (1, 1.5, 10) to
  // (-10, 1.5, 1), which the axes of Tr (t = 0) take to velo (1, 10, -1.5).
  Eigen::Matrix3d R0;
  R0 << 0, 0, 1, 0, 1, 0, -1, 0, 0;
  const fs::path calib = calib_file("calib_r0.txt", calib_of({0, 0, 0}, R0));
  const fs::path label =
      file_with("label_r0.txt", "Van 0 0 0 0 0 1 1 2.00 2.00 5.00 1.00 1.50 10.00 -1.5707963\n");
  const lb::Box3 b =
      lb::kitti_box_velo(lb::read_kitti_labels(label)[0], lb::read_kitti_calib(calib));
  EXPECT_NEAR(b.centre.x(), 1.0, 1e-12);
  EXPECT_NEAR(b.centre.y(), 10.0, 1e-12);
  EXPECT_NEAR(b.centre.z(), -0.5, 1e-12);
  EXPECT_NEAR(b.yaw_rad, 0.0, 1e-6);
}

TEST(KittiFiles, WrittenLabelsReadBackToTheirBoxes) {
  lb::Box3 box;
  box.centre = Eigen::Vector3d(12.0, -3.0, -0.55);
  box.length_m = 4.5, box.width_m = 1.9, box.height_m = 1.5, box.yaw_rad = 0.4;
  const lb::KittiCalib calib = calib_of({0, 0, 0}, Eigen::Matrix3d::Identity());
  lb::KittiObject o;
  o.type = "Car";
  o.occluded = 0;
  lb::set_kitti_box(box, calib.T_cam_velo, o);
  const auto back = lb::read_kitti_labels(file_with("written.txt", lb::kitti_label_text({o})));
  ASSERT_EQ(back.size(), 1u);
  const lb::Box3 b = lb::kitti_box_velo(back[0], calib);
  EXPECT_NEAR(b.centre.x(), box.centre.x(), 1e-4);  // "%.4f" in the file
  EXPECT_NEAR(b.centre.y(), box.centre.y(), 1e-4);
  EXPECT_NEAR(b.centre.z(), box.centre.z(), 1e-4);
  EXPECT_NEAR(b.yaw_rad, box.yaw_rad, 1e-4);
  EXPECT_NEAR(b.length_m, box.length_m, 1e-4);
  EXPECT_EQ(lb::kitti_tracking_label_text(5, {o}).substr(0, 12), "5 0 Car 0 0 ");
}

TEST(KittiFiles, BadFilesNameFileLineField) {
  try {
    lb::read_kitti_calib(
        file_with("calib_bad.txt", "R0_rect: 1 0 0 0 1 0 0 0 1\nTr_velo_to_cam: 1 2 3\n"));
    FAIL();
  } catch (const lb::ConfigError& e) {
    EXPECT_EQ(e.line(), 2);
    EXPECT_EQ(e.field(), "Tr_velo_to_cam");
  }
  try {
    lb::read_kitti_labels(
        file_with("label_bad.txt", "Car 0 0 0 0 0 1 1 1.5 1.6 3.9 1 1.5 ten 0\n"));
    FAIL();
  } catch (const lb::ConfigError& e) {
    EXPECT_EQ(e.line(), 1);
    EXPECT_NE(std::string(e.what()).find("ten"), std::string::npos);
  }
}
