// PCD and KITTI .bin round trips and malformed files.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <lb/core/error.hpp>
#include <lb/formats/cloud_io.hpp>

namespace fs = std::filesystem;

namespace {

fs::path temp_dir() {
  const fs::path d = fs::temp_directory_path() / "lb_cloud_io_test";
  fs::create_directories(d);
  return d;
}

lb::LidarFrame sample_frame() {
  lb::LidarFrame f;
  for (int i = 0; i < 500; ++i) {
    lb::LidarPoint p;
    p.x = 0.5f * i - 40.0f;
    p.y = -0.25f * i;
    p.z = 0.01f * i - 1.8f;
    p.intensity = float(i % 256);
    p.time_s = 1e-4f * i;
    p.ring = static_cast<std::uint16_t>(i % 16);
    p.actor_id = static_cast<std::uint32_t>(i % 5);
    p.material = static_cast<std::uint8_t>(i % 14);
    p.object_id = static_cast<std::uint32_t>(70000 + i);
    f.points.push_back(p);
  }
  return f;
}

// A decoded capture's layout: velodyne_pointcloud's PointXYZIRT fields, the laser id by ring,
// and none of the simulator's labels (they read back as 0).
TEST(CloudIo, PcdWithoutGroundTruthHasTheLaserIdInstead) {
  const lb::LidarFrame f = sample_frame();
  const fs::path p = temp_dir() / "capture.pcd";
  lb::PcdFields fields;
  fields.ground_truth = false;
  for (std::uint16_t r = 0; r < 16; ++r) fields.laser_of_ring.push_back(std::uint16_t(100 + r));
  lb::write_pcd(f, p, fields);
  std::ifstream in(p, std::ios::binary);
  const std::string file((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(file.find("\nFIELDS x y z intensity ring time laser_id\nSIZE 4 4 4 4 2 4 2\n"
                      "TYPE F F F F U F U\nCOUNT 1 1 1 1 1 1 1\n"),
            std::string::npos);
  const std::string data = file.substr(file.find("DATA binary\n") + 12);
  ASSERT_EQ(data.size(), f.points.size() * 24);
  for (std::size_t i = 0; i < f.points.size(); ++i) {
    std::uint16_t laser_id = 0;
    std::memcpy(&laser_id, data.data() + i * 24 + 22, 2);
    EXPECT_EQ(laser_id, 100 + f.points[i].ring);
  }
  const lb::LidarFrame g = lb::read_pcd(p);
  ASSERT_EQ(g.points.size(), f.points.size());
  EXPECT_EQ(g.points[7].ring, f.points[7].ring);
  EXPECT_EQ(g.points[7].time_s, f.points[7].time_s);
  EXPECT_EQ(g.points[7].actor_id, 0u);
  EXPECT_EQ(g.points[7].material, 0u);
}

TEST(CloudIo, PcdRoundTripKeepsEveryField) {
  const lb::LidarFrame f = sample_frame();
  const fs::path p = temp_dir() / "a.pcd";
  lb::write_pcd(f, p);
  std::ifstream in(p);
  std::string header((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(header.find("FIELDS x y z intensity ring time actor_id material object_id"),
            std::string::npos);
  EXPECT_NE(header.find("DATA binary"), std::string::npos);
  const lb::LidarFrame g = lb::read_pcd(p);
  ASSERT_EQ(g.points.size(), f.points.size());
  for (size_t i = 0; i < f.points.size(); ++i) {
    const auto &a = f.points[i], &b = g.points[i];
    EXPECT_EQ(a.x, b.x);
    EXPECT_EQ(a.y, b.y);
    EXPECT_EQ(a.z, b.z);
    EXPECT_EQ(a.intensity, b.intensity);
    EXPECT_EQ(a.time_s, b.time_s);
    EXPECT_EQ(a.ring, b.ring);
    EXPECT_EQ(a.actor_id, b.actor_id);
    EXPECT_EQ(a.material, b.material);
    EXPECT_EQ(a.object_id, b.object_id);
  }
}

TEST(CloudIo, EmptyFrameRoundTrips) {
  const fs::path p = temp_dir() / "empty.pcd", b = temp_dir() / "empty.bin";
  lb::write_pcd(lb::LidarFrame{}, p);
  lb::write_kitti_bin(lb::LidarFrame{}, b);
  EXPECT_TRUE(lb::read_pcd(p).points.empty());
  EXPECT_TRUE(lb::read_kitti_bin(b).points.empty());
  EXPECT_EQ(fs::file_size(b), 0u);
}

TEST(CloudIo, PcdWithoutRingOrTimeIsRead) {
  const fs::path p = temp_dir() / "xyz.pcd";
  std::ofstream(p) << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z intensity\nSIZE 4 4 4 4\n"
                      "TYPE F F F F\nCOUNT 1 1 1 1\nWIDTH 2\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\n"
                      "POINTS 2\nDATA ascii\n1 2 3 40\n-4 5.5 6 7\n";
  const lb::LidarFrame f = lb::read_pcd(p);
  ASSERT_EQ(f.points.size(), 2u);
  EXPECT_FLOAT_EQ(f.points[1].x, -4.0f);
  EXPECT_FLOAT_EQ(f.points[1].y, 5.5f);
  EXPECT_FLOAT_EQ(f.points[0].intensity, 40.0f);
  EXPECT_EQ(f.points[0].ring, 0);
  EXPECT_EQ(f.points[1].time_s, 0.0f);
}

TEST(CloudIo, PcdWithAWrongHeaderThrows) {
  const fs::path p = temp_dir() / "bad.pcd";
  std::ofstream(p) << "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4\nTYPE F F F\n"
                      "COUNT 1 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2 3\n";
  EXPECT_THROW(lb::read_pcd(p), lb::ConfigError);
  const fs::path q = temp_dir() / "noxyz.pcd";
  std::ofstream(q) << "# .PCD v0.7\nVERSION 0.7\nFIELDS a b\nSIZE 4 4\nTYPE F F\n"
                      "COUNT 1 1\nWIDTH 1\nHEIGHT 1\nPOINTS 1\nDATA ascii\n1 2\n";
  try {
    lb::read_pcd(q);
    FAIL() << "no error";
  } catch (const lb::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("no x, y and z"), std::string::npos);
  }
  EXPECT_THROW(lb::read_pcd(temp_dir() / "absent.pcd"), lb::ConfigError);
}

TEST(CloudIo, KittiBinRoundTrip) {
  const lb::LidarFrame f = sample_frame();
  const fs::path p = temp_dir() / "a.bin";
  lb::write_kitti_bin(f, p);
  EXPECT_EQ(fs::file_size(p), f.points.size() * 16);
  const lb::LidarFrame g = lb::read_kitti_bin(p);
  ASSERT_EQ(g.points.size(), f.points.size());
  for (size_t i = 0; i < f.points.size(); ++i) {
    EXPECT_EQ(g.points[i].x, f.points[i].x);
    EXPECT_EQ(g.points[i].z, f.points[i].z);
    EXPECT_EQ(g.points[i].intensity, f.points[i].intensity);
  }
}

TEST(CloudIo, KittiBinOf17BytesIsRejected) {
  const fs::path p = temp_dir() / "17.bin";
  std::ofstream(p, std::ios::binary) << std::string(17, 'a');
  try {
    lb::read_kitti_bin(p);
    FAIL() << "no error";
  } catch (const lb::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("17 bytes"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("16-byte"), std::string::npos) << e.what();
  }
}

TEST(CloudIo, WritersLeaveNoTemporaryFiles) {
  const fs::path d = temp_dir() / "atomic";
  fs::remove_all(d);
  fs::create_directories(d);
  lb::write_pcd(sample_frame(), d / "x.pcd");
  lb::write_kitti_bin(sample_frame(), d / "x.bin");
  int n = 0;
  for (const auto& e : fs::directory_iterator(d)) n += e.path().filename().string()[0] != '.';
  EXPECT_EQ(n, 2);
  EXPECT_EQ(std::distance(fs::directory_iterator(d), fs::directory_iterator{}), 2);
}

}  // namespace
