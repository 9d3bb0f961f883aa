// The dataset's virtual camera: 2D boxes, truncation, ray visibility, occlusion and difficulty
// levels, placeholder images (docs/dataset.md, "Labels").
#include <algorithm>
#include <array>
#include <cmath>
#include <lb/core/error.hpp>
#include <lb/dataset/dataset.hpp>
#include <lb/sim/ray_scene.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

namespace lb {
namespace {

Eigen::Vector2d project(const Eigen::Vector3d& p_cam) {
  return {kCameraFocalPx * p_cam.x() / p_cam.z() + kCameraCxPx,
          kCameraFocalPx * p_cam.y() / p_cam.z() + kCameraCyPx};
}

// The 8 corners in the camera frame; corner i has +x/2 at bit 0, +y/2 at bit 1, +z/2 at bit 2.
std::array<Eigen::Vector3d, 8> camera_corners(const Box3& b) {
  const Pose T_cv = T_cam_velo_dataset();
  const Eigen::Matrix3d R = Eigen::AngleAxisd(b.yaw_rad, Eigen::Vector3d::UnitZ()).matrix();
  std::array<Eigen::Vector3d, 8> out;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d half((i & 1 ? 0.5 : -0.5) * b.length_m, (i & 2 ? 0.5 : -0.5) * b.width_m,
                               (i & 4 ? 0.5 : -0.5) * b.height_m);
    out[i] = T_cv * (b.centre + R * half);
  }
  return out;
}

// Ray parameter interval [t_in, t_out] of a sensor-frame ray from the origin through the box
// grown by `margin` on every side; false when the ray misses it.
bool ray_box_interval(const Box3& b, const Eigen::Vector3d& dir, double margin, double& t_in,
                      double& t_out) {
  const Eigen::Matrix3d Rt =
      Eigen::AngleAxisd(b.yaw_rad, Eigen::Vector3d::UnitZ()).matrix().transpose();
  const Eigen::Vector3d o = Rt * -b.centre, d = Rt * dir;
  const Eigen::Vector3d half(b.length_m / 2 + margin, b.width_m / 2 + margin,
                             b.height_m / 2 + margin);
  t_in = 0.0;
  t_out = 1e30;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-12) {
      if (std::abs(o[k]) > half[k]) return false;
      continue;
    }
    double t0 = (-half[k] - o[k]) / d[k], t1 = (half[k] - o[k]) / d[k];
    if (t0 > t1) std::swap(t0, t1);
    t_in = std::max(t_in, t0);
    t_out = std::min(t_out, t1);
  }
  return t_in <= t_out;
}

enum class RayFate { kMisses, kVisible, kOccluded };

// Follows one ray through the scene up to the box's far side: the first hit on the actor makes
// it visible, or occluded when something else was hit first; anything else misses the actor.
RayFate follow_ray(const RayScene& scene, const Eigen::Vector3d& origin_w,
                   const Eigen::Vector3d& dir_w, double t_out, std::uint32_t actor_id, float time) {
  constexpr double kStepM = 0.01;  // past a hit before casting on (float origins far from 0)
  constexpr int kMaxHits = 32;     // surfaces crossed before giving up (thin shells come in pairs)
  double t = 0.0;
  bool blocked = false;
  for (int n = 0; n < kMaxHits && t < t_out; ++n) {
    const auto hit = scene.cast(origin_w + t * dir_w, dir_w, t_out - t, time);
    if (!hit) return RayFate::kMisses;
    if (hit->label.actor_id == actor_id) return blocked ? RayFate::kOccluded : RayFate::kVisible;
    blocked = true;
    t += hit->range_m + kStepM;
  }
  return RayFate::kMisses;
}

}  // namespace

std::optional<ImageBox> project_box_to_image(const Box3& box_sensor) {
  const auto c = camera_corners(box_sensor);
  double u0 = 1e30, v0 = 1e30, u1 = -1e30, v1 = -1e30;
  bool any = false;
  auto add = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector2d uv = project(p);
    u0 = std::min(u0, uv.x()), u1 = std::max(u1, uv.x());
    v0 = std::min(v0, uv.y()), v1 = std::max(v1, uv.y());
    any = true;
  };
  // The part of the box in front of the near plane is a convex solid whose vertices are the
  // corners in front plus the points where edges cross the plane.
  for (int i = 0; i < 8; ++i) {
    if (c[i].z() >= kCameraNearM) add(c[i]);
    for (int bit : {1, 2, 4}) {
      if (i & bit) continue;
      const Eigen::Vector3d &a = c[i], &b = c[i | bit];
      if ((a.z() < kCameraNearM) == (b.z() < kCameraNearM)) continue;
      add(a + (b - a) * ((kCameraNearM - a.z()) / (b.z() - a.z())));
    }
  }
  if (!any) return std::nullopt;
  ImageBox box;
  box.left = std::max(u0, 0.0);
  box.top = std::max(v0, 0.0);
  box.right = std::min(u1, kImageWidthPx - 1.0);
  box.bottom = std::min(v1, kImageHeightPx - 1.0);
  if (box.right <= box.left || box.bottom <= box.top) return std::nullopt;
  const double full = (u1 - u0) * (v1 - v0);
  const double inside = (box.right - box.left) * (box.bottom - box.top);
  box.truncated = std::clamp(1.0 - inside / full, 0.0, 1.0);
  return box;
}

double camera_visibility(const RayScene& scene, const Pose& T_world_sensor, const Box3& box_sensor,
                         std::uint32_t actor_id, const ImageBox& box, int rays_per_side,
                         float time) {
  constexpr double kMarginM = 0.05;  // meshes touch their box: a ray grazing it still counts
  const Eigen::Matrix3d R_vc = T_cam_velo_dataset().linear().transpose();
  const Eigen::Vector3d origin_w = T_world_sensor.translation();
  int visible = 0, reached = 0;
  for (int i = 0; i < rays_per_side; ++i)
    for (int j = 0; j < rays_per_side; ++j) {
      const double u = box.left + (i + 0.5) * (box.right - box.left) / rays_per_side;
      const double v = box.top + (j + 0.5) * (box.bottom - box.top) / rays_per_side;
      const Eigen::Vector3d d_cam((u - kCameraCxPx) / kCameraFocalPx,
                                  (v - kCameraCyPx) / kCameraFocalPx, 1.0);
      const Eigen::Vector3d d_s = (R_vc * d_cam).normalized();
      double t_in = 0, t_out = 0;
      if (!ray_box_interval(box_sensor, d_s, kMarginM, t_in, t_out)) continue;
      const RayFate f =
          follow_ray(scene, origin_w, T_world_sensor.linear() * d_s, t_out, actor_id, time);
      reached += f != RayFate::kMisses;
      visible += f == RayFate::kVisible;
    }
  return reached == 0 ? -1.0 : static_cast<double>(visible) / reached;
}

std::vector<double> camera_visible_fractions(const FrameGroundTruth& gt, const RayScene& scene,
                                             const Pose& T_world_sensor, int rays_per_side,
                                             float time) {
  std::vector<double> out(gt.actors.size(), -1.0);
  for (std::size_t i = 0; i < gt.actors.size(); ++i) {
    const ActorGroundTruth& a = gt.actors[i];
    if (a.n_points == 0) continue;
    if (const auto image = project_box_to_image(a.box_sensor))
      out[i] = camera_visibility(scene, T_world_sensor, a.box_sensor, a.actor_id, *image,
                                 rays_per_side, time);
  }
  return out;
}

int occlusion_level(double visible_fraction, const DatasetCameraConfig& camera) {
  if (visible_fraction < 0) return 3;
  if (visible_fraction >= camera.fully_visible_min) return 0;
  if (visible_fraction >= camera.partly_visible_min) return 1;
  return 2;
}

int kitti_difficulty(double bbox_height_px, int occluded, double truncated) {
  // The devkit's evaluate_object.cpp: MIN_HEIGHT, MAX_OCCLUSION, MAX_TRUNCATION per level.
  constexpr double kMinHeight[3] = {40, 25, 25}, kMaxTruncation[3] = {0.15, 0.30, 0.50};
  constexpr int kMaxOcclusion[3] = {0, 1, 2};
  for (int level = 0; level < 3; ++level)
    if (bbox_height_px >= kMinHeight[level] && occluded <= kMaxOcclusion[level] &&
        truncated <= kMaxTruncation[level])
      return level;
  return -1;
}

std::string placeholder_png_bytes() {
  const cv::Mat black = cv::Mat::zeros(kImageHeightPx, kImageWidthPx, CV_8UC3);
  std::vector<uchar> buf;
  if (!cv::imencode(".png", black, buf, {cv::IMWRITE_PNG_COMPRESSION, 9}))
    throw RuntimeError("dataset: OpenCV could not encode the placeholder PNG");
  return std::string(buf.begin(), buf.end());
}

}  // namespace lb
