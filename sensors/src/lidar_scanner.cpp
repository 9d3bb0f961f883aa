#include <algorithm>
#include <boost/random/normal_distribution.hpp>
#include <cmath>
#include <lb/core/error.hpp>
#include <lb/sensors/lidar_returns.hpp>
#include <lb/sensors/lidar_scanner.hpp>
#include <random>

namespace lb {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

// One ray of every firing sequence (fixed for a scan): its laser, firing time and direction.
struct RaySlot {
  int laser = 0;
  double dt_s = 0.0;  // firing time after the sequence start [s]
  double cos_el = 1.0, sin_el = 0.0;
  double cos_b = 1.0, sin_b = 0.0;  // spin angle after the sequence's (firing time + offsets)
  double vertical_offset_m = 0.0;
  // The direction as a u, v, z combination of the sequence's spun axes (SequencePose):
  // dir = cos_el cos_b u + cos_el sin_b v + sin_el z.
  double a = 1.0, b = 0.0;
};

// Ray slots laser by laser (a beam's sub-rays are contiguous, the central one first).
std::vector<RaySlot> build_slots(const LidarConfig& c) {
  const LidarSpec& s = c.spec;
  const int subs = std::max(1, c.divergence_rays);
  const double omega = 2.0 * M_PI * c.rotation_hz;
  const double half_rad = 0.5 * s.beam_divergence_rad;
  std::vector<RaySlot> slots;
  for (int i = 0; i < s.laser_count(); ++i) {
    const int laser = s.laser_at(i);
    const LidarLaser& L = s.lasers[laser];
    const double dt = (i / s.lasers_per_firing) * s.firing_period_s;
    const double el0 = L.elevation_deg * kDegToRad;
    for (int k = 0; k < subs; ++k) {
      double d_el = 0.0, d_az = 0.0;
      if (k > 0) {  // the other sub-rays on the rim of the divergence cone
        const double a = 2.0 * M_PI * (k - 1) / (subs - 1);
        d_el = half_rad * std::sin(a);
        d_az = half_rad * std::cos(a) / std::max(0.1, std::cos(el0));
      }
      const double el = el0 + d_el, b = omega * dt + L.azimuth_offset_deg * kDegToRad + d_az;
      RaySlot r{laser,       dt,          std::cos(el),       std::sin(el),
                std::cos(b), std::sin(b), L.vertical_offset_m};
      r.a = r.cos_el * r.cos_b;
      r.b = r.cos_el * r.sin_b;
      slots.push_back(r);
    }
  }
  return slots;
}

// The sensor's motion over the sweep: linear in position, slerp in rotation (as lb::interpolate),
// written as R(alpha) = R0 * AngleAxis(alpha * angle, axis) so per firing it costs little.
struct SweepMotion {
  Eigen::Matrix3d R0;
  Eigen::Vector3d p0, p1, axis;
  double angle = 0.0;

  SweepMotion(const Pose& T0, const Pose& T1)
      : R0(T0.linear()), p0(T0.translation()), p1(T1.translation()) {
    const Eigen::AngleAxisd aa(Eigen::Matrix3d(T0.linear().transpose() * T1.linear()));
    axis = aa.axis();
    angle = aa.angle() > 1e-12 ? aa.angle() : 0.0;
  }
  Eigen::Matrix3d rotation(double alpha) const {
    if (angle == 0.0) return R0;
    return R0 * Eigen::AngleAxisd(alpha * angle, axis).toRotationMatrix();
  }
  Eigen::Vector3d position(double alpha) const { return (1.0 - alpha) * p0 + alpha * p1; }
};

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

// One firing sequence of the block being cast: its start and the sensor's pose then. Rays are
// derived from it and their slot on demand: all of them for Embree, the hit ones for points.
struct SequencePose {
  double t_rel_s = 0.0;             // sequence start after the sweep start [s]
  double cos_a = 1.0, sin_a = 0.0;  // spin angle at the sequence start
  // The sensor frame's axes spun by the sequence's angle, in the world at its start: u (spin 0
  // direction), v (90 degrees on), z; a slot's direction is a fixed combination of them.
  Eigen::Vector3d u = Eigen::Vector3d::UnitX(), v = Eigen::Vector3d::UnitY(),
                  z = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // the sweep's rotation axis in the world
  // R (axis x e_z): a firing's origin (0, 0, dz) after the rotation R (I + delta [axis]x) is
  // dz (z + delta w), two vectors per sequence instead of a rotation per ray.
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
};

// Everything one scan keeps between sequences (buffers reused, no allocation per sequence).
struct ScanState {
  const LidarConfig& cfg;
  const SweepMotion& motion;
  std::vector<RaySlot> slots;
  std::vector<SequencePose> seqs;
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
  double cos_step = 1.0, sin_step = 0.0;  // the spin over one sequence period
};

// The pose of the sequence starting t_rel after the sweep start, whose spin angle has the
// cosine and sine given (the caller steps them from sequence to sequence).
SequencePose sequence_pose(const ScanState& st, double t_rel, double cos_a, double sin_a) {
  SequencePose q;
  const double sign = st.cfg.spec.clockwise ? -1.0 : 1.0;  // spin angle -> angle CCW from +x
  q.t_rel_s = t_rel;
  q.cos_a = cos_a;
  q.sin_a = sin_a;
  const Eigen::Matrix3d R = st.motion.rotation(t_rel * st.cfg.rotation_hz);
  q.u = R * Eigen::Vector3d(q.cos_a, sign * q.sin_a, 0.0);
  q.v = R * Eigen::Vector3d(-q.sin_a, sign * q.cos_a, 0.0);
  q.z = R.col(2);
  q.axis = R * st.motion.axis;
  q.w = q.axis.cross(q.z);
  return q;
}

// The ray's direction in the sensor frame at its firing (the spin of the sequence plus the
// slot's own angle).
Eigen::Vector3d sensor_direction(const ScanState& st, const RaySlot& s, const SequencePose& q) {
  const double sign = st.cfg.spec.clockwise ? -1.0 : 1.0;
  const double cos_t = q.cos_a * s.cos_b - q.sin_a * s.sin_b;
  const double sin_t = sign * (q.sin_a * s.cos_b + q.cos_a * s.sin_b);
  return {s.cos_el * cos_t, s.cos_el * sin_t, s.sin_el};
}

// The ray in the world at its firing, the pose interpolated per firing: rotation
// R (I + delta [axis]x), exact to (delta)^2 ~ 1e-9 rad, with R (axis x d) = (R axis) x (R d).
// Returns alpha, the sweep fraction at the firing.
inline double world_ray(const SweepMotion& m, double f, const RaySlot& s, const SequencePose& q,
                        Eigen::Vector3d& org_w, Eigen::Vector3d& dir_w) {
  const double delta = s.dt_s * f * m.angle;
  const double alpha = std::min(1.0, (q.t_rel_s + s.dt_s) * f);
  dir_w = s.a * q.u + s.b * q.v + s.sin_el * q.z;
  if (delta != 0.0) dir_w += delta * q.axis.cross(dir_w);
  org_w = m.position(alpha) + s.vertical_offset_m * (q.z + delta * q.w);
  return alpha;
}

SensorRay sensor_ray(const ScanState& st, const RaySlot& s, const SequencePose& q) {
  SensorRay r;
  r.t_rel_s = q.t_rel_s + s.dt_s;
  r.org_s = Eigen::Vector3d(0.0, 0.0, s.vertical_offset_m);
  r.dir_s = sensor_direction(st, s, q);
  if (st.cfg.deskew) world_ray(st.motion, st.cfg.rotation_hz, s, q, r.org_w, r.dir_w);
  return r;
}

// Noise, quantisation, range limits, thresholds and dropout on one selected echo.
bool make_point(ScanState& st, const detail::SelectedEcho& se, const SensorRay& ray,
                LidarPoint& p) {
  const LidarConfig& c = st.cfg;
  if (se.echo.power < c.min_return_power || se.echo.intensity < c.min_intensity) return false;
  if (c.dropout_probability > 0.0 && st.uniform(st.rng) < c.dropout_probability) return false;
  double r = se.echo.range_m;
  const double sigma = c.noise_sigma_m();
  if (sigma > 0.0) r += sigma * st.normal(st.rng);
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
  p.intensity = float(se.echo.intensity);
  p.time_s = float(ray.t_rel_s);
  p.return_index = se.return_index;
  p.material = static_cast<std::uint8_t>(se.echo.label.material);
  p.actor_id = se.echo.label.actor_id;
  return true;
}

// Turns the cast sub-rays of a block of `n_seq` sequences into points, sequence by sequence and
// beam by beam (the order, and so every random draw, of one sequence at a time).
void collect_points(ScanState& st, int n_seq, LidarFrame& frame) {
  const int subs = std::max(1, st.cfg.divergence_rays);
  for (int q = 0; q < n_seq; ++q) {
    for (size_t b = 0; b < st.slots.size(); b += subs) {
      if (subs == 1) {  // one ray per beam: one echo in every mode, no grouping
        const CastHit& h = st.hits[b * n_seq + q];
        if (!h.hit) continue;
        LidarPoint p;
        p.ring = static_cast<std::uint16_t>(st.slots[b].laser);
        const detail::SelectedEcho se{
            detail::single_ray_echo({h.range_m, h.cos_incidence, h.label}), 0};
        if (make_point(st, se, sensor_ray(st, st.slots[b], st.seqs[q]), p))
          frame.points.push_back(p);
        continue;
      }
      st.sub_hits.clear();
      for (int k = 0; k < subs; ++k) {
        const CastHit& h = st.hits[(b + k) * n_seq + q];
        if (h.hit) st.sub_hits.push_back({h.range_m, h.cos_incidence, h.label});
      }
      if (st.sub_hits.empty()) continue;
      detail::select_echoes(st.sub_hits, subs, st.cfg.return_mode, st.echoes);
      const SensorRay ray = sensor_ray(st, st.slots[b], st.seqs[q]);
      for (const auto& se : st.echoes) {
        LidarPoint p;
        p.ring = static_cast<std::uint16_t>(st.slots[b].laser);
        if (make_point(st, se, ray, p)) frame.points.push_back(p);
      }
    }
  }
}

// The q-th sequence of a block: the spin's cosine and sine exact at the block's first sequence
// and rotated by one sequence period from there (one sincos per block, not per sequence).
SequencePose block_sequence(const ScanState& st, double t_rel, int q) {
  if (q == 0) {
    const double spin = 2.0 * M_PI * st.cfg.rotation_hz * t_rel;
    return sequence_pose(st, t_rel, std::cos(spin), std::sin(spin));
  }
  const SequencePose& p = st.seqs[size_t(q) - 1];
  return sequence_pose(st, t_rel, p.cos_a * st.cos_step - p.sin_a * st.sin_step,
                       p.sin_a * st.cos_step + p.cos_a * st.sin_step);
}

// Fills the Embree rays of a block of n_seq sequences, slot by slot (ray of slot i and
// sequence q at i * n_seq + q: a packet holds one laser over consecutive sequences, rays a
// fraction of a degree apart, far more coherent than the 30-degree fan of one firing).
void make_block_rays(ScanState& st, int n_seq) {
  const LidarSpec& spec = st.cfg.spec;
  const float max_cast_m =
      float(spec.max_range_m + 5.0 * st.cfg.noise_sigma_m() + spec.range_resolution_m);
  Eigen::Vector3d org_w, dir_w;
  for (size_t i = 0; i < st.slots.size(); ++i) {
    const RaySlot& s = st.slots[i];
    for (int q = 0; q < n_seq; ++q) {
      const double alpha = world_ray(st.motion, st.cfg.rotation_hz, s, st.seqs[q], org_w, dir_w);
      st.cast.set(i * n_seq + q, org_w.cast<float>(), dir_w.cast<float>(), max_cast_m,
                  float(std::clamp(alpha, 0.0, 1.0)));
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

LidarScanner::LidarScanner(LidarConfig config) : config_(std::move(config)) { validate(config_); }

LidarFrame LidarScanner::scan(const EmbreeScene& scene, const Pose& T_world_sensor_start,
                              const Pose& T_world_sensor_end, double t_start_s,
                              std::uint64_t frame_index) const {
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
  ScanState st{config_, motion, build_slots(config_),
               {},      {},     {},
               {},      {},     frame_rng(config_.seed, frame_index)};
  st.T_end_world = T_world_sensor_end.inverse();
  if (spec.range_resolution_m > 0.0) st.inv_resolution = 1.0 / spec.range_resolution_m;
  const int block = std::max(1, config_.block_sequences);
  const size_t n_rays = st.slots.size() * size_t(block);
  st.seqs.resize(size_t(block));
  st.cast.resize(n_rays);
  st.hits.resize(n_rays);
  const FiringGrid grid = firing_grid(config_, t_start_s);
  const double step_rad = 2.0 * M_PI * config_.rotation_hz * grid.period_s;
  st.cos_step = std::cos(step_rad);
  st.sin_step = std::sin(step_rad);
  frame.points.reserve(size_t(grid.end - grid.first) * spec.lasers.size());
  for (long long n0 = grid.first; n0 < grid.end; n0 += block) {
    const int n_seq = int(std::min<long long>(block, grid.end - n0));
    for (int q = 0; q < n_seq; ++q)
      st.seqs[q] = block_sequence(st, double(n0 + q) * grid.period_s - t_start_s, q);
    make_block_rays(st, n_seq);
    const int n_cast = int(st.slots.size()) * n_seq;
    cast_rays(scene, config_.ray_path, st.cast, n_cast, st.hits.data());
    collect_points(st, n_seq, frame);
  }
  return frame;
}

}  // namespace lb
