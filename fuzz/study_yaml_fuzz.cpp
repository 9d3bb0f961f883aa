// libFuzzer target: the study loader (lidarbench sweep STUDY) on arbitrary text. The label puts
// the study in fuzz/corpus/study_yaml/, so `base: ../scenario_yaml/minimal.yaml` resolves to a
// seed scenario; every point is validated by the scenario loader, as load_study_file does.
#include <lb/sweeps/study.hpp>
#include <string>

#include "fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string label = std::string(LB_SOURCE_DIR) + "/fuzz/corpus/study_yaml/fuzz.yaml";
  const std::string text(reinterpret_cast<const char*>(data), size);
  lb_fuzz::expect_only_lb_errors([&] { lb::load_study_text(text, label); });
  return 0;
}
