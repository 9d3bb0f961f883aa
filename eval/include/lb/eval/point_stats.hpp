#pragma once
// Point statistics of a sequence of LiDAR frames, for comparing simulated clouds with
// recorded ones (issue 13; docs/evaluation.md "Sim vs real"): points per revolution, returns
// per ring, a range histogram (0-100 m, 1 m bins) and an intensity histogram (0-255).
// Simulated runs and `detect` replay runs write it as point_stats.json.
#include <array>
#include <cstdint>
#include <filesystem>
#include <lb/core/types.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace lb::eval {

inline constexpr const char* kPointStatsJson = "point_stats.json";

class PointStats {
 public:
  static constexpr std::size_t kRangeBins = 100;  // [k, k+1) m, k = 0..99
  static constexpr double kRangeBinM = 1.0;
  static constexpr std::size_t kIntensityBins = 256;  // [k, k+1), 255 includes 255.0

  // One revolution. Range = |(x, y, z)| in the sensor frame [m]; ranges >= 100 m count in
  // range_beyond(); points with a non-finite coordinate or intensity count in invalid() only.
  void add(const LidarFrame& frame);

  std::uint64_t frames() const { return frames_; }
  std::uint64_t points() const { return points_; }                 // all points of all frames
  std::uint64_t points_min() const { return frames_ ? min_ : 0; }  // per revolution
  std::uint64_t points_max() const { return max_; }
  double points_mean() const { return frames_ ? double(points_) / double(frames_) : 0.0; }
  const std::vector<std::uint64_t>& returns_per_ring() const { return rings_; }  // by ring id
  const std::array<std::uint64_t, kRangeBins>& range_hist() const { return range_; }
  std::uint64_t range_beyond() const { return range_beyond_; }
  const std::array<std::uint64_t, kIntensityBins>& intensity_hist() const { return intensity_; }
  std::uint64_t invalid() const { return invalid_; }

  nlohmann::json to_json() const;
  // ConfigError naming `file` for a document that is not a point_stats.json.
  static PointStats from_json(const nlohmann::json& j, const std::string& file);

 private:
  std::uint64_t frames_ = 0, points_ = 0, min_ = 0, max_ = 0, invalid_ = 0, range_beyond_ = 0;
  std::vector<std::uint64_t> rings_;
  std::array<std::uint64_t, kRangeBins> range_{};
  std::array<std::uint64_t, kIntensityBins> intensity_{};
};

// Atomic write / read of point_stats.json (read: ConfigError naming the file when malformed).
void write_point_stats(const std::filesystem::path& file, const PointStats& s);
PointStats read_point_stats(const std::filesystem::path& file);

}  // namespace lb::eval
