// The one translation unit of detectors/ that uses PCL types.
#include "pcl_adapter.hpp"

#include <pcl/console/print.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/ransac.h>
#include <pcl/sample_consensus/sac_model_plane.h>
#include <cmath>
#include <limits>
#include <type_traits>

namespace lb::pcl_adapter {
namespace {

// PCL seeds its sample generator with a constant (or the clock); this exposes the generator
// so every draw comes from the configured seed.
//
// It also counts and selects the inliers over a copy of the subset's coordinates in three
// arrays (issue 20/25: PCL's per-point loop through the index list was half the geometric
// detector's time on the park world's frames). The distance is PCL's float arithmetic in PCL's
// order, so every count and inlier set is PCL's own (tests: PclAdapter.*).
class SeededPlaneModel : public pcl::SampleConsensusModelPlane<pcl::PointXYZ> {
 public:
  SeededPlaneModel(const pcl::PointCloud<pcl::PointXYZ>::ConstPtr& cloud,
                   const pcl::Indices& indices, std::uint64_t seed)
      : pcl::SampleConsensusModelPlane<pcl::PointXYZ>(cloud, indices, false) {
    rng_alg_.seed(static_cast<std::uint32_t>(seed ^ (seed >> 32)));
    x_.reserve(indices.size());
    y_.reserve(indices.size());
    z_.reserve(indices.size());
    for (const int i : indices) {
      x_.push_back((*cloud)[static_cast<std::size_t>(i)].x);
      y_.push_back((*cloud)[static_cast<std::size_t>(i)].y);
      z_.push_back((*cloud)[static_cast<std::size_t>(i)].z);
    }
  }

  std::size_t countWithinDistance(const Eigen::VectorXf& coeffs, double threshold) const override {
    if (!isModelValid(coeffs)) return 0;
    const Within w(coeffs, threshold);
    std::size_t n = 0;
    for (std::size_t i = 0; i < x_.size(); ++i) n += w(x_[i], y_[i], z_[i]) ? 1 : 0;
    return n;
  }

  void selectWithinDistance(const Eigen::VectorXf& coeffs, double threshold,
                            pcl::Indices& inliers) override {
    inliers.clear();
    error_sqr_dists_.clear();
    if (!isModelValid(coeffs)) return;
    const Within w(coeffs, threshold);
    for (std::size_t i = 0; i < x_.size(); ++i)
      if (w(x_[i], y_[i], z_[i])) {
        inliers.push_back((*indices_)[i]);
        error_sqr_dists_.push_back(std::abs(w.distance(x_[i], y_[i], z_[i])));
      }
  }

 private:
  // |n . (x, y, z, 1)| < threshold as PCL evaluates it: Eigen's 4-float SSE dot, summed
  // (a x + c z) + (b y + d), compared as a double. `below` is the largest float less than the
  // threshold, so the float test |dist| <= below is that comparison exactly.
  struct Within {
    float a, b, c, d, below;
    Within(const Eigen::VectorXf& k, double threshold)
        : a(k[0]), b(k[1]), c(k[2]), d(k[3]), below(static_cast<float>(threshold)) {
      while (static_cast<double>(below) >= threshold)
        below = std::nextafter(below, -std::numeric_limits<float>::infinity());
    }
    float distance(float x, float y, float z) const { return (a * x + c * z) + (b * y + d); }
    bool operator()(float x, float y, float z) const {
      return std::abs(distance(x, y, z)) <= below;
    }
  };

  std::vector<float> x_, y_, z_;  // the subset's coordinates, in the subset's order
};

}  // namespace

static_assert(std::is_same_v<pcl::Indices, std::vector<int>>, "PlaneFitter's subsets");

struct PlaneFitter::Cloud {
  pcl::PointCloud<pcl::PointXYZ>::Ptr points{new pcl::PointCloud<pcl::PointXYZ>};
};

PlaneFitter::PlaneFitter() : cloud_(std::make_unique<Cloud>()) {}
PlaneFitter::~PlaneFitter() = default;
PlaneFitter::PlaneFitter(PlaneFitter&&) noexcept = default;
PlaneFitter& PlaneFitter::operator=(PlaneFitter&&) noexcept = default;

void PlaneFitter::set_points(const std::vector<Eigen::Vector3f>& points) {
  auto& cloud = *cloud_->points;
  cloud.resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    cloud[i].x = points[i].x();
    cloud[i].y = points[i].y();
    cloud[i].z = points[i].z();
  }
}

PlaneFit PlaneFitter::fit(const std::vector<int>& subset, const RansacPlaneParams& params) const {
  PlaneFit fit;
  if (subset.size() < 3) return fit;
  // PCL prints "[pcl::RandomSampleConsensus::computeModel] No samples could be selected!" (and
  // more) for every degenerate segment: 1,000 lines for one bad frame. A failed fit is handled.
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  auto model = std::make_shared<SeededPlaneModel>(cloud_->points, subset, params.seed);
  pcl::RandomSampleConsensus<pcl::PointXYZ> ransac(model, params.distance_threshold_m);
  ransac.setMaxIterations(params.max_iterations);
  ransac.setProbability(params.probability);
  if (!ransac.computeModel()) return fit;
  pcl::Indices inliers;
  ransac.getInliers(inliers);
  if (inliers.size() < 3) return fit;
  Eigen::VectorXf coeffs;
  ransac.getModelCoefficients(coeffs);
  Eigen::VectorXf refined = coeffs;
  model->optimizeModelCoefficients(inliers, coeffs, refined);
  Eigen::Vector3d n(refined[0], refined[1], refined[2]);
  const double norm = n.norm();
  if (!(norm > 0.0)) return fit;
  double d = refined[3] / norm;
  n /= norm;
  if (n.z() < 0.0) {
    n = -n;
    d = -d;
  }
  fit.ok = true;
  fit.normal = n;
  fit.offset = d;
  fit.inlier_count = inliers.size();
  return fit;
}

}  // namespace lb::pcl_adapter
