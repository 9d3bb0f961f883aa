#pragma once
// The interface every detector implements, and the name -> factory registry (explicit
// registration: register_builtin_detectors() adds the built-in ones).
#include <functional>
#include <lb/core/types.hpp>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace lb {

class Detector {
 public:
  virtual ~Detector() = default;
  // Detects obstacles in one frame (points in the sensor frame, plus the mounting).
  // Stateful detectors (trackers) carry state from frame to frame; reset() clears it.
  virtual DetectionResult detect(const LidarFrame& frame) = 0;
  virtual void reset() {}
  virtual std::string name() const = 0;
  // True when detect() depends on earlier frames (a tracker), so that a resumed run replays
  // the checkpointed frames through it and its obstacle ids are track ids. The default is the
  // safe answer for a detector that does not say.
  virtual bool carries_state() const { return true; }
};

// Detector parameters arrive as a flat string map (key -> YAML scalar text) so the registry
// stays independent of any file format; each factory validates its own keys and throws
// std::invalid_argument("key: why") for a bad one.
using DetectorParams = std::map<std::string, std::string>;
using DetectorFactory = std::function<std::unique_ptr<Detector>(const DetectorParams&)>;
// Throws what the factory would for the same params, without building the detector (a
// network's model file is not loaded).
using DetectorValidator = std::function<void(const DetectorParams&)>;

class DetectorRegistry {
 public:
  void add(const std::string& name, DetectorFactory factory, DetectorValidator validate = {});
  bool has(const std::string& name) const;
  std::unique_ptr<Detector> create(const std::string& name, const DetectorParams& params) const;
  // The checks before a run: the entry's validator; a detector added without one is built and
  // dropped.
  void validate(const std::string& name, const DetectorParams& params) const;
  std::vector<std::string> names() const;

 private:
  struct Entry {
    DetectorFactory create;
    DetectorValidator validate;
  };
  const Entry& entry(const std::string& name) const;  // std::invalid_argument when unknown
  std::map<std::string, Entry> entries_;
};

// For the evaluation's warm-up (docs/evaluation.md): the sweeps a built-in detector needs
// before it reports a target seen from the first sweep: geometric / geometric_lshape with
// tracking on: track_confirm_hits (1 with output_unconfirmed); 0 for any other detector and
// without tracking. The parameters must be valid (the registry has accepted them).
int confirmation_sweeps(const std::string& name, const DetectorParams& params);

// The registry with every built-in detector registered.
DetectorRegistry& detector_registry();

}  // namespace lb
