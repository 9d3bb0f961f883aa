// The dataset's KITTI text (in formats' kitti.hpp layouts), NumPy .npy bytes and the Apollo BEV
// targets (docs/dataset.md).
#include <cmath>
#include <cstring>
#include <lb/dataset/dataset.hpp>
#include <lb/detectors/fcnn_features.hpp>
#include <lb/formats/kitti_classes.hpp>
#include <stdexcept>

namespace lb {
namespace {

std::string npy_header(const char* descr, const std::vector<int>& shape, std::size_t n) {
  std::size_t count = 1;
  std::string dims;
  for (int d : shape) {
    if (d < 0) throw std::invalid_argument("npy: negative dimension");
    count *= static_cast<std::size_t>(d);
    dims += std::to_string(d) + ",";
  }
  if (shape.size() > 1) dims.pop_back();  // "(3,)" for 1-D, "(2, 3)" style otherwise
  if (count != n) throw std::invalid_argument("npy: shape does not match the data size");
  std::string dict =
      std::string("{'descr': '") + descr + "', 'fortran_order': False, 'shape': (" + dims + "), }";
  // NumPy format 1.0: magic, version, little-endian u16 header length; the header is padded with
  // spaces and ends in '\n' so that the data starts on a 64-byte boundary.
  const std::size_t prefix = 10;
  std::size_t total = prefix + dict.size() + 1;
  const std::size_t padded = (total + 63) / 64 * 64;
  dict.append(padded - total, ' ');
  dict += '\n';
  const std::size_t hlen = dict.size();
  std::string out("\x93NUMPY\x01\x00", 8);
  out += static_cast<char>(hlen & 0xff);
  out += static_cast<char>((hlen >> 8) & 0xff);
  return out + dict;
}

template <class T>
std::string npy_of(const char* descr, const std::vector<T>& data, const std::vector<int>& shape) {
  std::string out = npy_header(descr, shape, data.size());
  const std::size_t off = out.size();
  out.resize(off + data.size() * sizeof(T));
  if (!data.empty()) std::memcpy(&out[off], data.data(), data.size() * sizeof(T));
  return out;
}

}  // namespace

Pose T_cam_velo_dataset() {
  Pose T = Pose::Identity();
  T.linear() << 0, -1, 0, 0, 0, -1, 1, 0, 0;
  return T;
}

namespace {

// The object benchmark's keys, or the tracking benchmark's.
std::string calib_text(const SensorMount& mount, bool tracking) {
  Eigen::Matrix<double, 3, 4> P = Eigen::Matrix<double, 3, 4>::Zero();
  P(0, 0) = kCameraFocalPx;
  P(0, 2) = kCameraCxPx;
  P(1, 1) = kCameraFocalPx;
  P(1, 2) = kCameraCyPx;
  P(2, 2) = 1.0;
  KittiCalib calib;
  calib.T_cam_velo = T_cam_velo_dataset();
  // IMU = the vehicle frame (footprint centre on the ground), so Tr_imu_to_velo = T_sensor_vehicle.
  return format_kitti_calib(P, calib, mount.T_vehicle_sensor.inverse(),
                            tracking ? KittiBenchmark::kTracking : KittiBenchmark::kObject);
}

}  // namespace

std::string kitti_calib_text(const SensorMount& mount) { return calib_text(mount, false); }
std::string kitti_tracking_calib_text(const SensorMount& mount) { return calib_text(mount, true); }

std::vector<KittiObject> kitti_objects(const FrameGroundTruth& gt,
                                       const std::vector<SceneActor>& actors,
                                       const std::vector<double>& visible_fraction,
                                       const DatasetCameraConfig& camera) {
  std::vector<KittiObject> out;
  const Pose T_cv = T_cam_velo_dataset();
  for (std::size_t i = 0; i < gt.actors.size(); ++i) {
    const ActorGroundTruth& a = gt.actors[i];
    if (a.n_points == 0) continue;
    const std::optional<ImageBox> image = project_box_to_image(a.box_sensor);
    if (!image && !camera.labels_outside_camera) continue;
    std::string kind;  // "" (an actor missing from the list) throws in kitti_type_of_kind
    for (const SceneActor& s : actors)
      if (s.state.actor_id == a.actor_id) kind = s.kind;
    KittiObject o;
    o.type = kitti_type_of_kind(kind);
    o.actor_id = a.actor_id;
    if (image) {
      o.truncated = image->truncated;
      o.occluded =
          occlusion_level(i < visible_fraction.size() ? visible_fraction[i] : -1.0, camera);
      o.bbox[0] = image->left, o.bbox[1] = image->top;
      o.bbox[2] = image->right, o.bbox[3] = image->bottom;
    } else {
      o.truncated = 1.0;  // wholly outside the image; occlusion unknown (3), bbox 0 0 0 0
    }
    set_kitti_box(a.box_sensor, T_cv, o);
    out.push_back(o);
  }
  return out;
}

std::string npy_bytes(const std::vector<float>& data, const std::vector<int>& shape) {
  return npy_of("<f4", data, shape);
}
std::string npy_bytes(const std::vector<std::int32_t>& data, const std::vector<int>& shape) {
  return npy_of("<i4", data, shape);
}

std::vector<float> bev_targets(const FrameGroundTruth& gt, const std::vector<LidarPoint>& points,
                               const FcnnGridConfig& grid) {
  const int W = grid.cells;
  const std::size_t plane = static_cast<std::size_t>(W) * W;
  std::vector<float> t(kTargetChannels * plane, 0.0f);
  for (std::size_t i = 0; i < plane; ++i) t[4 * plane + i] = -1.0f;
  auto set_cell = [&](int row, int col, const ActorGroundTruth& a) {
    const std::size_t i = static_cast<std::size_t>(row) * W + col;
    const Box3& b = a.box_sensor;
    const Eigen::Vector2d c = fcnn_cell_centre(row, col, grid);
    t[0 * plane + i] = 1.0f;
    t[1 * plane + i] = static_cast<float>(-(b.centre.x() - c.x()));
    t[2 * plane + i] = static_cast<float>(-(b.centre.y() - c.y()));
    t[3 * plane + i] = 1.0f;
    t[4 * plane + i] = static_cast<float>(static_cast<int>(a.cls));
    t[5 * plane + i] = static_cast<float>(std::cos(2.0 * b.yaw_rad));
    t[6 * plane + i] = static_cast<float>(std::sin(2.0 * b.yaw_rad));
    t[7 * plane + i] = static_cast<float>(b.centre.z() + b.height_m / 2);
  };
  for (const ActorGroundTruth& a : gt.actors) {
    const Box3& b = a.box_sensor;
    // Cells whose centre lies inside the footprint (the box's bounding square bounds the scan).
    const double reach = 0.5 * std::hypot(b.length_m, b.width_m);
    const double k = grid.cells_per_m(), R = grid.range_m;
    const int r0 = static_cast<int>(std::floor((R - b.centre.x() - reach) * k));
    const int r1 = static_cast<int>(std::floor((R - b.centre.x() + reach) * k));
    const int c0 = static_cast<int>(std::floor((R - b.centre.y() - reach) * k));
    const int c1 = static_cast<int>(std::floor((R - b.centre.y() + reach) * k));
    const double cy = std::cos(b.yaw_rad), sy = std::sin(b.yaw_rad);
    for (int r = std::max(0, r0); r <= std::min(W - 1, r1); ++r)
      for (int c = std::max(0, c0); c <= std::min(W - 1, c1); ++c) {
        const Eigen::Vector2d d = fcnn_cell_centre(r, c, grid) - b.centre.head<2>();
        const double u = cy * d.x() + sy * d.y(), v = -sy * d.x() + cy * d.y();
        if (std::abs(u) <= b.length_m / 2 && std::abs(v) <= b.width_m / 2) set_cell(r, c, a);
      }
    // Cells of the actor's own returns (a footprint may miss a thin object's cells).
    for (const LidarPoint& p : points) {
      if (p.actor_id != a.actor_id) continue;
      const auto cell = fcnn_cell_of(p.x, p.y, grid);
      if (cell) set_cell(cell->row, cell->col, a);
    }
  }
  return t;
}

}  // namespace lb
