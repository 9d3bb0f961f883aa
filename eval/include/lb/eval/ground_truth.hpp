#pragma once
// Exact ground truth per LiDAR frame: every actor but the ego, its box in the world and in the
// sensor frame at the frame's reference time (the sweep end), range, bearing, the points it
// received and its visible faces; and the gt.csv writer.
#include <cstdint>
#include <filesystem>
#include <lb/core/atomic_file.hpp>
#include <lb/core/types.hpp>
#include <memory>
#include <string>
#include <vector>

namespace lb {

// Box faces as bits (front = the box's +x side, left = +y, top = +z).
enum FaceBit : std::uint8_t {
  kFaceFront = 1,
  kFaceRear = 2,
  kFaceLeft = 4,
  kFaceRight = 8,
  kFaceTop = 16,
};
// "rear|left" style text, "none" for 0 (order: front, rear, left, right, top).
std::string faces_to_string(std::uint8_t faces);

struct ActorGroundTruth {
  std::uint32_t actor_id = 0;
  std::string name;
  ObjectClass cls = ObjectClass::kUnknown;
  Box3 box_world;                  // world frame, at the frame's reference time
  Box3 box_sensor;                 // sensor frame at the reference time (T_world_sensor_end)
  double distance_m = 0.0;         // horizontal (sensor x-y) range to the box centre [m]
  double bearing_rad = 0.0;        // atan2(y, x) of the box centre in the sensor frame [rad]
  std::size_t n_points = 0;        // frame points with this actor id
  std::uint8_t visible_faces = 0;  // FaceBit mask: faces whose outside contains the sensor
  std::uint8_t hit_faces = 0;      // FaceBit mask: faces that received at least one point
};

struct FrameGroundTruth {
  std::uint64_t frame_index = 0;
  double t_s = 0.0;                      // reference time = frame.t_end_s [s]
  std::vector<ActorGroundTruth> actors;  // in the order of the actor list
};

// The box of an actor (footprint centre + height/2 up the vehicle's z axis).
Box3 actor_box_world(const ActorState& actor);
// The box re-expressed in another frame: T_frame_world * box (yaw about the frame's z).
Box3 transform_box(const Pose& T_frame_world, const Box3& box);
// Faces of a box that face a viewpoint given in the same frame: a face counts when the
// viewpoint lies strictly on its outer side (beyond the plane through the face). Box frame =
// the box centre with its yaw about +z (the frame's z is taken as up).
std::uint8_t visible_faces(const Box3& box, const Eigen::Vector3d& viewpoint_m);

// actors_at_ref_time: every actor's exact state at frame.t_end_s. The ego is skipped by id.
// Points are matched to faces in the actor's box at their own firing time (sensor pose
// interpolated over the sweep, the actor moved back along its heading by speed * dt).
FrameGroundTruth compute_ground_truth(const LidarFrame& frame,
                                      const std::vector<ActorState>& actors_at_ref_time,
                                      std::uint32_t ego_actor_id);

// gt.csv: one row per (frame, actor); header written on construction, rows appended per
// frame, the file appears only on commit().
class GtCsvWriter {
 public:
  explicit GtCsvWriter(const std::filesystem::path& path);
  void append(const FrameGroundTruth& frame);
  void commit();
  static const char* header();

 private:
  std::unique_ptr<AtomicOfstream> out_;
};

}  // namespace lb
