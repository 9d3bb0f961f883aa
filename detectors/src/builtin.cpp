#include <lb/detectors/detector.hpp>

namespace lb {

// Add one line per built-in detector as it lands (each declared in its own header).
void register_builtin_detectors(DetectorRegistry& /*registry*/) {}

}  // namespace lb
