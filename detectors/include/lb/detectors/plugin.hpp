#pragma once
// Detector plugins: a detector built outside lidarbench as a shared library and named in a
// scenario (`detectors: [{plugin: path/to/libmydet.so, name: mine, params: {...}}]`).
//
// A plugin is a shared library that includes this header and exports, with C linkage:
//
//   extern "C" int lb_plugin_abi_version();   // must return LB_PLUGIN_ABI_VERSION
//   extern "C" lb::Detector* lb_create_detector(const lb::DetectorParams* params);
//   extern "C" void lb_destroy_detector(lb::Detector* detector);
//
// The LB_DEFINE_DETECTOR_PLUGIN(Class) macro below writes all three for a class with a
// constructor taking `const lb::DetectorParams&`.
//
// Rules (the interface passes C++ objects, so the C linkage only fixes the symbol names):
// - Build the plugin with the same compiler, standard library and lidarbench headers as the
//   binary that loads it (`lb::Detector`, `lb::LidarFrame` and `std::map` cross the boundary).
//   LB_PLUGIN_ABI_VERSION changes whenever detector.hpp or the types it uses change layout;
//   the loader refuses a plugin built against another version.
// - lb_create_detector validates its own parameters; it may throw std::invalid_argument
//   ("key: why") for a bad one, or return nullptr; both become an error naming the plugin.
// - The detector is destroyed by the plugin's own lb_destroy_detector (it was allocated by
//   the plugin's allocator); the loader keeps the library loaded while the detector lives.
// - Plugins need only headers (lb/core/types.hpp, lb/detectors/detector.hpp, this one) and
//   must not link lidarbench's static libraries (they would be duplicated).
#include <lb/detectors/detector.hpp>
#include <memory>
#include <string>

// Bump on any layout change of Detector, DetectorParams, LidarFrame, DetectionResult, Obstacle.
#define LB_PLUGIN_ABI_VERSION 3  // 2: LidarPoint::object_id; 3: Detector::carries_state

#define LB_PLUGIN_EXPORT extern "C" __attribute__((visibility("default")))

namespace lb {

// Loads the plugin at `path` and creates one detector with `params`; the returned detector
// reports `name` from name() and holds the library open until it is destroyed. Throws
// RuntimeError naming the path for a missing file, a library that cannot be loaded, one
// without the three symbols, an ABI version other than LB_PLUGIN_ABI_VERSION, or a factory
// that throws or returns nullptr.
std::unique_ptr<Detector> load_detector_plugin(const std::string& path, const std::string& name,
                                               const DetectorParams& params);

// Opens the plugin, checks the symbols and the ABI version, and closes it again (for
// validating a scenario before running it). Throws like load_detector_plugin.
void check_detector_plugin(const std::string& path);

}  // namespace lb

// Defines the three entry points for a Detector subclass `Class` constructible from
// `const lb::DetectorParams&`.
#define LB_DEFINE_DETECTOR_PLUGIN(Class)                                                \
  LB_PLUGIN_EXPORT int lb_plugin_abi_version() { return LB_PLUGIN_ABI_VERSION; }        \
  LB_PLUGIN_EXPORT lb::Detector* lb_create_detector(const lb::DetectorParams* params) { \
    return new Class(params ? *params : lb::DetectorParams{});                          \
  }                                                                                     \
  LB_PLUGIN_EXPORT void lb_destroy_detector(lb::Detector* detector) { delete detector; }
