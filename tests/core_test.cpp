#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <lb/core/atomic_file.hpp>
#include <lb/core/error.hpp>
#include <lb/core/pose.hpp>

namespace fs = std::filesystem;

TEST(Pose, PlanarYawRoundTrip) {
  const lb::Pose T = lb::planar_pose(1, 2, 3, 0.7);
  EXPECT_NEAR(lb::yaw_of(T), 0.7, 1e-12);
  EXPECT_DOUBLE_EQ(T.translation().y(), 2.0);
}

TEST(Pose, InterpolateHalfway) {
  const lb::Pose a = lb::planar_pose(0, 0, 0, 0.0), b = lb::planar_pose(2, 0, 0, 1.0);
  const lb::Pose m = lb::interpolate(a, b, 0.5);
  EXPECT_NEAR(m.translation().x(), 1.0, 1e-12);
  EXPECT_NEAR(lb::yaw_of(m), 0.5, 1e-12);
}

TEST(Pose, WrapAngle) {
  EXPECT_NEAR(lb::wrap_angle(3 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(lb::wrap_angle(-0.5), -0.5, 1e-12);
  EXPECT_NEAR(lb::wrap_angle(2 * M_PI + 0.25), 0.25, 1e-12);
}

TEST(ConfigError, NamesFileLineField) {
  const lb::ConfigError e("a.yaml", 7, "duration_s", "must be positive");
  EXPECT_STREQ(e.what(), "a.yaml:7: field 'duration_s': must be positive");
}

TEST(AtomicFile, WritesAndLeavesNoTemp) {
  const fs::path dir = fs::temp_directory_path() / "lb_core_test_atomic";
  fs::remove_all(dir);
  fs::create_directories(dir);
  lb::write_file_atomic(dir / "x.txt", "hello");
  std::ifstream in(dir / "x.txt");
  std::string s;
  in >> s;
  EXPECT_EQ(s, "hello");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
  fs::remove_all(dir);
}

TEST(AtomicFile, UncommittedStreamLeavesNothing) {
  const fs::path dir = fs::temp_directory_path() / "lb_core_test_uncommitted";
  fs::remove_all(dir);
  fs::create_directories(dir);
  {
    lb::AtomicOfstream f(dir / "y.txt");
    f.stream() << "partial";
  }
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}

TEST(AtomicFile, UnwritableFolderIsAClearError) {
  EXPECT_THROW(lb::write_file_atomic("/nonexistent_dir_lb/x.txt", "x"), lb::RuntimeError);
}
