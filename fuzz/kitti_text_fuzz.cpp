// libFuzzer target: KITTI label_2 and calib text files (the same bytes through both readers),
// and the ground truth built from an accepted pair.
#include <lb/replay/replay.hpp>

#include "fuzz_util.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = lb_fuzz::input_file(data, size, ".txt");
  std::vector<lb::KittiObject> labels;
  lb::KittiCalib calib;
  lb_fuzz::expect_only_lb_errors([&] { labels = lb::read_kitti_labels(path); });
  lb_fuzz::expect_only_lb_errors([&] { calib = lb::read_kitti_calib(path); });
  lb::LidarFrame frame;
  frame.points.resize(4);
  frame.points[1].x = 10.0f;
  (void)lb::replay_ground_truth(labels, calib, frame);
  return 0;
}
