// detectors/src/pcl_adapter: the RANSAC plane fit against PCL's own inlier loops. The adapter
// counts and selects inliers over its own copy of the subset (issue 25's speed); this runs the
// same seeded RANSAC through PCL's unmodified SampleConsensusModelPlane and requires the same
// plane bit for bit and the same inlier count, over random segments with outliers and
// thresholds a float cannot hold.
#include <gtest/gtest.h>

#include <pcl/console/print.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/ransac.h>
#include <pcl/sample_consensus/sac_model_plane.h>
#include <random>

#include "../detectors/src/pcl_adapter.hpp"

namespace lb {
namespace {

// PCL's plane model with the adapter's seeding and nothing else changed.
class ReferenceModel : public pcl::SampleConsensusModelPlane<pcl::PointXYZ> {
 public:
  ReferenceModel(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud, const pcl::Indices& idx,
                 std::uint64_t seed)
      : pcl::SampleConsensusModelPlane<pcl::PointXYZ>(cloud, idx, false) {
    rng_alg_.seed(static_cast<std::uint32_t>(seed ^ (seed >> 32)));
  }
};

// The adapter's fit (pcl_adapter.cpp, PlaneFitter::fit) on PCL's loops.
pcl_adapter::PlaneFit reference_fit(const std::vector<Eigen::Vector3f>& pts,
                                    const std::vector<int>& subset,
                                    const pcl_adapter::RansacPlaneParams& p) {
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  for (const auto& q : pts) cloud->push_back({q.x(), q.y(), q.z()});
  auto model = std::make_shared<ReferenceModel>(cloud, subset, p.seed);
  pcl::RandomSampleConsensus<pcl::PointXYZ> ransac(model, p.distance_threshold_m);
  ransac.setMaxIterations(p.max_iterations);
  ransac.setProbability(p.probability);
  pcl_adapter::PlaneFit fit;
  if (!ransac.computeModel()) return fit;
  pcl::Indices inliers;
  ransac.getInliers(inliers);
  if (inliers.size() < 3) return fit;
  Eigen::VectorXf coeffs, refined;
  ransac.getModelCoefficients(coeffs);
  refined = coeffs;
  model->optimizeModelCoefficients(inliers, coeffs, refined);
  Eigen::Vector3d n(refined[0], refined[1], refined[2]);
  const double norm = n.norm();
  double d = refined[3] / norm;
  n /= norm;
  if (n.z() < 0.0) n = -n, d = -d;
  fit.ok = true;
  fit.normal = n;
  fit.offset = d;
  fit.inlier_count = inliers.size();
  return fit;
}

TEST(PclAdapter, PlaneFitMatchesPclsOwnInlierLoops) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<float> u(-20.0f, 20.0f), noise(-0.15f, 0.15f), h(0.0f, 3.0f);
  pcl_adapter::PlaneFitter fitter;
  int compared = 0;
  for (int trial = 0; trial < 60; ++trial) {
    // A tilted ground with noise, a fifth of the points above it (vehicles, vegetation).
    const float gx = 0.02f * (trial % 7), gy = -0.01f * (trial % 5), g0 = -1.8f;
    std::vector<Eigen::Vector3f> pts;
    const int n = 40 + 97 * trial;
    for (int i = 0; i < n; ++i) {
      const float x = u(rng), y = u(rng);
      const float z = g0 + gx * x + gy * y + (i % 5 == 0 ? h(rng) : noise(rng));
      pts.emplace_back(x, y, z);
    }
    std::vector<int> subset;
    for (int i = n - 1; i >= 0; i -= 1 + trial % 3) subset.push_back(i);  // any order
    fitter.set_points(pts);
    pcl_adapter::RansacPlaneParams p;
    p.distance_threshold_m = trial % 2 ? 0.2 : 0.1 + 1e-9 * trial;  // 0.2 is no float either
    p.seed = 1000003ULL * trial;
    const pcl_adapter::PlaneFit a = fitter.fit(subset, p), b = reference_fit(pts, subset, p);
    ASSERT_EQ(a.ok, b.ok) << trial;
    if (!a.ok) continue;
    EXPECT_EQ(a.inlier_count, b.inlier_count) << trial;
    EXPECT_EQ(a.normal, b.normal) << trial;
    EXPECT_EQ(a.offset, b.offset) << trial;
    ++compared;
  }
  EXPECT_EQ(compared, 60);
}

TEST(PclAdapter, TooFewPointsIsNoFit) {
  pcl_adapter::PlaneFitter fitter;
  fitter.set_points({{0, 0, 0}, {1, 0, 0}});
  EXPECT_FALSE(fitter.fit({0, 1}, {}).ok);
  fitter.set_points({});
  EXPECT_FALSE(fitter.fit({}, {}).ok);
}

}  // namespace
}  // namespace lb
