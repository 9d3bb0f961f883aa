// libFuzzer target: the LiDAR model loader (sensors/models/NAME.yaml, `--sensor FILE`).
#include <lb/scenarios/lidar_yaml.hpp>

#include "fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = lb_fuzz::input_file(data, size, ".yaml");
  lb_fuzz::expect_only_lb_errors([&] { lb::load_lidar_spec(path.string()); });
  return 0;
}
