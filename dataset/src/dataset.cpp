// The dataset's frames: each scene cast once, written as KITTI files and FCNN targets
// (docs/dataset.md).
#include <cmath>
#include <cstdio>
#include <lb/core/atomic_file.hpp>
#include <lb/core/error.hpp>
#include <lb/core/progress.hpp>
#include <lb/dataset/dataset.hpp>
#include <lb/detectors/fcnn_features.hpp>
#include <lb/formats/cloud_io.hpp>
#include <lb/scenarios/track_yaml.hpp>
#include <lb/sim/ray_scene.hpp>
#include <lb/sim/vehicle_mesh.hpp>
#include <lb/sim/world.hpp>
#include <map>

namespace lb {
namespace {

std::string frame_name(std::uint64_t index, const char* ext) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%06llu%s", static_cast<unsigned long long>(index), ext);
  return buf;
}

// The KITTI folder of a split: test frames go to testing/ as the converters expect.
const char* kitti_folder(const std::string& split) {
  return split == "test" ? "testing" : "training";
}

// The frame's files: point cloud, labels, calib and image in the KITTI folder of its split, the
// BEV targets, features and point labels beside them (frame stems are unique over all splits).
void write_frame(const DatasetConfig& c, const DatasetScene& scene, const LidarFrame& frame,
                 const std::vector<KittiObject>& objects, const FrameGroundTruth& gt,
                 const std::string& png, const std::filesystem::path& out) {
  const std::filesystem::path kitti = out / kitti_folder(scene.split);
  write_kitti_bin(frame, kitti / "velodyne" / frame_name(scene.index, ".bin"));
  write_file_atomic(kitti / "label_2" / frame_name(scene.index, ".txt"), kitti_label_text(objects));
  write_file_atomic(kitti / "calib" / frame_name(scene.index, ".txt"),
                    kitti_calib_text(scene.mount));
  if (c.camera.write_images)
    write_file_atomic(kitti / "image_2" / frame_name(scene.index, ".png"), png);
  const int W = c.grid.cells;
  write_file_atomic(out / "targets" / frame_name(scene.index, ".npy"),
                    npy_bytes(bev_targets(gt, frame.points, c.grid), {kTargetChannels, W, W}));
  if (c.write_features) {
    const FcnnFeatures f = fcnn_features(frame.points, c.grid);
    write_file_atomic(out / "features" / frame_name(scene.index, ".npy"),
                      npy_bytes(f.data, {f.channels, f.rows, f.cols}));
  }
  std::vector<std::int32_t> pl;
  pl.reserve(frame.points.size() * 2);
  for (const LidarPoint& p : frame.points) {
    pl.push_back(static_cast<std::int32_t>(p.actor_id));
    int cls = -1;
    for (const SceneActor& a : scene.actors)
      if (a.state.actor_id == p.actor_id && p.actor_id != 0) cls = static_cast<int>(a.state.cls);
    pl.push_back(cls);
  }
  write_file_atomic(out / "point_labels" / frame_name(scene.index, ".npy"),
                    npy_bytes(pl, {static_cast<int>(frame.points.size()), 2}));
}

void create_folders(const DatasetConfig& c, const std::filesystem::path& out) {
  bool test = false;
  for (const DatasetSplit& s : c.splits) test = test || s.name == "test";
  for (const char* split : {"training", "testing"}) {
    if (std::string(split) == "testing" && !test) continue;
    for (const char* d : {"velodyne", "label_2", "calib"})
      std::filesystem::create_directories(out / split / d);
    if (c.camera.write_images) std::filesystem::create_directories(out / split / "image_2");
  }
  for (const char* d : {"targets", "point_labels", "ImageSets"})
    std::filesystem::create_directories(out / d);
  if (c.write_features) std::filesystem::create_directories(out / "features");
}

void count_frame(const std::vector<KittiObject>& objects, const std::string& split,
                 DatasetSummary& sum) {
  ++sum.frames;
  ++(split == "val" ? sum.val_frames : split == "test" ? sum.test_frames : sum.train_frames);
  sum.labelled_objects += objects.size();
  for (const KittiObject& o : objects) {
    const int level = kitti_difficulty(o.bbox[3] - o.bbox[1], o.occluded, o.truncated);
    if (level >= 0) ++sum.difficulty[level];
  }
}

// Where the unused actors of the pool wait: far below the ground.
Pose parked_pose() {
  Pose parked = Pose::Identity();
  parked.translation() = Eigen::Vector3d(0, 0, -1000);
  return parked;
}

// A pool of max_actors instances per kind (ids k * max_actors + j + 1, as the scenes draw them).
void add_actor_pool(const DatasetConfig& c, RayScene& world) {
  for (std::size_t k = 0; k < c.kinds.size(); ++k)
    for (int j = 0; j < c.max_actors; ++j) {
      const auto id = static_cast<std::uint32_t>(k * c.max_actors + j + 1);
      world.add_actor(id, make_vehicle_mesh(c.kinds[k], default_dims(c.kinds[k])));
      world.set_actor_pose(id, parked_pose());
    }
}

// Places the scene's actors (the rest of the pool parked) and casts its one frame.
LidarFrame cast_scene(const DatasetConfig& c, const DatasetScene& scene, RayScene& world) {
  for (std::uint32_t id = 1; id <= c.kinds.size() * c.max_actors; ++id)
    world.set_actor_pose(id, parked_pose());
  for (const SceneActor& a : scene.actors)
    world.set_actor_pose(a.state.actor_id, a.state.T_world_vehicle);
  world.commit();
  LidarConfig lc = c.lidar;
  lc.mount = scene.mount;
  lc.range_noise_sigma_m = scene.noise_sigma_m;
  lc.seed = c.lidar.seed + scene.index;
  const LidarScanner scanner(lc);
  const Pose T_ws = scene.T_world_vehicle * scene.mount.T_vehicle_sensor;
  return scanner.scan(world, T_ws, T_ws, 0.0, scene.index);
}

}  // namespace

DatasetSummary generate_dataset(const DatasetConfig& c, const std::filesystem::path& out,
                                bool progress) {
  const Track track = load_track(c.track);
  const std::vector<DatasetScene> scenes = draw_dataset_scenes(c, track);
  create_folders(c, out);
  auto device = std::make_shared<RayDevice>();
  RayScene world(device, build_world_mesh(track, WorldConfig{}));
  add_actor_pool(c, world);
  const std::string png = c.camera.write_images ? placeholder_png_bytes() : std::string();
  DatasetSummary sum;
  std::map<std::string, std::string> lists = {{"train", ""}, {"val", ""}, {"test", ""}};
  Progress line("dataset", static_cast<double>(scenes.size()), "frames", progress);
  for (const DatasetScene& scene : scenes) {
    const LidarFrame frame = cast_scene(c, scene, world);
    std::vector<ActorState> states;
    for (const SceneActor& a : scene.actors) states.push_back(a.state);
    const FrameGroundTruth gt = compute_ground_truth(frame, states, 0);
    const std::vector<KittiObject> objects = kitti_objects(
        gt, scene.actors,
        camera_visible_fractions(gt, world, frame.T_world_sensor_end, c.camera.visibility_rays),
        c.camera);
    write_frame(c, scene, frame, objects, gt, png, out);
    count_frame(objects, scene.split, sum);
    sum.points += frame.points.size();
    lists[scene.split] += frame_name(scene.index, "\n");
    line.update(static_cast<double>(sum.frames));
  }
  line.finish();
  // test.txt always exists (both converters open it), empty without a test split.
  for (const auto& [split, list] : lists)
    write_file_atomic(out / "ImageSets" / (split + ".txt"), list);
  return sum;
}

}  // namespace lb
