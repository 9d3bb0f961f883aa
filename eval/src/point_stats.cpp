// Point statistics of LiDAR frames (sim vs real, issue 13) and point_stats.json.
#include <algorithm>
#include <cmath>
#include <lb/core/atomic_file.hpp>
#include <lb/core/error.hpp>
#include <lb/eval/point_stats.hpp>
#include <lb/eval/results.hpp>

namespace lb::eval {

using nlohmann::json;

void PointStats::add(const LidarFrame& frame) {
  const std::uint64_t n = frame.points.size();
  min_ = frames_ == 0 ? n : std::min(min_, n);
  max_ = std::max(max_, n);
  ++frames_;
  points_ += n;
  for (const LidarPoint& p : frame.points) {
    const double r = std::sqrt(double(p.x) * p.x + double(p.y) * p.y + double(p.z) * p.z);
    if (!std::isfinite(r) || !std::isfinite(p.intensity)) {
      ++invalid_;
      continue;
    }
    if (p.ring >= rings_.size()) rings_.resize(std::size_t(p.ring) + 1, 0);
    ++rings_[p.ring];
    const double bin = std::floor(r / kRangeBinM);
    if (bin < double(kRangeBins))
      ++range_[std::size_t(bin)];
    else
      ++range_beyond_;
    // Calibrated reflectivity is 0..255; anything outside is clamped into the end bins.
    const double i = std::clamp(std::floor(double(p.intensity)), 0.0, double(kIntensityBins - 1));
    ++intensity_[std::size_t(i)];
  }
}

json PointStats::to_json() const {
  json rings_mean = json::array();
  for (std::uint64_t c : rings_) rings_mean.push_back(frames_ ? double(c) / double(frames_) : 0.0);
  return {{"frames", frames_},
          {"points",
           {{"total", points_},
            {"per_revolution_mean", points_mean()},
            {"per_revolution_min", points_min()},
            {"per_revolution_max", max_}}},
          {"invalid_points", invalid_},
          {"returns_per_ring", rings_},
          {"returns_per_ring_mean", rings_mean},
          {"range_hist", {{"bin_m", kRangeBinM}, {"counts", range_}, {"beyond", range_beyond_}}},
          {"intensity_hist", {{"bin", 1}, {"counts", intensity_}}}};
}

namespace {

std::uint64_t count_at(const json& j, const char* key, const std::string& file) {
  if (!j.is_object() || !j.contains(key) || !j[key].is_number_unsigned())
    throw ConfigError(file, 0, key, "missing or not a count");
  return j[key].get<std::uint64_t>();
}

json member(const json& j, const char* key) {
  return j.is_object() && j.contains(key) ? j[key] : json();
}

template <class C>
void counts_into(const json& j, const char* key, C& out, std::size_t want,
                 const std::string& file) {
  if (!j.is_array() || (want && j.size() != want))
    throw ConfigError(file, 0, key,
                      want ? std::to_string(want) + " counts expected" : "not an array");
  for (std::size_t i = 0; i < j.size(); ++i) {
    if (!j[i].is_number_unsigned()) throw ConfigError(file, 0, key, "not a count");
    out[i] = j[i].get<std::uint64_t>();
  }
}

}  // namespace

PointStats PointStats::from_json(const json& j, const std::string& file) {
  PointStats s;
  s.frames_ = count_at(j, "frames", file);
  const json pts = member(j, "points");
  s.points_ = count_at(pts, "total", file);
  s.min_ = count_at(pts, "per_revolution_min", file);
  s.max_ = count_at(pts, "per_revolution_max", file);
  s.invalid_ = j.contains("invalid_points") ? count_at(j, "invalid_points", file) : 0;
  const json rings = member(j, "returns_per_ring");
  if (rings.is_array() && rings.size() > 65536)
    throw ConfigError(file, 0, "returns_per_ring", "more rings than a uint16 ring id allows");
  s.rings_.resize(rings.is_array() ? rings.size() : 0);
  counts_into(rings, "returns_per_ring", s.rings_, 0, file);
  const json range = member(j, "range_hist");
  counts_into(member(range, "counts"), "range_hist.counts", s.range_, kRangeBins, file);
  s.range_beyond_ = count_at(range, "beyond", file);
  counts_into(member(member(j, "intensity_hist"), "counts"), "intensity_hist.counts", s.intensity_,
              kIntensityBins, file);
  return s;
}

void write_point_stats(const std::filesystem::path& file, const PointStats& s) {
  write_file_atomic(file, s.to_json().dump(1) + "\n");
}

PointStats read_point_stats(const std::filesystem::path& file) {
  return PointStats::from_json(read_json_file(file), file.string());
}

}  // namespace lb::eval
