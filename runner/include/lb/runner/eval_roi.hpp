#pragma once
// Which actors and obstacles of an evaluation frame lie inside the track ROI
// (docs/evaluation.md, "ROI"): shared by the runner and the offline evaluation so that both
// score the same detections alike.
#include <lb/eval/metrics.hpp>
#include <lb/sim/track_roi.hpp>

namespace lb {

// Box and obstacle centres, with the sensor pose at the sweep end; call once the detections
// are in `ef`.
inline void mark_eval_roi(const TrackRoi& roi, const Pose& T_world_sensor, eval::EvalFrame& ef) {
  ef.has_roi = true;
  for (eval::GtObject& g : ef.gt)
    g.in_roi = roi.contains_sensor(T_world_sensor, g.box_sensor.centre);
  for (auto& [name, d] : ef.detections) {
    d.in_roi.clear();
    for (const Obstacle& o : d.obstacles)
      d.in_roi.push_back(roi.contains_sensor(T_world_sensor, o.centre));
  }
}

}  // namespace lb
