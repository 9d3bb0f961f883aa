// libFuzzer target: the MCAP reader and the PointCloud2 CDR decoder, as `lidarbench detect X.mcap`
// (read_replay_input -> read_mcap_clouds) calls them: every record decoded, every CRC checked,
// the bag's only PointCloud2 topic turned into frames.
#include <lb/replay/replay.hpp>

#include "fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = lb_fuzz::input_file(data, size, ".mcap");
  lb_fuzz::expect_only_lb_errors([&] {
    lb::read_replay_input({path, lb::CloudFormat::kMcap, ""}, {});
  });
  return 0;
}
