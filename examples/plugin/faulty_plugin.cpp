// A test fixture, not an example: a detector plugin that fails on purpose, for
// tests/e2e/robustness_test.cpp (docs/reliability.md, "Determinism, resume, failures, soak").
// It reports one obstacle per frame (the centroid of the returns within 30 m, a 4 x 2 x 1.5 m
// box), and
// - throws std::runtime_error on every frame whose index is a multiple of `throw_every`
//   (0 = never), so that the runner records those frames as failed and goes on;
// - raises SIGSEGV on frame `crash_at_frame` (-1 = never) when the environment variable
//   LB_FAULTY_PLUGIN_CRASH is set to 1, so that a test can kill a run the way a crashing
//   plugin does and then resume it (without the variable) to completion.
#include <csignal>
#include <cstdlib>
#include <lb/detectors/plugin.hpp>
#include <stdexcept>
#include <string>

namespace {

long read_int(const lb::DetectorParams& p, const std::string& key, long def) {
  const auto it = p.find(key);
  if (it == p.end()) return def;
  std::size_t used = 0;
  long v = 0;
  try {
    v = std::stol(it->second, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != it->second.size())
    throw std::invalid_argument(key + ": not an integer ('" + it->second + "')");
  return v;
}

class FaultyDetector : public lb::Detector {
 public:
  explicit FaultyDetector(const lb::DetectorParams& p)
      : throw_every_(read_int(p, "throw_every", 0)), crash_at_(read_int(p, "crash_at_frame", -1)) {
    for (const auto& [key, value] : p)
      if (key != "throw_every" && key != "crash_at_frame")
        throw std::invalid_argument(key + ": unknown parameter");
    if (throw_every_ < 0) throw std::invalid_argument("throw_every: must be >= 0");
  }

  lb::DetectionResult detect(const lb::LidarFrame& frame) override {
    const long index = static_cast<long>(frame.index);
    const char* armed = std::getenv("LB_FAULTY_PLUGIN_CRASH");
    if (index == crash_at_ && armed && std::string(armed) == "1") std::raise(SIGSEGV);
    if (throw_every_ > 0 && index % throw_every_ == 0)
      throw std::runtime_error("faulty plugin: frame " + std::to_string(index));
    lb::Obstacle o;
    o.id = 0;
    double n = 0;
    for (std::uint32_t i = 0; i < frame.points.size(); ++i) {
      const lb::LidarPoint& q = frame.points[i];
      if (q.x * q.x + q.y * q.y > 900.0f) continue;
      o.centre += Eigen::Vector3d(q.x, q.y, q.z);
      o.point_indices.push_back(i);
      ++n;
    }
    lb::DetectionResult r;
    if (n == 0) return r;
    o.centre /= n;
    o.length_m = 4.0;
    o.width_m = 2.0;
    o.height_m = 1.5;
    r.obstacles.push_back(o);
    return r;
  }
  std::string name() const override { return "faulty"; }

 private:
  long throw_every_;
  long crash_at_;
};

}  // namespace

LB_DEFINE_DETECTOR_PLUGIN(FaultyDetector)
