// Frame time of the geometric detectors per stage on analytic VLP-16 frames of a van scene and
// on ray-cast VLP-16 frames of the generated Monza world along the paper's route (the default
// run's clutter: park, fences, buildings; issue 25), side by side with a PCL baseline in the style
// of Autoware's euclidean_cluster (voxel grid, RANSAC ground plane,
// pcl::EuclideanClusterExtraction) tuned to find the same vans.
//
// Run on one core: taskset -c 0 build/bin/geometric_bench
//
// Instruction counts, repeatable on a loaded machine: the *Fixed benchmarks run exactly the ten
// frames once (BM_GeometricWorldFixed: the ten world frames), e.g.
//   valgrind --tool=callgrind --toggle-collect='lb::GeometricDetector::detect*'
//     build/bin/geometric_bench --benchmark_filter=BM_GeometricFixed (docs/performance.md).
#include <benchmark/benchmark.h>

#include <pcl/ModelCoefficients.h>
#include <pcl/filters/extract_indices.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/sac_segmentation.h>
#include <chrono>
#include <lb/detectors/geometric.hpp>
#include <map>

#include <lb/core/pose.hpp>
#include <lb/scenarios/track_yaml.hpp>
#include <lb/sensors/lidar_scanner.hpp>
#include <lb/sim/world.hpp>

#include <lb/testing/synthetic_scene.hpp>

namespace {

// Ten frames of traffic: the van overtaking on the left, one ahead, one oncoming diagonal.
const std::vector<lb::LidarFrame>& frames() {
  static const std::vector<lb::LidarFrame> f = [] {
    std::vector<lb::LidarFrame> out;
    for (int k = 0; k < 10; ++k) {
      lb::test::SyntheticScene s;
      s.boxes.push_back(lb::test::van(-8.0 + 1.0 * k, 3.5, 0.0, 1));
      s.boxes.push_back(lb::test::van(20.0, 0.0, 0.0, 2));
      s.boxes.push_back(lb::test::van(30.0 - 2.0 * k, -8.0, 0.4, 3));
      out.push_back(lb::test::cast_vlp16(s, static_cast<std::uint64_t>(k), 0.1 * (k + 1)));
    }
    return out;
  }();
  return f;
}

// Ten VLP-16 revolutions (the default scenario's sensor: 10 Hz, 1.8 m up, strongest return) of
// the generated Monza world with every default family, at s = 3,000 to 5,700 m (the paper's
// route, Serraglio to Parabolica), the van 12 m ahead one lane to the right and a car 15 m
// behind: the frames the default run's detectors see, in the world they see them.
const std::vector<lb::LidarFrame>& world_frames() {
  static const std::vector<lb::LidarFrame> f = [] {
    auto device = std::make_shared<lb::RayDevice>();
    const lb::Track track = lb::load_track("monza");
    lb::RayScene scene(device, lb::build_world_mesh(track), {});
    lb::TriangleMesh van, car;
    van.add_box({-2.5f, -1.0f, 0.0f}, {2.5f, 1.0f, 2.5f}, lb::Material::kVehicleBody);
    car.add_box({-2.2f, -0.9f, 0.0f}, {2.2f, 0.9f, 1.5f}, lb::Material::kVehicleBody);
    scene.add_actor(1, van);
    scene.add_actor(2, car);
    const lb::LidarScanner scanner(lb::LidarConfig{});
    std::vector<lb::LidarFrame> out;
    for (int k = 0; k < 10; ++k) {
      const double s = 3000.0 + 300.0 * k;
      const auto pose_at = [&](double s_m, double lateral_m, double z_m) {
        const Eigen::Vector2d p = track.point(s_m, lateral_m);
        return lb::planar_pose(p.x(), p.y(), z_m, track.at(s_m).heading_rad);
      };
      scene.set_actor_pose(1, pose_at(s + 12.0, -3.5, 0.0));
      scene.set_actor_pose(2, pose_at(s - 15.0, 0.0, 0.0));
      scene.commit();
      const lb::Pose T_world_sensor = pose_at(s, 0.0, 1.8);
      out.push_back(scanner.scan(scene, T_world_sensor, T_world_sensor, 0.1 * k, k));
    }
    return out;
  }();
  return f;
}

// On the world frames each frame is another place, so no track is confirmed: the tentative
// ones are output (the same work per frame) so that `obstacles` counts what was found.
void run_geometric(benchmark::State& state, bool lshape, bool world = false) {
  lb::DetectorParams params;
  if (world) params["output_unconfirmed"] = "true";
  auto det =
      lshape ? lb::make_geometric_lshape_detector(params) : lb::make_geometric_detector(params);
  const std::vector<lb::LidarFrame>& fs = world ? world_frames() : frames();
  std::map<std::string, double> stage_ms;
  std::size_t n = 0, obstacles = 0, points = 0;
  for (auto _ : state) {
    const auto& f = fs[n % fs.size()];
    points += f.points.size();
    const auto r = det->detect(f);
    for (const auto& t : r.timings) stage_ms[t.stage] += t.ms;
    obstacles += r.obstacles.size();
    ++n;
    benchmark::DoNotOptimize(r);
  }
  for (const auto& [stage, ms] : stage_ms) state.counters[stage + "_ms"] = ms / n;
  state.counters["obstacles"] = static_cast<double>(obstacles) / n;
  state.counters["points"] = static_cast<double>(points) / n;
  state.counters["frame_hz"] =
      benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsRate);
}

void BM_Geometric(benchmark::State& state) { run_geometric(state, false); }
void BM_GeometricLShape(benchmark::State& state) { run_geometric(state, true); }
void BM_GeometricWorld(benchmark::State& state) { run_geometric(state, false, true); }
void BM_GeometricLShapeWorld(benchmark::State& state) { run_geometric(state, true, true); }

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

Cloud::Ptr to_cloud(const lb::LidarFrame& f) {
  Cloud::Ptr c(new Cloud);
  for (const auto& p : f.points)
    if (std::abs(p.x) < 50 && std::abs(p.y) < 50) c->push_back({p.x, p.y, p.z});
  return c;
}

// Autoware-style baseline: 0.1 m voxels, one RANSAC ground plane (0.2 m), Euclidean clusters
// with 1.1 m tolerance (the VLP-16 ring spacing at 30 m is 1.05 m; less splits a van into
// rings) and at least 5 points; returns the number of clusters.
std::size_t pcl_baseline(const Cloud::Ptr& in) {
  Cloud::Ptr voxels(new Cloud), objects(new Cloud);
  pcl::VoxelGrid<pcl::PointXYZ> vg;
  vg.setInputCloud(in);
  vg.setLeafSize(0.1f, 0.1f, 0.1f);
  vg.filter(*voxels);
  pcl::SACSegmentation<pcl::PointXYZ> seg;
  seg.setModelType(pcl::SACMODEL_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setDistanceThreshold(0.2);
  seg.setMaxIterations(100);
  seg.setInputCloud(voxels);
  pcl::PointIndices::Ptr ground(new pcl::PointIndices);
  pcl::ModelCoefficients coeffs;
  seg.segment(*ground, coeffs);
  pcl::ExtractIndices<pcl::PointXYZ> extract;
  extract.setInputCloud(voxels);
  extract.setIndices(ground);
  extract.setNegative(true);
  extract.filter(*objects);
  pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
  tree->setInputCloud(objects);
  std::vector<pcl::PointIndices> clusters;
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
  ec.setClusterTolerance(1.1);
  ec.setMinClusterSize(5);
  ec.setSearchMethod(tree);
  ec.setInputCloud(objects);
  ec.extract(clusters);
  return clusters.size();
}

void BM_PclBaseline(benchmark::State& state) {
  std::size_t n = 0, clusters = 0;
  for (auto _ : state) {
    // The conversion is part of the baseline's frame time, as in a ROS node.
    clusters += pcl_baseline(to_cloud(frames()[n % frames().size()]));
    ++n;
  }
  state.counters["clusters"] = static_cast<double>(clusters) / n;
  state.counters["frame_hz"] =
      benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsRate);
}

// Both on the same frames in the same process: the ratio of frame rates.
void BM_SideBySideRatio(benchmark::State& state) {
  using Clock = std::chrono::steady_clock;
  auto det = lb::make_geometric_detector({});
  double geo_s = 0.0, pcl_s = 0.0;
  std::size_t n = 0;
  for (auto _ : state) {
    const auto& f = frames()[n % frames().size()];
    const auto t0 = Clock::now();
    benchmark::DoNotOptimize(det->detect(f));
    const auto t1 = Clock::now();
    benchmark::DoNotOptimize(pcl_baseline(to_cloud(f)));
    const auto t2 = Clock::now();
    geo_s += std::chrono::duration<double>(t1 - t0).count();
    pcl_s += std::chrono::duration<double>(t2 - t1).count();
    ++n;
  }
  state.counters["geometric_hz"] = n / geo_s;
  state.counters["pcl_hz"] = n / pcl_s;
  state.counters["speedup_vs_pcl"] = pcl_s / geo_s;
}

}  // namespace

BENCHMARK(BM_Geometric)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GeometricLShape)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GeometricWorld)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GeometricLShapeWorld)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PclBaseline)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SideBySideRatio)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Geometric)->Name("BM_GeometricFixed")->Iterations(10);
BENCHMARK(BM_PclBaseline)->Name("BM_PclBaselineFixed")->Iterations(10);
BENCHMARK(BM_GeometricWorld)->Name("BM_GeometricWorldFixed")->Iterations(10);
BENCHMARK_MAIN();
