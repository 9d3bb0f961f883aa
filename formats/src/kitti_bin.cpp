#include <cmath>
#include <cstring>
#include <fstream>
#include <lb/core/atomic_file.hpp>
#include <lb/core/error.hpp>
#include <lb/formats/cloud_io.hpp>

namespace lb {

void write_kitti_bin(const LidarFrame& frame, const std::filesystem::path& path) {
  std::string bytes(frame.points.size() * 16, '\0');
  for (std::size_t i = 0; i < frame.points.size(); ++i) {
    const LidarPoint& p = frame.points[i];
    const float v[4] = {p.x, p.y, p.z, p.intensity / 255.0f};
    std::memcpy(&bytes[i * 16], v, 16);
  }
  write_file_atomic(path, bytes);
}

LidarFrame read_kitti_bin(const std::filesystem::path& path) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) throw ConfigError(path.string(), 0, "", "cannot read the point-cloud file");
  if (size % 16 != 0)
    throw ConfigError(path.string(), 0, "",
                      "KITTI .bin of " + std::to_string(size) +
                          " bytes: not a whole number of 16-byte points (x y z intensity)");
  std::ifstream in(path, std::ios::binary);
  std::string bytes(size, '\0');
  if (!in.read(bytes.data(), std::streamsize(size)))
    throw ConfigError(path.string(), 0, "", "read error");
  LidarFrame frame;
  frame.points.resize(size / 16);
  for (std::size_t i = 0; i < frame.points.size(); ++i) {
    float v[4];
    std::memcpy(v, &bytes[i * 16], 16);
    LidarPoint& p = frame.points[i];
    p.x = v[0];
    p.y = v[1];
    p.z = v[2];
    p.intensity = std::round(v[3] * 255.0f);
  }
  return frame;
}

}  // namespace lb
