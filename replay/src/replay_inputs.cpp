// Replay inputs: discovery of cloud files, reading, intensity scale, rings and mounting.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <lb/core/error.hpp>
#include <lb/formats/cloud_io.hpp>
#include <lb/replay/replay.hpp>
#include <lb/sensors/vlp16_pcap.hpp>
#include <limits>

namespace lb {
namespace fs = std::filesystem;

const char* to_string(CloudFormat f) {
  switch (f) {
    case CloudFormat::kPcap:
      return "pcap";
    case CloudFormat::kPcd:
      return "pcd";
    case CloudFormat::kKittiBin:
      return "kitti_bin";
    case CloudFormat::kMcap:
      return "mcap";
  }
  return "?";
}

const char* to_string(IntensityScale s) { return s == IntensityScale::kUnit ? "0-1" : "0-255"; }

namespace {

std::optional<CloudFormat> format_of(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".pcap") return CloudFormat::kPcap;
  if (ext == ".pcd") return CloudFormat::kPcd;
  if (ext == ".bin") return CloudFormat::kKittiBin;
  if (ext == ".mcap") return CloudFormat::kMcap;
  return std::nullopt;
}

void check_bin_size(const fs::path& p) {
  std::error_code ec;
  const auto size = fs::file_size(p, ec);
  if (ec) throw ConfigError(p.string(), 0, "", "cannot read the point-cloud file");
  if (size % 16 != 0)
    throw ConfigError(p.string(), 0, "",
                      "KITTI .bin of " + std::to_string(size) +
                          " bytes: not a whole number of 16-byte points (x y z intensity)");
}

}  // namespace

std::vector<ReplayInput> discover_inputs(const std::vector<std::string>& paths) {
  std::vector<ReplayInput> out;
  for (const std::string& s : paths) {
    const fs::path p(s);
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
      std::vector<ReplayInput> found;
      for (const auto& e : fs::directory_iterator(p, ec)) {
        const auto f = format_of(e.path());
        if (f && e.is_regular_file()) found.push_back({e.path(), *f, ""});
      }
      if (ec) throw ConfigError(s, 0, "", "cannot list the folder: " + ec.message());
      if (found.empty())
        throw ConfigError(s, 0, "", "folder holds no .pcap, .pcd, .bin or .mcap files");
      std::sort(found.begin(), found.end(),
                [](const ReplayInput& a, const ReplayInput& b) { return a.path < b.path; });
      out.insert(out.end(), found.begin(), found.end());
    } else if (fs::is_regular_file(p, ec)) {
      const auto f = format_of(p);
      if (!f)
        throw ConfigError(s, 0, "", "unknown cloud format (expected .pcap, .pcd, .bin or .mcap)");
      out.push_back({p, *f, ""});
    } else {
      throw ConfigError(s, 0, "", "no such file or folder");
    }
  }
  if (out.empty()) throw ConfigError("(command line)", 0, "INPUT", "no input files");
  for (const ReplayInput& in : out)
    if (in.format == CloudFormat::kKittiBin)
      check_bin_size(in.path);
    else if (in.format == CloudFormat::kPcd)
      check_pcd_header(in.path);
  return out;
}

IntensityScale normalise_kitti_intensity(LidarFrame& frame) {
  float max_i = 0.0f;
  for (const LidarPoint& p : frame.points) max_i = std::max(max_i, p.intensity);
  // read_kitti_bin gives round(v * 255): v <= 1.0 everywhere means the file is 0..1.
  if (max_i <= 255.0f) return IntensityScale::kUnit;
  for (LidarPoint& p : frame.points) p.intensity = std::round(p.intensity / 255.0f);
  return IntensityScale::k255;
}

bool assign_rings_from_elevation(LidarFrame& frame, const LidarSpec& spec) {
  if (spec.lasers.size() < 2) return false;
  for (const LidarPoint& p : frame.points)
    if (p.ring != 0) return false;
  const std::vector<std::uint16_t> ring = rings_of_lasers(spec);
  for (LidarPoint& p : frame.points) {
    const double r_xy = std::hypot(double(p.x), double(p.y));
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < spec.lasers.size(); ++i) {
      const LidarLaser& l = spec.lasers[i];
      const double el_deg = std::atan2(double(p.z) - l.vertical_offset_m, r_xy) * 180.0 / M_PI;
      const double d = std::abs(el_deg - l.elevation_deg);
      if (d < best) {
        best = d;
        p.ring = ring[i];  // the nearest laser's ring (by elevation)
      }
    }
  }
  return true;
}

namespace {

void apply_sensor(ReplayFrame& rf, const ReplaySensor& sensor, bool may_assign_rings) {
  if (sensor.mount_height_m) {
    rf.frame.mount.height_above_ground_m = *sensor.mount_height_m;
    rf.frame.mount.T_vehicle_sensor.translation().z() = *sensor.mount_height_m;
  }
  if (sensor.spec && may_assign_rings)
    rf.rings_assigned = assign_rings_from_elevation(rf.frame, *sensor.spec);
}

}  // namespace

std::vector<ReplayFrame> read_replay_input(const ReplayInput& in, const ReplaySensor& sensor) {
  std::vector<ReplayFrame> out;
  if (in.format == CloudFormat::kPcap) {
    const Vlp16Capture cap = read_vlp16_pcap(in.path, {}, sensor.spec.value_or(vlp16_spec()));
    for (std::size_t i = 0; i < cap.frames.size(); ++i) {
      ReplayFrame rf{in.path, i, cap.frames[i], std::nullopt, false};
      apply_sensor(rf, sensor, false);
      out.push_back(std::move(rf));
    }
    return out;
  }
  if (in.format == CloudFormat::kMcap) {
    out = read_mcap_clouds(in);
    for (ReplayFrame& rf : out) apply_sensor(rf, sensor, true);
    return out;
  }
  ReplayFrame rf;
  rf.source = in.path;
  if (in.format == CloudFormat::kPcd) {
    rf.frame = read_pcd(in.path);
  } else {
    rf.frame = read_kitti_bin(in.path);
    rf.intensity_scale = normalise_kitti_intensity(rf.frame);
  }
  apply_sensor(rf, sensor, true);
  out.push_back(std::move(rf));
  return out;
}

}  // namespace lb
