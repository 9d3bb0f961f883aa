// libFuzzer target: the CDR decoders of Autoware's object messages, as `lidarbench eval` and the
// offline evaluation call them on a bag's /perception/... topics (docs/ros2.md): the same bytes
// through DetectedObjects and tier4's DetectedObjectsWithFeature. The decoders reject bad
// bytes with std::invalid_argument (the callers turn it into the one-line error).
#include <lb/sensors/ros2_objects.hpp>
#include <stdexcept>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string cdr(reinterpret_cast<const char*>(data), size);
  try {
    lb::ros2::decode_detected_objects(cdr);
  } catch (const std::invalid_argument&) {
  }
  try {
    lb::ros2::decode_detected_objects_with_feature(cdr);
  } catch (const std::invalid_argument&) {
  }
  return 0;
}
