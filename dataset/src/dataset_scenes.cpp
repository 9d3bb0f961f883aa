// Randomised static scenes on the track: the ego and its actors as drawn (docs/dataset.md).
#include <cmath>
#include <lb/dataset/dataset.hpp>
#include <lb/formats/kitti_classes.hpp>
#include <lb/sim/vehicle_mesh.hpp>
#include <random>

namespace lb {
namespace {

// A footprint rectangle on the ground (world x, y).
struct Footprint {
  Eigen::Vector2d centre;
  double yaw_rad, half_l, half_w;
};

// Separating-axis test of two oriented rectangles, each grown by `gap` / 2 on every side.
bool overlaps(const Footprint& a, const Footprint& b, double gap) {
  const Footprint* r[2] = {&a, &b};
  const Eigen::Vector2d d = b.centre - a.centre;
  for (const Footprint* f : r)
    for (int k = 0; k < 2; ++k) {
      const double t = f->yaw_rad + k * M_PI / 2;
      const Eigen::Vector2d axis(std::cos(t), std::sin(t));
      double extent = 0.0;
      for (const Footprint* g : r) {
        const double c = std::abs(std::cos(g->yaw_rad - t)), s = std::abs(std::sin(g->yaw_rad - t));
        extent += (g->half_l + gap / 2) * c + (g->half_w + gap / 2) * s;
      }
      if (std::abs(d.dot(axis)) > extent) return false;
    }
  return true;
}

Pose ground_pose(const Eigen::Vector2d& p, double yaw_rad) {
  Pose T = Pose::Identity();
  T.translation() = Eigen::Vector3d(p.x(), p.y(), 0.0);
  T.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

double draw_s(std::mt19937_64& rng, const DatasetSplit& split, const Track& track) {
  if (split.sections.empty())
    return std::uniform_real_distribution<double>(0.0, track.length_m())(rng);
  const std::size_t k =
      std::uniform_int_distribution<std::size_t>(0, split.sections.size() - 1)(rng);
  const TrackSection* sec = track.find_section(split.sections[k]);
  return std::uniform_real_distribution<double>(sec->s_from_m, sec->s_to_m)(rng);
}

// Places up to `count` actors around the ego; an actor that finds no free spot in 50 draws is
// left out (a crowded scene simply has fewer).
void place_actors(std::mt19937_64& rng, const DatasetConfig& c, const Track& track,
                  DatasetScene& scene, int count, std::vector<int>& used_per_kind) {
  using U = std::uniform_real_distribution<double>;
  const double yaw_j = c.yaw_jitter_deg * M_PI / 180.0;
  const VehicleDims ego = default_dims("quadricycle");
  std::vector<Footprint> taken = {{scene.T_world_vehicle.translation().head<2>(),
                                   track.at(scene.ego_s_m).heading_rad, ego.length_m / 2,
                                   ego.width_m / 2}};
  for (int n = 0; n < count; ++n) {
    const std::size_t ki = std::uniform_int_distribution<std::size_t>(0, c.kinds.size() - 1)(rng);
    const std::string& kind = c.kinds[ki];
    const VehicleDims dims = default_dims(kind);
    for (int attempt = 0; attempt < 50; ++attempt) {
      const double s = scene.ego_s_m + U(-c.max_behind_m, c.max_ahead_m)(rng);
      const int lane =
          std::uniform_int_distribution<int>(0, track.description().lane_count - 1)(rng);
      const double lat =
          track.lane_offset_m(lane) + U(-c.lateral_jitter_m, c.lateral_jitter_m)(rng);
      const double turn = draw_heading_offset_rad(rng, c.headings);
      const double yaw = track.at(s).heading_rad + turn + U(-yaw_j, yaw_j)(rng);
      const Footprint fp{track.point(s, lat), yaw, dims.length_m / 2, dims.width_m / 2};
      bool free = true;
      for (const Footprint& t : taken) free = free && !overlaps(fp, t, c.min_gap_m);
      if (!free) continue;
      taken.push_back(fp);
      SceneActor a;
      a.kind = kind;
      a.state.actor_id = static_cast<std::uint32_t>(ki * c.max_actors + used_per_kind[ki]++ + 1);
      a.state.name = kind;
      a.state.cls = object_class_of_kind(kind);
      a.state.T_world_vehicle = ground_pose(fp.centre, yaw);
      a.state.length_m = dims.length_m;
      a.state.width_m = dims.width_m;
      a.state.height_m = dims.height_m;
      a.state.lane = lane;
      a.state.s_m = wrap_s(s, track.length_m());
      scene.actors.push_back(a);
      break;
    }
  }
}

}  // namespace

double draw_heading_offset_rad(std::mt19937_64& rng, const DatasetHeadingMix& m) {
  if (m.oncoming == 0.0 && m.angled == 0.0 && m.crossing == 0.0) return 0.0;
  std::discrete_distribution<int> cls({m.along, m.oncoming, m.angled, m.crossing});
  const int k = cls(rng);
  if (k == 0) return 0.0;
  if (k == 1) return M_PI;
  const double sign = std::uniform_int_distribution<int>(0, 1)(rng) ? 1.0 : -1.0;
  return sign * (k == 2 ? m.angled_deg * M_PI / 180.0 : M_PI / 2);
}

std::vector<DatasetScene> draw_dataset_scenes(const DatasetConfig& c, const Track& track) {
  using U = std::uniform_real_distribution<double>;
  std::vector<DatasetScene> out;
  for (const DatasetSplit& split : c.splits) {
    std::mt19937_64 rng(split.seed);
    for (int i = 0; i < split.scenes; ++i) {
      DatasetScene scene;
      scene.index = out.size();
      scene.split = split.name;
      scene.ego_s_m = draw_s(rng, split, track);
      const int lane =
          std::uniform_int_distribution<int>(0, track.description().lane_count - 1)(rng);
      const TrackSample at = track.at(scene.ego_s_m);
      scene.T_world_vehicle =
          ground_pose(track.point(scene.ego_s_m, track.lane_offset_m(lane)), at.heading_rad);
      const double h = U(c.sensor_height_min_m, c.sensor_height_max_m)(rng);
      scene.mount.T_vehicle_sensor = Pose::Identity();
      scene.mount.T_vehicle_sensor.translation() = Eigen::Vector3d(0, 0, h);
      scene.mount.height_above_ground_m = h;
      scene.noise_sigma_m = U(c.noise_sigma_min_m, c.noise_sigma_max_m)(rng);
      const int count = std::uniform_int_distribution<int>(c.min_actors, c.max_actors)(rng);
      std::vector<int> used(c.kinds.size(), 0);
      place_actors(rng, c, track, scene, count, used);
      out.push_back(std::move(scene));
    }
  }
  return out;
}

}  // namespace lb
