// libFuzzer target: the offline-eval detections reader (lidarbench eval), the same text as a
// KITTI-layout file and as detections.csv.
#include <lb/offline_eval/offline_eval.hpp>
#include <string>

#include "fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  for (const auto format : {lb::DetectionsFormat::kKitti, lb::DetectionsFormat::kCsv})
    lb_fuzz::expect_only_lb_errors(
        [&] { lb::read_detections_text(text, "fuzz_detections", format); });
  return 0;
}
