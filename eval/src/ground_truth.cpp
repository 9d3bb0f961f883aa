#include <algorithm>
#include <cmath>
#include <cstdio>
#include <lb/core/pose.hpp>
#include <lb/eval/ground_truth.hpp>
#include <lb/formats/csv.hpp>
#include <unordered_map>

namespace lb {
namespace {

// A point in the box's own frame (origin at the centre, x along the box's yaw).
Eigen::Vector3d to_box_frame(const Box3& box, const Eigen::Vector3d& p) {
  const Eigen::Vector3d d = p - box.centre;
  const double c = std::cos(box.yaw_rad);
  const double s = std::sin(box.yaw_rad);
  return {c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z()};
}

// The face a surface point lies on: the largest coordinate relative to the half extent.
std::uint8_t face_of_point(const Box3& box, const Eigen::Vector3d& p_box) {
  const double hx = std::max(box.length_m * 0.5, 1e-6);
  const double hy = std::max(box.width_m * 0.5, 1e-6);
  const double hz = std::max(box.height_m * 0.5, 1e-6);
  const double u = std::abs(p_box.x()) / hx;
  const double v = std::abs(p_box.y()) / hy;
  const double w = std::abs(p_box.z()) / hz;
  if (u >= v && u >= w) return p_box.x() >= 0.0 ? kFaceFront : kFaceRear;
  if (v >= w) return p_box.y() >= 0.0 ? kFaceLeft : kFaceRight;
  return p_box.z() >= 0.0 ? kFaceTop : 0;  // the underside is not a reported face
}

// Where the actor's box was at a firing time before the reference time: moved back along its
// heading by speed * dt (constant velocity over one sweep, ~0.1 s).
Box3 box_at(const Box3& box_ref, double speed_mps, double dt_before_ref_s) {
  Box3 b = box_ref;
  const double back_m = speed_mps * dt_before_ref_s;
  b.centre.x() -= back_m * std::cos(box_ref.yaw_rad);
  b.centre.y() -= back_m * std::sin(box_ref.yaw_rad);
  return b;
}

}  // namespace

std::string faces_to_string(std::uint8_t faces) {
  static const char* kNames[] = {"front", "rear", "left", "right", "top"};
  std::string out;
  for (int i = 0; i < 5; ++i) {
    if (!(faces & (1u << i))) continue;
    if (!out.empty()) out += '|';
    out += kNames[i];
  }
  return out.empty() ? "none" : out;
}

Box3 actor_box_world(const ActorState& actor) {
  Box3 b;
  const Eigen::Vector3d up = actor.T_world_vehicle.linear().col(2);
  b.centre = actor.T_world_vehicle.translation() + 0.5 * actor.height_m * up;
  b.length_m = actor.length_m;
  b.width_m = actor.width_m;
  b.height_m = actor.height_m;
  b.yaw_rad = yaw_of(actor.T_world_vehicle);
  return b;
}

Box3 transform_box(const Pose& T_frame_world, const Box3& box) {
  Box3 b = box;
  b.centre = T_frame_world * box.centre;
  const Eigen::Vector3d x_world(std::cos(box.yaw_rad), std::sin(box.yaw_rad), 0.0);
  const Eigen::Vector3d x_frame = T_frame_world.linear() * x_world;
  b.yaw_rad = std::atan2(x_frame.y(), x_frame.x());
  return b;
}

std::uint8_t visible_faces(const Box3& box, const Eigen::Vector3d& viewpoint_m) {
  const Eigen::Vector3d o = to_box_frame(box, viewpoint_m);
  std::uint8_t faces = 0;
  if (o.x() > 0.5 * box.length_m) faces |= kFaceFront;
  if (o.x() < -0.5 * box.length_m) faces |= kFaceRear;
  if (o.y() > 0.5 * box.width_m) faces |= kFaceLeft;
  if (o.y() < -0.5 * box.width_m) faces |= kFaceRight;
  if (o.z() > 0.5 * box.height_m) faces |= kFaceTop;
  return faces;
}

FrameGroundTruth compute_ground_truth(const LidarFrame& frame,
                                      const std::vector<ActorState>& actors_at_ref_time,
                                      std::uint32_t ego_actor_id) {
  FrameGroundTruth gt;
  gt.frame_index = frame.index;
  gt.t_s = frame.t_end_s;
  const Pose T_sensor_world = frame.T_world_sensor_end.inverse();
  const Eigen::Vector3d sensor_world = frame.T_world_sensor_end.translation();
  std::unordered_map<std::uint32_t, std::size_t> row_of_actor;
  std::vector<double> speeds_mps;
  for (const ActorState& a : actors_at_ref_time) {
    if (a.actor_id == ego_actor_id) continue;
    ActorGroundTruth row;
    row.actor_id = a.actor_id;
    row.name = a.name;
    row.cls = a.cls;
    row.box_world = actor_box_world(a);
    row.box_sensor = transform_box(T_sensor_world, row.box_world);
    row.distance_m = row.box_sensor.centre.head<2>().norm();
    row.bearing_rad = std::atan2(row.box_sensor.centre.y(), row.box_sensor.centre.x());
    row.visible_faces = visible_faces(row.box_world, sensor_world);
    row_of_actor[a.actor_id] = gt.actors.size();
    gt.actors.push_back(std::move(row));
    speeds_mps.push_back(a.speed_mps);
  }
  const double sweep_s = frame.t_end_s - frame.t_start_s;
  for (const LidarPoint& p : frame.points) {
    if (p.actor_id == 0) continue;
    const auto it = row_of_actor.find(p.actor_id);
    if (it == row_of_actor.end()) continue;
    ActorGroundTruth& row = gt.actors[it->second];
    ++row.n_points;
    const double alpha = sweep_s > 0.0 ? std::clamp(p.time_s / sweep_s, 0.0, 1.0) : 1.0;
    const Pose T_world_sensor_t =
        interpolate(frame.T_world_sensor_start, frame.T_world_sensor_end, alpha);
    const Eigen::Vector3d p_world = T_world_sensor_t * Eigen::Vector3d(p.x, p.y, p.z);
    const Box3 box_t = box_at(row.box_world, speeds_mps[it->second], (1.0 - alpha) * sweep_s);
    row.hit_faces |= face_of_point(box_t, to_box_frame(box_t, p_world));
  }
  return gt;
}

GtCsvWriter::GtCsvWriter(const std::filesystem::path& path)
    : out_(std::make_unique<AtomicOfstream>(path)) {
  out_->stream() << header() << '\n';
}

const char* GtCsvWriter::header() {
  return "frame,t_s,actor_id,name,class,world_x_m,world_y_m,world_z_m,length_m,width_m,"
         "height_m,world_yaw_rad,sensor_x_m,sensor_y_m,sensor_z_m,sensor_yaw_rad,distance_m,"
         "bearing_rad,n_points,visible_faces,hit_faces";
}

void GtCsvWriter::append(const FrameGroundTruth& frame) {
  char buf[512];
  for (const ActorGroundTruth& r : frame.actors) {
    const Box3& w = r.box_world;
    const Box3& s = r.box_sensor;
    std::snprintf(buf, sizeof(buf),
                  "%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.6f,%.4f,%.4f,%.4f,%.6f,%.4f,%.6f,%zu,",
                  w.centre.x(), w.centre.y(), w.centre.z(), w.length_m, w.width_m, w.height_m,
                  w.yaw_rad, s.centre.x(), s.centre.y(), s.centre.z(), s.yaw_rad, r.distance_m,
                  r.bearing_rad, r.n_points);
    out_->stream() << frame.frame_index << ',' << std::to_string(frame.t_s) << ',' << r.actor_id
                   << ',' << csv_field(r.name) << ',' << to_string(r.cls) << ',' << buf
                   << faces_to_string(r.visible_faces) << ',' << faces_to_string(r.hit_faces)
                   << '\n';
  }
}

void GtCsvWriter::commit() { out_->commit(); }

}  // namespace lb
