// The one file of lidarbench's formats where PCL types appear: LidarFrame <-> PCD. (detectors/
// has its own adapter for PCL's algorithms.)
#include <pcl/PCLPointCloud2.h>
#include <pcl/common/io.h>
#include <pcl/console/print.h>
#include <pcl/io/pcd_io.h>

#include <cstring>
#include <lb/core/atomic_file.hpp>
#include <lb/core/error.hpp>
#include <lb/formats/cloud_io.hpp>
#include <limits>
#include <vector>

namespace lb {
namespace {

// Reads one value of any PCD field type as a double.
double field_value(const std::uint8_t* p, std::uint8_t datatype) {
  switch (datatype) {
    case pcl::PCLPointField::INT8: {
      std::int8_t v;
      std::memcpy(&v, p, 1);
      return v;
    }
    case pcl::PCLPointField::UINT8:
      return *p;
    case pcl::PCLPointField::INT16: {
      std::int16_t v;
      std::memcpy(&v, p, 2);
      return v;
    }
    case pcl::PCLPointField::UINT16: {
      std::uint16_t v;
      std::memcpy(&v, p, 2);
      return v;
    }
    case pcl::PCLPointField::INT32: {
      std::int32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case pcl::PCLPointField::UINT32: {
      std::uint32_t v;
      std::memcpy(&v, p, 4);
      return v;
    }
    case pcl::PCLPointField::FLOAT64: {
      double v;
      std::memcpy(&v, p, 8);
      return v;
    }
    default: {
      float v;
      std::memcpy(&v, p, 4);
      return v;
    }
  }
}

// A field value as an integer type: NaN and values below 0 give 0, values above the type's
// maximum the maximum: a plain cast of an out-of-range double (a float `ring` of 1e9) is
// undefined behaviour, UBSan's float-cast-overflow (docs/reliability.md).
template <class T>
T saturate(double v) {
  if (!(v > 0.0)) return 0;
  if (v >= double(std::numeric_limits<T>::max())) return std::numeric_limits<T>::max();
  return static_cast<T>(v);
}

// Bytes field_value() reads for a datatype.
std::uint32_t value_bytes(std::uint8_t datatype) {
  switch (datatype) {
    case pcl::PCLPointField::INT8:
    case pcl::PCLPointField::UINT8:
      return 1;
    case pcl::PCLPointField::INT16:
    case pcl::PCLPointField::UINT16:
      return 2;
    case pcl::PCLPointField::FLOAT64:
      return 8;
    default:
      return 4;
  }
}

const pcl::PCLPointField* find_field(const pcl::PCLPointCloud2& c, const char* name) {
  for (const auto& f : c.fields)
    if (f.name == name) return &f;
  return nullptr;
}

// One PCD field and how a point fills it.
struct FieldSpec {
  const char* name;
  std::uint8_t type;
  std::uint32_t size;  // [bytes]
  void (*put)(const LidarPoint& p, std::uint16_t laser_id, std::uint8_t* out);
};

template <class T>
void put_value(const T& v, std::uint8_t* out) {
  std::memcpy(out, &v, sizeof(T));
}

// Velodyne-driver names and types (PointXYZIRT: intensity float32 0..255, ring uint16, time
// float32 [s]), then the optional laser id and the simulator's ground-truth labels.
std::vector<FieldSpec> field_specs(const PcdFields& fields) {
  using PF = pcl::PCLPointField;
  std::vector<FieldSpec> specs = {
      {"x", PF::FLOAT32, 4, [](const LidarPoint& p, auto, auto* o) { put_value(p.x, o); }},
      {"y", PF::FLOAT32, 4, [](const LidarPoint& p, auto, auto* o) { put_value(p.y, o); }},
      {"z", PF::FLOAT32, 4, [](const LidarPoint& p, auto, auto* o) { put_value(p.z, o); }},
      {"intensity", PF::FLOAT32, 4,
       [](const LidarPoint& p, auto, auto* o) { put_value(p.intensity, o); }},
      {"ring", PF::UINT16, 2, [](const LidarPoint& p, auto, auto* o) { put_value(p.ring, o); }},
      {"time", PF::FLOAT32, 4, [](const LidarPoint& p, auto, auto* o) { put_value(p.time_s, o); }}};
  if (!fields.laser_of_ring.empty())
    specs.push_back({"laser_id", PF::UINT16, 2,
                     [](const LidarPoint&, std::uint16_t id, auto* o) { put_value(id, o); }});
  if (fields.ground_truth) {
    specs.push_back({"actor_id", PF::UINT32, 4,
                     [](const LidarPoint& p, auto, auto* o) { put_value(p.actor_id, o); }});
    specs.push_back({"material", PF::UINT8, 1,
                     [](const LidarPoint& p, auto, auto* o) { put_value(p.material, o); }});
    specs.push_back({"object_id", PF::UINT32, 4,
                     [](const LidarPoint& p, auto, auto* o) { put_value(p.object_id, o); }});
  }
  return specs;
}

pcl::PCLPointCloud2 to_blob(const LidarFrame& frame, const PcdFields& fields) {
  pcl::PCLPointCloud2 blob;
  const std::vector<FieldSpec> specs = field_specs(fields);
  std::uint32_t offset = 0;
  for (const FieldSpec& f : specs) {
    pcl::PCLPointField pf;
    pf.name = f.name;
    pf.offset = offset;
    pf.datatype = f.type;
    pf.count = 1;
    blob.fields.push_back(pf);
    offset += f.size;
  }
  blob.point_step = offset;
  blob.width = static_cast<std::uint32_t>(frame.points.size());
  blob.height = 1;
  blob.row_step = blob.point_step * blob.width;
  blob.is_dense = true;
  blob.data.resize(blob.row_step);
  std::uint8_t* out = blob.data.data();
  for (const LidarPoint& p : frame.points) {
    const std::uint16_t laser_id =
        p.ring < fields.laser_of_ring.size() ? fields.laser_of_ring[p.ring] : std::uint16_t(0);
    for (std::size_t i = 0; i < specs.size(); ++i)
      specs[i].put(p, laser_id, out + blob.fields[i].offset);
    out += blob.point_step;
  }
  return blob;
}

// PCL's own reading of the header, checked before it reads the body: its fields must lay out
// the point it sizes (offsets the running sum of count x type size, point_step their total).
// Each divergence between check_pcd_header's model and PCL's parser that pcd_fuzz found broke
// this (the fields lost at a line of blanks, a SIZE line after DATA), so it guards against the
// ones not found yet.
void check_pcl_header(pcl::PCDReader& reader, const std::filesystem::path& path) {
  pcl::PCLPointCloud2 header;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0, data_type = 0;
  unsigned int data_idx = 0;
  bool ok = false;
  try {  // std::length_error and the like, as from read() below
    ok = reader.readHeader(path.string(), header, origin, orientation, version, data_type,
                           data_idx) >= 0;
  } catch (const std::exception&) {
  }
  if (!ok || header.fields.empty() || data_idx == 0)
    throw ConfigError(path.string(), 0, "", "not a readable PCD file (bad header)");
  std::uint64_t offset = 0;
  for (const pcl::PCLPointField& f : header.fields) {
    // `SIZE 2` with `TYPE F` is no type (size 0) and leaves the float read 2 bytes short.
    const int size = pcl::getFieldSize(f.datatype);
    if (size == 0 || f.count < 1 || f.offset != offset)
      throw ConfigError(path.string(), 0, "SIZE",
                        "field '" + f.name +
                            "': its SIZE, TYPE and COUNT are no PCD type (bad "
                            "PCD header)");
    offset += std::uint64_t(size) * f.count;
  }
  if (offset != header.point_step)
    throw ConfigError(path.string(), 0, "SIZE",
                      "PCL reads the header as another point layout (bad PCD header)");
}

}  // namespace

void write_pcd(const LidarFrame& frame, const std::filesystem::path& path,
               const PcdFields& fields) {
  const pcl::PCLPointCloud2 blob = to_blob(frame, fields);
  pcl::PCDWriter writer;
  const std::string header =
      writer.generateHeaderBinary(blob, Eigen::Vector4f::Zero(), Eigen::Quaternionf::Identity());
  AtomicOfstream out(path, true);
  out.stream() << header << "DATA binary\n";
  out.stream().write(reinterpret_cast<const char*>(blob.data.data()),
                     static_cast<std::streamsize>(blob.data.size()));
  out.commit();
}

LidarFrame read_pcd(const std::filesystem::path& path) {
  if (!std::filesystem::is_regular_file(path))
    throw ConfigError(path.string(), 0, "", "no such point-cloud file");
  pcl::PCLPointCloud2 blob;
  pcl::PCDReader reader;
  // PCL prints its own error lines on stderr; the ConfigError below is the one message.
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  // PCL's reader also throws standard exceptions on some bad headers (std::length_error from
  // a huge ASCII field count, found by pcd_fuzz): the same one-line error as a failed read.
  int read_status = -1;
  check_pcl_header(reader, path);
  try {
    read_status = reader.read(path.string(), blob);
  } catch (const std::exception&) {
    read_status = -1;
  }
  if (read_status < 0)
    throw ConfigError(path.string(), 0, "", "not a readable PCD file (bad header or data)");
  const pcl::PCLPointField* fx = find_field(blob, "x");
  const pcl::PCLPointField* fy = find_field(blob, "y");
  const pcl::PCLPointField* fz = find_field(blob, "z");
  if (!fx || !fy || !fz) throw ConfigError(path.string(), 0, "FIELDS", "no x, y and z fields");
  const pcl::PCLPointField* fi = find_field(blob, "intensity");
  const pcl::PCLPointField* fr = find_field(blob, "ring");
  const pcl::PCLPointField* ft = find_field(blob, "time");
  const pcl::PCLPointField* fa = find_field(blob, "actor_id");
  const pcl::PCLPointField* fm = find_field(blob, "material");
  const pcl::PCLPointField* fo = find_field(blob, "object_id");
  const std::size_t n = std::size_t(blob.width) * blob.height;
  // A header such as `SIZE 2` with `TYPE F` makes PCL lay out a 2-byte field that the float
  // read would overrun (heap-buffer-overflow found by pcd_fuzz, docs/reliability.md).
  for (const pcl::PCLPointField* f : {fx, fy, fz, fi, fr, ft, fa, fm, fo})
    if (f && std::uint64_t(f->offset) + value_bytes(f->datatype) > blob.point_step)
      throw ConfigError(path.string(), 0, "SIZE",
                        "field '" + f->name + "' is smaller than its TYPE (bad PCD header)");
  if (blob.data.size() < n * blob.point_step)
    throw ConfigError(path.string(), 0, "POINTS", "fewer data bytes than points");
  LidarFrame frame;
  frame.points.reserve(n);
  auto get = [&](const pcl::PCLPointField* f, const std::uint8_t* pt) {
    return f ? field_value(pt + f->offset, f->datatype) : 0.0;
  };
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* pt = blob.data.data() + i * blob.point_step;
    LidarPoint p;
    p.x = float(get(fx, pt));
    p.y = float(get(fy, pt));
    p.z = float(get(fz, pt));
    p.intensity = float(get(fi, pt));
    p.ring = saturate<std::uint16_t>(get(fr, pt));
    p.time_s = float(get(ft, pt));
    p.actor_id = saturate<std::uint32_t>(get(fa, pt));
    p.material = saturate<std::uint8_t>(get(fm, pt));
    p.object_id = saturate<std::uint32_t>(get(fo, pt));
    frame.points.push_back(p);
  }
  return frame;
}

}  // namespace lb
