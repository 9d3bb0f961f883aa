// The KITTI tracking sequence of a run (kitti_tracking.hpp, docs/dataset.md).
#include "kitti_tracking.hpp"

#include <cstdio>
#include <lb/core/atomic_file.hpp>
#include <lb/core/error.hpp>
#include <lb/eval/ground_truth.hpp>
#include <lb/formats/cloud_io.hpp>
#include <lb/sim/ray_scene.hpp>

namespace lb {
namespace {

constexpr const char* kSequence = "0000";  // one run, one sequence

std::string frame_file(std::uint64_t index, const char* ext) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%06llu%s", static_cast<unsigned long long>(index), ext);
  return buf;
}

}  // namespace

KittiTrackingWriter::KittiTrackingWriter(const std::filesystem::path& dir, const SensorMount& mount,
                                         std::vector<SceneActor> actors, std::uint32_t ego_id,
                                         DatasetCameraConfig camera)
    : dir_(dir / "training"), actors_(std::move(actors)), ego_id_(ego_id), camera_(camera) {
  std::filesystem::create_directories(dir_ / "velodyne" / kSequence);
  std::filesystem::create_directories(dir_ / "label_02");
  std::filesystem::create_directories(dir_ / "calib");
  if (camera_.write_images) {
    std::filesystem::create_directories(dir_ / "image_02" / kSequence);
    png_ = placeholder_png_bytes();
  }
  write_file_atomic(dir_ / "calib" / (std::string(kSequence) + ".txt"),
                    kitti_tracking_calib_text(mount));
  labels_ = std::make_unique<AtomicOfstream>(dir_ / "label_02" / (std::string(kSequence) + ".txt"));
}

void KittiTrackingWriter::add(const LidarFrame& frame, const std::vector<ActorState>& at_end,
                              const RayScene& scene) {
  write_kitti_bin(frame, dir_ / "velodyne" / kSequence / frame_file(frame.index, ".bin"));
  if (camera_.write_images)
    write_file_atomic(dir_ / "image_02" / kSequence / frame_file(frame.index, ".png"), png_);
  const FrameGroundTruth gt = compute_ground_truth(frame, at_end, ego_id_);
  const std::vector<double> visible =
      camera_visible_fractions(gt, scene, frame.T_world_sensor_end, camera_.visibility_rays, 1.0f);
  labels_->stream() << kitti_tracking_label_text(frame.index,
                                                 kitti_objects(gt, actors_, visible, camera_));
}

void KittiTrackingWriter::commit() { labels_->commit(); }

std::size_t merge_kitti_tracking(const std::vector<std::filesystem::path>& runs,
                                 const std::filesystem::path& out_dir) {
  namespace fs = std::filesystem;
  // Checked before anything is copied: a typo in the last run must not leave half a folder.
  for (const fs::path& run : runs)
    if (!fs::is_regular_file(run / "kitti_tracking" / "training" / "label_02" / "0000.txt"))
      throw ConfigError(run.string(), 0, "kitti_tracking",
                        "no kitti_tracking/ sequence (run it with outputs.kitti_tracking: true)");
  for (std::size_t k = 0; k < runs.size(); ++k) {
    char seq[24];
    std::snprintf(seq, sizeof seq, "%04zu", k);
    const fs::path from = runs[k] / "kitti_tracking" / "training", to = out_dir / "training";
    for (const char* d : {"velodyne", "image_02"}) {
      if (!fs::is_directory(from / d / kSequence)) continue;  // images may be left out
      fs::create_directories(to / d / seq);
      // A folder copy copies nothing without `recursive` once any option is given.
      fs::copy(from / d / kSequence, to / d / seq,
               fs::copy_options::recursive | fs::copy_options::overwrite_existing);
    }
    for (const char* d : {"label_02", "calib"}) {
      fs::create_directories(to / d);
      fs::copy_file(from / d / (std::string(kSequence) + ".txt"),
                    to / d / (std::string(seq) + ".txt"), fs::copy_options::overwrite_existing);
    }
  }
  return runs.size();
}

}  // namespace lb
