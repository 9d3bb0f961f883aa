#pragma once
// A run's LiDAR frames as one sequence of the KITTI tracking layout (outputs.kitti_tracking,
// docs/dataset.md "Tracking sequences"): RUN/kitti_tracking/training/velodyne/0000/NNNNNN.bin,
// image_02/0000/NNNNNN.png, label_02/0000.txt, calib/0000.txt.
#include <cstdint>
#include <filesystem>
#include <lb/core/atomic_file.hpp>
#include <lb/dataset/dataset.hpp>
#include <memory>
#include <string>
#include <vector>

namespace lb {

class KittiTrackingWriter {
 public:
  // dir: the layout's root; actors: every vehicle of the scene with its mesh kind (the ego's id
  // is skipped); camera: the label rules of the dataset (labels, occlusion levels, images).
  KittiTrackingWriter(const std::filesystem::path& dir, const SensorMount& mount,
                      std::vector<SceneActor> actors, std::uint32_t ego_id,
                      DatasetCameraConfig camera = {});
  // One frame: its cloud, its image and its label lines. at_end: every actor's exact state at
  // frame.t_end_s; scene: as cast, its motion interval the sweep (ray time 1 = the sweep end).
  void add(const LidarFrame& frame, const std::vector<ActorState>& at_end, const RayScene& scene);
  void commit();  // label_02/0000.txt appears here

 private:
  std::filesystem::path dir_;
  std::vector<SceneActor> actors_;
  std::uint32_t ego_id_;
  DatasetCameraConfig camera_;
  std::string png_;
  std::unique_ptr<AtomicOfstream> labels_;
};

}  // namespace lb
