#include "checkpoint.hpp"

#include <cinttypes>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <lb/core/atomic_file.hpp>
#include <lb/core/error.hpp>
#include <lb/core/read_file.hpp>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>

namespace lb {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path checkpoint_dir(const fs::path& run_dir) { return run_dir / "checkpoint"; }

// JSON has no NaN: it is written as null and read back as NaN.
double num(const json& j) {
  return j.is_null() ? std::numeric_limits<double>::quiet_NaN() : j.get<double>();
}

json obstacle_to_json(const Obstacle& o) {
  return {{"id", o.id},
          {"c", {o.centre.x(), o.centre.y(), o.centre.z()}},
          {"s", {o.length_m, o.width_m, o.height_m}},
          {"yaw", o.yaw_rad ? json(*o.yaw_rad) : json(nullptr)},
          {"cls", static_cast<int>(o.cls)},
          {"conf", o.confidence},
          {"v", {o.velocity_mps.x(), o.velocity_mps.y()}},
          {"pts", o.point_indices}};
}

Obstacle obstacle_from_json(const json& j) {
  Obstacle o;
  o.id = j.at("id").get<int>();
  const json& c = j.at("c");
  o.centre = {num(c.at(0)), num(c.at(1)), num(c.at(2))};
  const json& s = j.at("s");
  o.length_m = num(s.at(0));
  o.width_m = num(s.at(1));
  o.height_m = num(s.at(2));
  if (!j.at("yaw").is_null()) o.yaw_rad = j.at("yaw").get<double>();
  o.cls = static_cast<ObjectClass>(j.at("cls").get<int>());
  o.confidence = num(j.at("conf"));
  o.velocity_mps = {num(j.at("v").at(0)), num(j.at("v").at(1))};
  o.point_indices = j.at("pts").get<std::vector<std::uint32_t>>();
  return o;
}

json to_json(const eval::DetectorFrame& d) {
  json obstacles = json::array();
  for (const Obstacle& o : d.obstacles) obstacles.push_back(obstacle_to_json(o));
  json timings = json::array();
  for (const StageTiming& t : d.timings) timings.push_back({t.stage, t.ms});
  return {{"obstacles", obstacles},
          {"frame_ms", d.frame_ms},
          {"timings", timings},
          {"failed", d.failed}};
}

eval::DetectorFrame from_json(const json& j) {
  eval::DetectorFrame d;
  for (const json& o : j.at("obstacles")) d.obstacles.push_back(obstacle_from_json(o));
  d.frame_ms = num(j.at("frame_ms"));
  for (const json& t : j.at("timings"))
    d.timings.push_back({t.at(0).get<std::string>(), num(t.at(1))});
  d.failed = j.at("failed").get<bool>();
  return d;
}

// No chunk holds more frames than this (RunOptions::checkpoint_frames is 20; a larger count
// is not one this program wrote).
constexpr std::size_t kMaxChunkFrames = 100000;

// One chunk file: {"first": N, "frames": [{DETECTOR: {...}}, ...]}; false when unreadable
// (a chunk is written atomically, so a bad one is not ours: it is ignored).
bool read_chunk(const fs::path& file, std::map<std::uint64_t, FrameDetections>& out) {
  try {
    const json j = json::parse(read_file_if_present(file).value_or(""));
    // `first` must be the unsigned frame index in the chunk's own name: get<uint64_t>() of a
    // tampered -5 wrapped to 2^64 - 5, and the indices after it wrapped on to 0 (issue 26).
    const json& first = j.at("first");
    const std::string stem = file.stem().string();  // frames_NNNNNNNNN
    if (!first.is_number_unsigned() || stem.size() != 16 ||
        stem.find_first_not_of("0123456789", 7) != std::string::npos ||
        std::stoull(stem.substr(7)) != first.get<std::uint64_t>() || !j.at("frames").is_array() ||
        j.at("frames").size() > kMaxChunkFrames)
      return false;
    std::uint64_t index = first.get<std::uint64_t>();
    for (const json& f : j.at("frames")) {
      FrameDetections fd;
      for (const auto& [name, d] : f.items()) fd[name] = from_json(d);
      out[index++] = std::move(fd);
    }
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace

std::string detector_frame_json(const eval::DetectorFrame& d) { return to_json(d).dump(); }

eval::DetectorFrame detector_frame_from_json(const std::string& text) {
  return from_json(json::parse(text));
}

RestoredCheckpoint read_checkpoint(const fs::path& run_dir) {
  RestoredCheckpoint r;
  std::error_code ec;
  if (!fs::is_directory(checkpoint_dir(run_dir), ec)) return r;
  std::set<fs::path> files;  // sorted: chunks in frame order
  for (const auto& e : fs::directory_iterator(checkpoint_dir(run_dir), ec)) {
    const std::string n = e.path().filename().string();
    if (n.rfind("frames_", 0) == 0 && e.path().extension() == ".json") files.insert(e.path());
  }
  std::map<std::uint64_t, FrameDetections> by_index;
  for (const fs::path& f : files) read_chunk(f, by_index);
  for (auto& [index, fd] : by_index) {
    if (index != r.frames.size()) break;  // a gap: what follows cannot be used
    r.frames.push_back(std::move(fd));
  }
  return r;
}

void clear_checkpoint(const fs::path& run_dir) {
  std::error_code ec;
  fs::remove_all(checkpoint_dir(run_dir), ec);
}

CheckpointWriter::CheckpointWriter(const fs::path& run_dir, std::size_t chunk_frames)
    : dir_(checkpoint_dir(run_dir)), chunk_frames_(std::max<std::size_t>(1, chunk_frames)) {
  std::error_code ec;
  fs::create_directories(dir_, ec);
  if (ec) throw RuntimeError("cannot create " + dir_.string() + ": " + ec.message());
}

void CheckpointWriter::add(std::uint64_t index, const FrameDetections& frame) {
  if (buffered_.empty()) first_ = index;
  buffered_.push_back(frame);
  if (buffered_.size() >= chunk_frames_) flush();
}

void CheckpointWriter::flush() {
  if (buffered_.empty()) return;
  json frames = json::array();
  for (const FrameDetections& fd : buffered_) {
    json f = json::object();
    for (const auto& [name, d] : fd) f[name] = to_json(d);
    frames.push_back(std::move(f));
  }
  // Chunks start at multiples of chunk_frames_: a partial chunk written on a stop is replaced
  // by the whole one when the run is resumed.
  char name[40];
  std::snprintf(name, sizeof name, "frames_%09" PRIu64 ".json", first_);
  write_file_atomic(dir_ / name, json{{"first", first_}, {"frames", frames}}.dump() + "\n");
  if (buffered_.size() >= chunk_frames_) buffered_.clear();
}

}  // namespace lb
