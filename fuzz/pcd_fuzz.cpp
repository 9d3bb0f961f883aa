// libFuzzer target: a .pcd as `lidarbench detect` reads it: the header check of
// discover_inputs(), then PCL's reader and the conversion to a LidarFrame, rings from elevation.
#include <lb/formats/cloud_io.hpp>
#include <lb/replay/replay.hpp>
#include <lb/sensors/vlp16_pcap.hpp>

#include "fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = lb_fuzz::input_file(data, size, ".pcd");
  lb::ReplaySensor sensor;
  sensor.spec = lb::vlp16_spec();
  lb_fuzz::expect_only_lb_errors([&] {
    lb::check_pcd_header(path);
    lb::read_replay_input({path, lb::CloudFormat::kPcd}, sensor);
  });
  return 0;
}
