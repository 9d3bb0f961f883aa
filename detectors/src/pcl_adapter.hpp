#pragma once
// Internal: the one place in detectors/ where PCL types appear (pcl_adapter.cpp). Callers see
// Eigen and std types only.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace lb::pcl_adapter {

struct RansacPlaneParams {
  double distance_threshold_m = 0.2;  // [m] inlier distance to the plane
  int max_iterations = 100;           // [-] upper bound on RANSAC trials
  double probability = 0.99;          // [-] desired probability of an outlier-free sample
  std::uint64_t seed = 1;             // [-] random seed of the sample draws
};

// A plane n . p + d = 0 with |n| = 1 and n_z >= 0 (normal pointing up).
struct PlaneFit {
  bool ok = false;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset = 0.0;           // d [m]
  std::size_t inlier_count = 0;  // [points]
};

// RANSAC plane fit (pcl::SampleConsensusModelPlane + pcl::RandomSampleConsensus, seeded), the
// model then refined by least squares on its inliers. Needs at least 3 points.
PlaneFit fit_plane_ransac(const std::vector<Eigen::Vector3f>& points,
                          const RansacPlaneParams& params);

}  // namespace lb::pcl_adapter
