#pragma once
// Synthetic training data for the FCNN (docs/dataset.md): randomised static scenes on the track
// (actors of the vehicle_mesh kinds placed around the ego), one LiDAR frame each, written in the
// KITTI object layout that OpenPCDet's and mmdetection3d's converters read (training/{velodyne,
// label_2, calib, image_2}, testing/, ImageSets/{train,val,test}.txt) plus the Apollo training
// targets on the BEV grid (.npy) and per-point labels. Deterministic by seed: same config, same
// bytes. The KITTI writers also serve a scenario run's tracking sequence (outputs.kitti_tracking);
// the KITTI files' formats are formats' kitti.hpp.
#include <cstdint>
#include <filesystem>
#include <lb/core/types.hpp>
#include <lb/detectors/fcnn_config.hpp>
#include <lb/eval/ground_truth.hpp>
#include <lb/formats/kitti.hpp>
#include <lb/sensors/lidar_scanner.hpp>
#include <lb/sim/track.hpp>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace lb {

class RayScene;

// One split: which track sections its scenes are drawn from and how many.
struct DatasetSplit {
  std::string name = "train";  // train, val (training/) or test (testing/); ImageSets/<name>.txt
  std::vector<std::string> sections;  // track section names; empty = the whole lap
  int scenes = 10;                    // frames in this split [frames]
  std::uint64_t seed = 1;             // scene draws of this split (val must differ from train)
};

// The virtual camera's labels (docs/dataset.md, "Labels"): which objects are labelled and how
// their occlusion level is drawn from the fraction of camera rays that reach them.
struct DatasetCameraConfig {
  bool labels_outside_camera = false;  // also label objects outside the image (bbox 0 0 0 0)
  bool write_images = true;            // image_2/NNNNNN.png, black, of the calibration's size
  double fully_visible_min = 0.8;      // visible fraction for occlusion 0 [0..1]
  double partly_visible_min = 0.4;     // for occlusion 1; below it 2 [0..1]
  int visibility_rays = 20;            // rays per side of the 2D box grid [rays]
};

// Actor headings (docs/dataset.md, "Headings"): each actor's heading class is drawn with these
// relative weights, then `yaw_jitter_deg` is added. With `along` the only non-zero weight no
// class is drawn, so a config without `headings` draws the same scenes as before the option.
struct DatasetHeadingMix {
  double along = 1.0;        // along the track direction [relative weight]
  double oncoming = 0.0;     // against it (+180 deg): the other carriageway [relative weight]
  double angled = 0.0;       // at +-angled_deg to it: parked at an angle [relative weight]
  double crossing = 0.0;     // across it (+-90 deg): a junction's crossing traffic [rel. weight]
  double angled_deg = 45.0;  // the angled class's angle to the track direction (0, 90) [deg]
};

// The heading off the track direction of one actor, before the jitter [rad]: a class drawn by
// the mix's weights, the sign of angled and crossing uniform. No draw when only along counts.
double draw_heading_offset_rad(std::mt19937_64& rng, const DatasetHeadingMix& mix);

struct DatasetConfig {
  std::string file;             // where it was loaded from ("" in code)
  std::string track = "monza";  // track name or path
  std::vector<DatasetSplit> splits;
  std::vector<std::string> kinds = {"van",       "car",       "truck", "quadricycle",
                                    "motorbike", "pedestrian"};  // actor kinds (vehicle_mesh names)
  int min_actors = 1;                                            // per scene [actors]
  int max_actors = 6;                                            // per scene [actors]
  double max_ahead_m = 40.0;         // actors within [-max_behind, max_ahead] of the ego in s [m]
  double max_behind_m = 25.0;        // [m]
  double min_gap_m = 1.0;            // clearance between footprints (and to the ego) [m]
  double yaw_jitter_deg = 15.0;      // actor heading off the track direction, uniform +- [deg]
  double lateral_jitter_m = 0.6;     // off the lane centre, uniform +- [m]
  DatasetHeadingMix headings;        // heading classes of the actors (along the track: default)
  double sensor_height_min_m = 1.5;  // sensor over the ground, uniform in [min, max] [m]
  double sensor_height_max_m = 2.1;  // [m]
  double noise_sigma_min_m = 0.01;   // range noise sigma, uniform in [min, max] [m]
  double noise_sigma_max_m = 0.04;   // [m]
  LidarConfig lidar;                 // model, rotation, dropouts (mount and noise drawn per scene)
  FcnnGridConfig grid;               // BEV grid of the targets and features
  bool write_features = true;        // features/NNNNNN.npy (the runtime's fcnn_features)
  DatasetCameraConfig camera;        // label_2 / image_2 (the KITTI camera)
};

// Reads a dataset YAML (datasets/*.yaml; keys in docs/dataset.md) through lb::Fields: every
// problem is a ConfigError naming file, line and field.
DatasetConfig load_dataset_config(const std::string& path);

// One placed actor of a scene.
struct SceneActor {
  ActorState state;
  std::string kind;  // vehicle_mesh kind
};

// A scene as drawn (before ray casting).
struct DatasetScene {
  std::uint64_t index = 0;  // frame number in the dataset (NNNNNN)
  std::string split;
  double ego_s_m = 0.0;
  Pose T_world_vehicle = Pose::Identity();  // the ego (not in the scene: roof sensor)
  SensorMount mount;
  double noise_sigma_m = 0.0;
  std::vector<SceneActor> actors;
};

// Draws the scenes of every split (deterministic: std::mt19937_64 from each split's seed).
std::vector<DatasetScene> draw_dataset_scenes(const DatasetConfig& config, const Track& track);

struct DatasetSummary {
  std::size_t frames = 0;
  std::size_t train_frames = 0;
  std::size_t val_frames = 0;
  std::size_t test_frames = 0;
  std::size_t labelled_objects = 0;  // label_2 lines over all frames
  std::size_t difficulty[3] = {};    // labelled objects per KITTI level: easy, moderate, hard
  std::size_t points = 0;
};

// Casts and writes every scene under out_dir (created). Throws RuntimeError on write errors.
// progress: a progress line on stderr (frames done, rate, time left; docs/sweeps.md).
DatasetSummary generate_dataset(const DatasetConfig& config, const std::filesystem::path& out_dir,
                                bool progress = true);

// --- Writers (dataset_files.cpp; the file formats in lb/formats/kitti.hpp) ---

// The KITTI camera of the dataset: at the sensor origin, looking along sensor +x
// (x_cam = -y, y_cam = -z, z_cam = x); R0_rect = I.
Pose T_cam_velo_dataset();

// calib/NNNNNN.txt: P0..P3 (one intrinsic matrix), R0_rect, Tr_velo_to_cam, Tr_imu_to_velo
// (IMU = the vehicle frame: T_sensor_vehicle of the mount).
std::string kitti_calib_text(const SensorMount& mount);

// The labelled objects of a frame: actors with at least one point and, unless
// camera.labels_outside_camera, inside the image. visible_fraction: per gt.actors entry, the
// fraction of its camera rays that reach it (camera_visibility; < 0 or missing: unknown).
std::vector<KittiObject> kitti_objects(const FrameGroundTruth& gt,
                                       const std::vector<SceneActor>& actors,
                                       const std::vector<double>& visible_fraction,
                                       const DatasetCameraConfig& camera);

// --- The KITTI tracking layout (docs/dataset.md, "Tracking sequences") ---

// calib/SSSS.txt: the same matrices under the tracking benchmark's keys (R_rect, Tr_velo_cam,
// Tr_imu_velo, without a colon).
std::string kitti_tracking_calib_text(const SensorMount& mount);
// Gathers the runs' sequences (RUN/kitti_tracking/, outputs.kitti_tracking) into one tracking
// folder, run k as sequence k (0000, 0001, ...) in the order given; returns the count. A run
// without the sequence is a ConfigError naming its folder.
std::size_t merge_kitti_tracking(const std::vector<std::filesystem::path>& runs,
                                 const std::filesystem::path& out_dir);

// --- The virtual camera (dataset_camera.cpp) ---

// KITTI's P2 intrinsics and image size (a 2011_09_26 drive), without the stereo baseline.
constexpr double kCameraFocalPx = 721.5377, kCameraCxPx = 609.5593, kCameraCyPx = 172.854;
constexpr int kImageWidthPx = 1242, kImageHeightPx = 375;
// Box corners nearer than this to the image plane are clipped before projecting [m].
constexpr double kCameraNearM = 0.1;

// A box as the camera sees it.
struct ImageBox {
  double left = 0, top = 0, right = 0, bottom = 0;  // clipped to [0, W-1] x [0, H-1] [px]
  double truncated = 1.0;                           // 1 - clipped area / projected area
};
// The 2D box of a sensor-frame 3D box: its corners (the part in front of kCameraNearM, edges
// clipped there) projected with P2, clipped to the image; nullopt when nothing of it is in the
// image (behind the camera or beside the image).
std::optional<ImageBox> project_box_to_image(const Box3& box_sensor);

// Fraction of a visibility_rays x visibility_rays grid of camera rays through `box`'s pixels
// whose first hit is the actor, among those that reach it at all (past any occluders: rays
// that would miss its mesh do not count); -1 when no ray reaches it. T_world_sensor: the camera
// (= LiDAR) pose in the scene's world.
double camera_visibility(const RayScene& scene, const Pose& T_world_sensor, const Box3& box_sensor,
                         std::uint32_t actor_id, const ImageBox& box, int rays_per_side,
                         float time = 0.0f);
// camera_visibility of every gt actor with a point and a box in the image, -1 for the others
// (kitti_objects' visible_fraction). time: the ray time in the scene's motion interval [0, 1].
std::vector<double> camera_visible_fractions(const FrameGroundTruth& gt, const RayScene& scene,
                                             const Pose& T_world_sensor, int rays_per_side,
                                             float time = 0.0f);
// KITTI's occlusion level from the visible fraction (< 0: 3 unknown).
int occlusion_level(double visible_fraction, const DatasetCameraConfig& camera);
// The KITTI devkit's difficulty: 0 easy (height >= 40 px, occlusion <= 0, truncation <= 0.15),
// 1 moderate (25, 1, 0.30), 2 hard (25, 2, 0.50), -1 none; height = bottom - top [px].
int kitti_difficulty(double bbox_height_px, int occluded, double truncated);
// A black 3-channel PNG of the image size (the placeholder image_2 files).
std::string placeholder_png_bytes();

// NumPy .npy v1.0 bytes: dtype "<f4" or "<i4", C order.
std::string npy_bytes(const std::vector<float>& data, const std::vector<int>& shape);
std::string npy_bytes(const std::vector<std::int32_t>& data, const std::vector<int>& shape);

// Apollo training targets, float32 (8, H, W) (docs/dataset.md):
// [0] objectness 0/1, [1] offset to the centre along +row [m] (= -dx), [2] along +col [m]
// (= -dy), [3] confidence target 0/1, [4] class index (ObjectClass, -1 background),
// [5] cos 2 theta, [6] sin 2 theta, [7] object top height (sensor frame z) [m].
constexpr int kTargetChannels = 8;
std::vector<float> bev_targets(const FrameGroundTruth& gt, const std::vector<LidarPoint>& points,
                               const FcnnGridConfig& grid);

}  // namespace lb
