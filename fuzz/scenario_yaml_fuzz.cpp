// libFuzzer target: the scenario loader (lidarbench run FILE) on arbitrary bytes.
#include <lb/scenarios/scenario_yaml.hpp>

#include "fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = lb_fuzz::input_file(data, size, ".yaml");
  lb_fuzz::expect_only_lb_errors([&] { lb::load_scenario_file(path.string()); });
  return 0;
}
