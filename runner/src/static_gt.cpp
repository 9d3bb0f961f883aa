#include "static_gt.hpp"

#include <cstdio>
#include <lb/eval/ground_truth.hpp>
#include <map>

namespace lb {
namespace {

// Fixed-precision rows, so the same run gives byte-identical files (as runner.cpp's CsvFile).
template <class... A>
void write_row(AtomicOfstream& out, const char* fmt, A... args) {
  char buf[256];
  const int n = std::snprintf(buf, sizeof buf, fmt, args...);
  out.stream().write(buf, n);
}

}  // namespace

StaticGtWriter::StaticGtWriter(const std::vector<StaticObject>& objects,
                               const std::filesystem::path& dir, bool write_files)
    : objects_(objects) {
  if (!write_files) return;
  boxes_ = std::make_unique<AtomicOfstream>(dir / "gt_static.csv");
  frames_ = std::make_unique<AtomicOfstream>(dir / "gt_static_frames.csv");
  boxes_->stream() << "object_id,class,x_m,y_m,z_m,length_m,width_m,height_m,yaw_rad\n";
  frames_->stream() << "frame,t_s,object_id,n_points\n";
  for (const StaticObject& o : objects) {
    const Box3& b = o.box_world;
    write_row(*boxes_, "%u,%s,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.5f\n", o.id, to_string(o.cls),
              b.centre.x(), b.centre.y(), b.centre.z(), b.length_m, b.width_m, b.height_m,
              b.yaw_rad);
  }
}

std::vector<eval::StaticGt> StaticGtWriter::visible(const LidarFrame& frame) {
  std::map<std::uint32_t, std::size_t> hits;
  for (const LidarPoint& p : frame.points)
    if (p.object_id != 0 && p.object_id <= objects_.size()) ++hits[p.object_id];
  const Pose T_sensor_world = frame.T_world_sensor_end.inverse();
  std::vector<eval::StaticGt> out;
  for (const auto& [id, n] : hits) {
    const StaticObject& o = objects_[id - 1];  // ids are 1.. in order
    out.push_back({id, to_string(o.cls), transform_box(T_sensor_world, o.box_world), n});
    if (frames_)
      write_row(*frames_, "%llu,%.6f,%u,%zu\n", static_cast<unsigned long long>(frame.index),
                frame.t_end_s, id, n);
  }
  return out;
}

void StaticGtWriter::commit() {
  if (boxes_) boxes_->commit();
  if (frames_) frames_->commit();
}

}  // namespace lb
