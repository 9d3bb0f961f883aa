// The LiDAR emulator's speed: one 10 Hz VLP-16 revolution on the generated Monza world
// (lb::build_world_mesh) with box vans around, 16-wide packets against single rays, with and
// without sensor motion during the sweep. Counter rays_per_s: rays cast per second, one core.
// The project's path (split scene, packets of one laser over 16 firings) keeps the names that
// bench/src/bench_report.cpp parses; the `baseline_*` cases are the former path (one
// top-level scene with the world instanced, one packet per firing) and single steps between,
// measured in the same run so their ratios hold on a loaded machine (docs/performance.md).
#include <benchmark/benchmark.h>

#include <lb/core/pose.hpp>
#include <lb/scenarios/track_yaml.hpp>
#include <lb/sensors/lidar_scanner.hpp>
#include <lb/sim/world.hpp>
#include <memory>

namespace {

struct Fixture {
  std::shared_ptr<lb::RayDevice> device = std::make_shared<lb::RayDevice>();
  lb::Track track = lb::load_track("monza");
  std::unique_ptr<lb::RayScene> scene;
  lb::Pose T_start, T_end;

  explicit Fixture(lb::RaySceneOptions options = {}) {
    scene = std::make_unique<lb::RayScene>(device, lb::build_world_mesh(track), options);
    lb::TriangleMesh van;
    van.add_box({-2.5f, -1.0f, 0.0f}, {2.5f, 1.0f, 2.5f}, lb::Material::kVehicleBody);
    const double s0 = 300.0;  // on the main straight
    for (std::uint32_t i = 1; i <= 8; ++i) {
      const lb::TrackSample a = track.at(s0 + 12.0 * i);
      const Eigen::Vector2d p = track.point(a.s_m, i % 2 ? 2.0 : -2.0);
      scene->add_actor(i, van);
      const lb::Pose T0 = lb::planar_pose(p.x(), p.y(), 0.0, a.heading_rad);
      lb::Pose T1 = T0;
      T1.translation() += 2.5 * T0.linear().col(0);  // 25 m/s over the sweep
      scene->set_actor_motion(i, T0, T1);
    }
    scene->commit();
    const lb::TrackSample e = track.at(s0);
    T_start = lb::planar_pose(e.position.x(), e.position.y(), 1.8, e.heading_rad);
    T_end = lb::planar_pose(e.position.x(), e.position.y(), 1.8, e.heading_rad + 0.02);
    T_end.translation() += 5.0 * T_start.linear().col(0);  // 50 m/s
  }
};

// FNV-1a over the points' fields (not their padding bytes).
std::uint32_t points_fnv32(const std::vector<lb::LidarPoint>& points) {
  std::uint32_t h = 2166136261u;
  const auto add = [&h](const void* p, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i)
      h = (h ^ static_cast<const unsigned char*>(p)[i]) * 16777619u;
  };
  for (const lb::LidarPoint& p : points) {
    add(&p.x, sizeof p.x), add(&p.y, sizeof p.y), add(&p.z, sizeof p.z);
    add(&p.intensity, sizeof p.intensity), add(&p.time_s, sizeof p.time_s);
    add(&p.ring, sizeof p.ring), add(&p.return_index, sizeof p.return_index);
    add(&p.material, sizeof p.material), add(&p.actor_id, sizeof p.actor_id);
    add(&p.object_id, sizeof p.object_id);
  }
  return h;
}

enum class Variant { kDefault, kCombined, kNotRobust };

Fixture& fixture(Variant v) {
  static Fixture split;
  if (v == Variant::kDefault) return split;
  static Fixture combined([] {
    lb::RaySceneOptions o;
    o.layout = lb::SceneLayout::kCombined;
    return o;
  }());
  if (v == Variant::kCombined) return combined;
  static Fixture not_robust([] {
    lb::RaySceneOptions o;
    o.robust = false;
    return o;
  }());
  return not_robust;
}

void run_revolutions(benchmark::State& state, const Fixture& fx, const lb::LidarConfig& cfg,
                     bool moving) {
  const lb::LidarScanner scanner(cfg);
  const lb::FiringGrid grid = lb::firing_grid(cfg, 0.0);
  const double rays = double(grid.end - grid.first) * cfg.spec.laser_count();
  std::uint64_t frame = 0;
  std::size_t points = 0;
  std::uint32_t fnv = 0;
  for (auto _ : state) {
    const lb::LidarFrame f =
        scanner.scan(*fx.scene, fx.T_start, moving ? fx.T_end : fx.T_start, 0.0, frame);
    points = f.points.size();
    if (frame++ == 0) fnv = points_fnv32(f.points);
    benchmark::DoNotOptimize(f.points.data());
  }
  // Frame 0's points, hashed: two builds or variants that agree here made the same points
  // (read it exactly from --benchmark_format=json).
  state.counters["points_fnv32"] = double(fnv);
  state.counters["rays_per_s"] =
      benchmark::Counter(rays * double(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["points"] = double(points);
}

void BM_Vlp16Revolution(benchmark::State& state, lb::RayPath path, bool moving) {
  lb::LidarConfig cfg;
  cfg.ray_path = path;
  run_revolutions(state, fixture(Variant::kDefault), cfg, moving);
}

// block: firing sequences per packet group (1 = one packet per firing, the former order).
void BM_Vlp16Variant(benchmark::State& state, Variant scene, int block, bool moving) {
  lb::LidarConfig cfg;
  cfg.block_sequences = block;
  run_revolutions(state, fixture(scene), cfg, moving);
}

BENCHMARK_CAPTURE(BM_Vlp16Revolution, packet16_static, lb::RayPath::kPacket16, false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Vlp16Revolution, single_static, lb::RayPath::kSingle, false)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Vlp16Revolution, packet16_moving, lb::RayPath::kPacket16, true)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Vlp16Revolution, single_moving, lb::RayPath::kSingle, true)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Vlp16Variant, baseline_combined_firing_moving, Variant::kCombined, 1, true)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Vlp16Variant, combined_laser16_moving, Variant::kCombined, 16, true)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Vlp16Variant, split_firing_moving, Variant::kDefault, 1, true)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Vlp16Variant, split_laser16_not_robust_moving, Variant::kNotRobust, 16, true)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
