// libFuzzer target: the pcap reader and VLP-16 decoder with the VLP-16 laser table, as
// `lidarbench pcap to-pcd` and `lidarbench detect X.pcap` (read_replay_input) call it; also with
// partial revolutions kept. Links lb_sensors only (fuzz/CMakeLists.txt).
#include <lb/sensors/vlp16_pcap.hpp>

#include "fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = lb_fuzz::input_file(data, size, ".pcap");
  lb::Vlp16ReadOptions options;
  options.include_partial = size % 2 == 1;  // both decoder paths, from the same corpus
  lb_fuzz::expect_only_lb_errors([&] { lb::read_vlp16_pcap(path, options, lb::vlp16_spec()); });
  return 0;
}
