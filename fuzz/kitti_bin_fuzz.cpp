// libFuzzer target: the KITTI velodyne .bin reader (`lidarbench detect X.bin`). Links lb_formats
// only (fuzz/CMakeLists.txt).
#include <lb/formats/cloud_io.hpp>

#include "fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = lb_fuzz::input_file(data, size, ".bin");
  lb_fuzz::expect_only_lb_errors([&] { lb::read_kitti_bin(path); });
  return 0;
}
