// libFuzzer target: the track description loader (sim/tracks/*.yaml) and the Track built from
// an accepted file.
#include <lb/scenarios/track_yaml.hpp>

#include "fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = lb_fuzz::input_file(data, size, ".yaml");
  lb_fuzz::expect_only_lb_errors([&] { lb::Track track(lb::load_track_file(path.string())); });
  return 0;
}
