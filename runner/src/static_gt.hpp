#pragma once
// The static-world ground truth of a run (docs/evaluation.md, "Static objects"): gt_static.csv
// lists every static object's box once (world frame), gt_static_frames.csv per frame the ones
// with returns, and the evaluation gets those as StaticGt (sensor frame).
#include <filesystem>
#include <lb/core/atomic_file.hpp>
#include <lb/eval/metrics.hpp>
#include <lb/sim/world.hpp>
#include <memory>
#include <vector>

namespace lb {

class StaticGtWriter {
 public:
  // `write_files`: outputs.gt (else only the evaluation's list). `objects` must outlive it.
  StaticGtWriter(const std::vector<StaticObject>& objects, const std::filesystem::path& dir,
                 bool write_files);
  // The objects with at least one return in `frame`, ascending id; appends their rows.
  std::vector<eval::StaticGt> visible(const LidarFrame& frame);
  void commit();

 private:
  const std::vector<StaticObject>& objects_;
  std::unique_ptr<AtomicOfstream> boxes_, frames_;
};

}  // namespace lb
