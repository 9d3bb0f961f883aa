#include <algorithm>
#include <boost/random/normal_distribution.hpp>
#include <cmath>
#include <lb/core/error.hpp>
#include <lb/core/pose.hpp>
#include <lb/sensors/lidar_returns.hpp>
#include <lb/sensors/lidar_scanner.hpp>
#include <random>

#include "lidar_sweep.hpp"

namespace lb {
namespace {

using detail::RaySlot;
using detail::SweepBlock;
using detail::SweepMotion;

std::mt19937_64 frame_rng(std::uint64_t seed, std::uint64_t frame_index) {
  std::seed_seq seq{std::uint32_t(seed), std::uint32_t(seed >> 32), std::uint32_t(frame_index),
                    std::uint32_t(frame_index >> 32)};
  return std::mt19937_64(seq);
}

// A ray of the sequence being cast, in the sensor frame at its firing time.
struct SensorRay {
  Eigen::Vector3d org_s, dir_s;  // sensor frame at the firing
  Eigen::Vector3d org_w, dir_w;  // world (double: deskewing far from the origin); deskew only
  double t_rel_s = 0.0;
};

// Everything one scan keeps between sequences (buffers reused, no allocation per sequence).
struct ScanState {
  const LidarConfig& cfg;
  const SweepMotion& motion;
  std::vector<RaySlot> slots;
  SweepBlock block;
  RayBatch cast;
  std::vector<CastHit> hits;
  std::vector<detail::SubHit> sub_hits;
  std::vector<detail::SelectedEcho> echoes;
  std::mt19937_64 rng;
  // Boost's ziggurat: one engine draw and a table lookup per sample almost always (the polar
  // method of std::normal_distribution costs a log and a square root, a third of a scan).
  boost::random::normal_distribution<double> normal{0.0, 1.0};
  std::uniform_real_distribution<double> uniform{0.0, 1.0};
  Pose T_end_world = Pose::Identity();
  double inv_resolution = 0.0;  // 1 / spec.range_resolution_m [1/m] (a multiply per point)
  const std::vector<double>* ring_gains = nullptr;       // faults changing intensity, else null
  const std::vector<std::uint8_t>* ring_dead = nullptr;  // faults removing points, else null
  const Atmosphere* atmosphere = nullptr;                // weather, else null
  bool drops = false;                      // rain or spray drops to draw (weather only)
  std::vector<SprayBox> spray_boxes = {};  // the spray volumes at the block's middle, sensor frame
  std::vector<SpraySpan> spans = {};       // the current beam's way through them
};

// The beam's spans through the spray volumes (in the sensor frame at its firing).
void find_spans(ScanState& st, const SensorRay& ray) {
  st.spans.clear();
  for (const SprayBox& box : st.spray_boxes) {
    const SpraySpan s = ray_through(box, ray.org_s, ray.dir_s);
    if (s.enter_m <= s.leave_m) st.spans.push_back(s);
  }
}

// The spray volumes of a block, at the sweep fraction of its middle sequence (a vehicle moves
// about 2 cm in the 0.9 ms a block of 16 VLP-16 sequences lasts at 25 m/s).
void place_spray(ScanState& st, const std::vector<SprayEmitter>& emitters, const SprayConfig& c) {
  st.spray_boxes.clear();
  if (emitters.empty()) return;
  const double alpha =
      std::clamp(st.block.t_rel_s[std::size_t(st.block.size / 2)] * st.cfg.rotation_hz, 0.0, 1.0);
  Pose T_ws = Pose::Identity();
  T_ws.linear() = st.motion.rotation(alpha);
  T_ws.translation() = st.motion.p0 + alpha * st.motion.dp;
  for (const SprayEmitter& e : emitters) {
    SprayBox b =
        spray_box(c, e, interpolate(e.T_world_vehicle_start, e.T_world_vehicle_end, alpha), T_ws);
    if (b.alpha_per_m > 0.0) st.spray_boxes.push_back(b);
  }
}

// A dead laser or the blocked sector: the beam returns nothing.
bool removed_by_fault(const ScanState& st, std::uint16_t ring, const SensorRay& ray) {
  if ((*st.ring_dead)[ring]) return true;
  const auto& sector = st.cfg.faults.blocked_sector;
  return sector && in_sector(*sector, std::atan2(ray.dir_s.y(), ray.dir_s.x()));
}

// The ray of slot s in sequence q of the block, for a point on it.
SensorRay sensor_ray(const ScanState& st, const RaySlot& s, int q) {
  SensorRay r;
  r.t_rel_s = st.block.t_rel_s[q] + s.dt_s;
  r.org_s = Eigen::Vector3d(0.0, 0.0, s.vertical_offset_m);
  r.dir_s = detail::sensor_direction(st.cfg.spec.clockwise, s, st.block, q);
  if (st.cfg.deskew) {
    const detail::WorldRay w = detail::world_ray(st.motion, st.cfg.rotation_hz, s, st.block, q);
    r.org_w = w.origin;
    r.dir_w = w.direction;
  }
  return r;
}

// Noise, quantisation, range limits, thresholds and dropout on one selected echo.
bool make_point(ScanState& st, const detail::SelectedEcho& se, const SensorRay& ray,
                LidarPoint& p) {
  const LidarConfig& c = st.cfg;
  FaultedReturn ret{se.echo.power, se.echo.intensity};
  if (st.ring_gains)
    ret = apply_intensity_faults(c.faults.window_transmission, (*st.ring_gains)[p.ring], ret.power,
                                 ret.intensity);
  if (ret.power < c.min_return_power || ret.intensity < c.min_intensity) return false;
  if (c.dropout_probability > 0.0 && st.uniform(st.rng) < c.dropout_probability) return false;
  double r = se.echo.range_m;
  const double sigma = c.noise_sigma_m();
  if (sigma > 0.0) r += sigma * st.normal(st.rng);
  if (st.atmosphere && st.atmosphere->rain_range_noise_m > 0.0)
    r += st.atmosphere->rain_range_noise_m * (2.0 * st.uniform(st.rng) - 1.0);
  // After the beam's draws: the other beams draw what they would without the fault.
  if (st.ring_dead && removed_by_fault(st, p.ring, ray)) return false;
  const double res = c.spec.range_resolution_m;
  // Nearest quantum (r > 0 here; the cast avoids a libm call per point, as std::round is one).
  if (res > 0.0 && r > 0.0)
    r = double(static_cast<std::int64_t>(r * st.inv_resolution + 0.5)) * res;
  if (r < c.spec.min_range_m || r > c.spec.max_range_m) return false;
  Eigen::Vector3d xyz = ray.org_s + r * ray.dir_s;
  if (c.deskew) xyz = st.T_end_world * (ray.org_w + r * ray.dir_w);
  p.x = float(xyz.x());
  p.y = float(xyz.y());
  p.z = float(xyz.z());
  p.intensity = float(ret.intensity);
  p.time_s = float(ray.t_rel_s);
  p.return_index = se.return_index;
  p.material = static_cast<std::uint8_t>(se.echo.label.material);
  p.actor_id = se.echo.label.actor_id;
  p.object_id = se.echo.label.object_id;
  return true;
}

// The echo's point, if it makes one, appended to the frame. Made in place: a point built on
// the stack and pushed costs a store-forwarding stall per point (docs/performance.md).
void emit_point(ScanState& st, const detail::SelectedEcho& se, const SensorRay& ray,
                std::uint16_t ring, LidarFrame& frame) {
  LidarPoint& p = frame.points.emplace_back();
  p.ring = ring;
  if (!make_point(st, se, ray, p)) frame.points.pop_back();
}

// Points of the echoes in st.echoes of slot b in sequence q.
void emit_echoes(ScanState& st, std::size_t b, int q, LidarFrame& frame) {
  if (st.atmosphere) detail::apply_atmosphere(*st.atmosphere, st.cfg.return_mode, st.echoes);
  const SensorRay ray = sensor_ray(st, st.slots[b], q);
  if (st.drops) {
    find_spans(st, ray);
    detail::apply_drops(*st.atmosphere, st.cfg.return_mode, st.spans, st.rng, st.echoes);
  }
  for (const auto& se : st.echoes) emit_point(st, se, ray, st.slots[b].ring, frame);
}

// Turns the cast sub-rays of a block of `n_seq` sequences into points, sequence by sequence and
// beam by beam (the order, and so every random draw, of one sequence at a time).
void collect_points(ScanState& st, int n_seq, LidarFrame& frame) {
  const int subs = std::max(1, st.cfg.divergence_rays);
  for (int q = 0; q < n_seq; ++q) {
    for (size_t b = 0; b < st.slots.size(); b += subs) {
      if (subs == 1) {  // one ray per beam: one echo in every mode, no grouping
        const CastHit& h = st.hits[b * n_seq + q];
        if (!h.hit) {
          if (st.drops) {  // a drop can return where nothing else does
            st.echoes.clear();
            emit_echoes(st, b, q, frame);
          }
          continue;
        }
        const detail::SelectedEcho se{
            detail::single_ray_echo({h.range_m, h.cos_incidence, h.label}), 0};
        if (st.atmosphere) {  // weather may add a fog echo: the general path
          st.echoes.assign(1, se);
          emit_echoes(st, b, q, frame);
          continue;
        }
        emit_point(st, se, sensor_ray(st, st.slots[b], q), st.slots[b].ring, frame);
        continue;
      }
      st.sub_hits.clear();
      for (int k = 0; k < subs; ++k) {
        const CastHit& h = st.hits[(b + k) * n_seq + q];
        if (h.hit) st.sub_hits.push_back({h.range_m, h.cos_incidence, h.label});
      }
      if (st.sub_hits.empty()) {
        if (st.drops) {
          st.echoes.clear();
          emit_echoes(st, b, q, frame);
        }
        continue;
      }
      detail::select_echoes(st.sub_hits, subs, st.cfg.return_mode, st.echoes);
      emit_echoes(st, b, q, frame);
    }
  }
}

}  // namespace

SensorMount default_roof_mount() {
  SensorMount m;
  m.T_vehicle_sensor = Pose::Identity();
  m.T_vehicle_sensor.translation() = Eigen::Vector3d(0.0, 0.0, 1.8);
  m.height_above_ground_m = 1.8;
  return m;
}

FiringGrid firing_grid(const LidarConfig& config, double t_start_s) {
  FiringGrid g;
  g.period_s = config.spec.sequence_period_at(config.rotation_hz);
  const double t_end_s = t_start_s + 1.0 / config.rotation_hz;
  g.first = static_cast<long long>(std::ceil(t_start_s / g.period_s - 1e-9));
  g.end = static_cast<long long>(std::ceil(t_end_s / g.period_s - 1e-9));
  return g;
}

std::vector<double> laser_firing_offsets_s(const LidarSpec& spec) {
  std::vector<double> dt(spec.lasers.size(), 0.0);
  for (int i = 0; i < spec.laser_count(); ++i)
    dt[spec.laser_at(i)] = (i / spec.lasers_per_firing) * spec.firing_period_s;
  return dt;
}

double firing_azimuth_rad(const LidarConfig& config, double t_since_sweep_start_s) {
  return 2.0 * M_PI * config.rotation_hz * t_since_sweep_start_s;
}

LidarScanner::LidarScanner(LidarConfig config) : config_(std::move(config)) {
  validate(config_);
  const LidarFaults& f = config_.faults;
  const int rings = config_.spec.laser_count();
  if (f.changes_intensity()) ring_gains_ = ring_intensity_gains(f, rings, config_.seed);
  if (!f.dead_rings.empty() || f.blocked_sector) {
    ring_dead_.assign(std::size_t(rings), 0);
    for (int r : f.dead_rings) ring_dead_[std::size_t(r)] = 1;
  }
  if (!config_.weather.clear()) {
    const LidarSpec& s = config_.spec;
    atmosphere_ = make_atmosphere(config_.weather, {s.beam_divergence_rad, config_.min_return_power,
                                                    s.min_range_m, s.max_range_m});
  }
}

LidarFrame LidarScanner::scan(const RayScene& scene, const Pose& T_world_sensor_start,
                              const Pose& T_world_sensor_end, double t_start_s,
                              std::uint64_t frame_index,
                              const std::vector<SprayEmitter>& spray) const {
  const LidarSpec& spec = config_.spec;
  const double T = sweep_period_s();
  LidarFrame frame;
  frame.index = frame_index;
  frame.t_start_s = t_start_s;
  frame.t_end_s = t_start_s + T;
  frame.T_world_sensor_start = T_world_sensor_start;
  frame.T_world_sensor_end = T_world_sensor_end;
  frame.mount = config_.mount;

  const SweepMotion motion(T_world_sensor_start, T_world_sensor_end);
  ScanState st{config_, motion, detail::build_slots(config_),        {}, {}, {},
               {},      {},     frame_rng(config_.seed, frame_index)};
  st.T_end_world = T_world_sensor_end.inverse();
  if (!ring_gains_.empty()) st.ring_gains = &ring_gains_;
  if (!ring_dead_.empty()) st.ring_dead = &ring_dead_;
  if (atmosphere_.active()) st.atmosphere = &atmosphere_;
  const bool spraying = atmosphere_.spray.enabled && !spray.empty();
  st.drops = st.atmosphere && (!atmosphere_.rain.expected.empty() || spraying);
  if (spec.range_resolution_m > 0.0) st.inv_resolution = 1.0 / spec.range_resolution_m;
  const int block = std::max(1, config_.block_sequences);
  const size_t n_rays = st.slots.size() * size_t(block);
  st.block.resize(block);
  st.cast.resize(n_rays);
  st.hits.resize(n_rays);
  const FiringGrid grid = firing_grid(config_, t_start_s);
  frame.points.reserve(size_t(grid.end - grid.first) * spec.lasers.size());
  for (long long n0 = grid.first; n0 < grid.end; n0 += block) {
    const int n_seq = int(std::min<long long>(block, grid.end - n0));
    detail::fill_block(config_, motion, n0, n_seq, grid.period_s, t_start_s, st.block);
    detail::make_block_rays(config_, motion, st.slots, st.block, st.cast);
    if (spraying) place_spray(st, spray, atmosphere_.spray);
    const int n_cast = int(st.slots.size()) * n_seq;
    cast_rays(scene, config_.ray_path, st.cast, n_cast, st.hits.data());
    collect_points(st, n_seq, frame);
  }
  return frame;
}

}  // namespace lb
