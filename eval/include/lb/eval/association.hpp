#pragma once
// One-to-one association of detections with ground-truth boxes in the bird's-eye view, and the
// rotated-rectangle BEV IoU used by the precision/recall metrics (docs/evaluation.md).
#include <Eigen/Core>
#include <cstddef>
#include <lb/core/types.hpp>
#include <string>
#include <vector>

namespace lb::eval {

struct Match {
  int det = -1;           // index into the detections
  int gt = -1;            // index into the ground truth
  double distance_m = 0;  // BEV centre distance [m]
  double iou = 0;         // BEV IoU (only computed by associate_by_confidence with kBevIou)
};

struct Association {
  std::vector<Match> matches;
  std::vector<int> unmatched_det;  // ascending
  std::vector<int> unmatched_gt;   // ascending
};

// Greedy nearest-centre association: repeatedly takes the closest remaining (det, gt) pair whose
// BEV centre distance is <= gate_m. Ties are broken by (det, gt) index, so it is deterministic.
Association associate_nearest(const std::vector<Eigen::Vector2d>& det_xy,
                              const std::vector<Eigen::Vector2d>& gt_xy, double gate_m);

// How a detection counts as a true positive in the precision/recall metrics.
struct MatchCriterion {
  enum class Kind { kCentreDistance, kBevIou };
  Kind kind = Kind::kCentreDistance;
  double threshold = 1.0;    // [m] for kCentreDistance (<=), IoU for kBevIou (>=)
  std::string name() const;  // e.g. "centre_1m", "bev_iou_0.5"
};

// Detections in descending confidence (ties: lower index first) each take the best unmatched
// ground truth that meets the criterion (nearest centre, or highest IoU) - the usual rule for
// average precision (Everingham et al., PASCAL VOC).
Association associate_by_confidence(const std::vector<Box3>& det, const std::vector<double>& conf,
                                    const std::vector<Box3>& gt, const MatchCriterion& c);

// The footprint rectangle of a box, counter-clockwise, in its parent frame's x-y plane.
std::vector<Eigen::Vector2d> bev_corners(const Box3& b);

// Area of a simple polygon (shoelace formula), positive when counter-clockwise [m^2].
double polygon_area(const std::vector<Eigen::Vector2d>& poly);

// Intersection of two convex polygons, both counter-clockwise (Sutherland-Hodgman clipping).
std::vector<Eigen::Vector2d> clip_convex(const std::vector<Eigen::Vector2d>& subject,
                                         const std::vector<Eigen::Vector2d>& clip);

// Intersection over union of two boxes' footprints (rotated rectangles); 0 for empty boxes.
double bev_iou(const Box3& a, const Box3& b);

// An obstacle as a box; yaw 0 (sensor axes) when the detector gives none.
Box3 obstacle_box(const Obstacle& o);

}  // namespace lb::eval
