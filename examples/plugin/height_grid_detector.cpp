// An example detector plugin (docs/scenario_ci.md): keeps the points between two heights above
// the ground, bins them into a square grid on the ground plane and returns one axis-aligned
// box per 8-connected group of occupied cells. It needs only the lidarbench headers.
//
// Build: the `lb_example_plugin` target (examples/plugin/CMakeLists.txt) ->
// lib/liblb_example_plugin.so Use:   detectors: [{plugin: build/lib/liblb_example_plugin.so, name:
// height_grid,
//                     params: {cell_m: 0.4, min_height_m: 0.3}}]
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <lb/detectors/plugin.hpp>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

namespace {

using CellKey = std::uint64_t;
using CellMap = std::unordered_map<CellKey, std::vector<std::uint32_t>>;

struct HeightGridConfig {
  double cell_m = 0.4;        // [m] grid cell edge
  double min_height_m = 0.3;  // [m] above the ground under the sensor; lower points are ground
  double max_height_m = 3.0;  // [m] above the ground; higher points (bridges, signs) ignored
  double min_range_m = 2.0;   // [m] horizontal; closer points are the ego itself
  double max_range_m = 50.0;  // [m] horizontal
  int min_points = 5;         // [points] smaller groups are noise
};

double read_number(const lb::DetectorParams& p, const std::string& key, double def) {
  const auto it = p.find(key);
  if (it == p.end()) return def;
  try {
    std::size_t used = 0;
    const double v = std::stod(it->second, &used);
    if (used != it->second.size()) throw std::invalid_argument("");
    return v;
  } catch (const std::exception&) {
    throw std::invalid_argument(key + ": not a number ('" + it->second + "')");
  }
}

HeightGridConfig read_config(const lb::DetectorParams& p) {
  static const char* kKeys[] = {"cell_m",      "min_height_m", "max_height_m",
                                "min_range_m", "max_range_m",  "min_points"};
  for (const auto& [key, value] : p)
    if (std::find(std::begin(kKeys), std::end(kKeys), key) == std::end(kKeys))
      throw std::invalid_argument(key + ": unknown parameter");
  HeightGridConfig c;
  c.cell_m = read_number(p, "cell_m", c.cell_m);
  c.min_height_m = read_number(p, "min_height_m", c.min_height_m);
  c.max_height_m = read_number(p, "max_height_m", c.max_height_m);
  c.min_range_m = read_number(p, "min_range_m", c.min_range_m);
  c.max_range_m = read_number(p, "max_range_m", c.max_range_m);
  c.min_points = static_cast<int>(read_number(p, "min_points", c.min_points));
  if (!(c.cell_m > 0)) throw std::invalid_argument("cell_m: must be positive");
  if (!(c.max_height_m > c.min_height_m))
    throw std::invalid_argument("max_height_m: must exceed min_height_m");
  if (!(c.max_range_m > c.min_range_m))
    throw std::invalid_argument("max_range_m: must exceed min_range_m");
  if (c.min_points < 1) throw std::invalid_argument("min_points: must be at least 1");
  return c;
}

// Running extent of one group of cells.
struct Extent {
  double x_min = 1e9, x_max = -1e9, y_min = 1e9, y_max = -1e9, z_min = 1e9, z_max = -1e9;
  std::vector<std::uint32_t> points;
  void add(const lb::LidarPoint& p, std::uint32_t i) {
    x_min = std::min<double>(x_min, p.x);
    x_max = std::max<double>(x_max, p.x);
    y_min = std::min<double>(y_min, p.y);
    y_max = std::max<double>(y_max, p.y);
    z_min = std::min<double>(z_min, p.z);
    z_max = std::max<double>(z_max, p.z);
    points.push_back(i);
  }
};

class HeightGridDetector : public lb::Detector {
 public:
  explicit HeightGridDetector(const lb::DetectorParams& params) : cfg_(read_config(params)) {}

  lb::DetectionResult detect(const lb::LidarFrame& frame) override {
    // Flat ground under the sensor: z = -mount height in the sensor frame.
    const double ground_z = -frame.mount.height_above_ground_m;
    CellMap cells;
    for (std::uint32_t i = 0; i < frame.points.size(); ++i) {
      const lb::LidarPoint& p = frame.points[i];
      const double r = std::hypot(p.x, p.y), h = p.z - ground_z;
      if (r < cfg_.min_range_m || r > cfg_.max_range_m) continue;
      if (h < cfg_.min_height_m || h > cfg_.max_height_m) continue;
      cells[key(cell_of(p.x), cell_of(p.y))].push_back(i);
    }
    lb::DetectionResult out;
    std::unordered_map<CellKey, bool> seen;
    for (const auto& [k, pts] : cells) {
      if (seen[k]) continue;
      const Extent e = flood(k, cells, seen, frame);
      if (static_cast<int>(e.points.size()) < cfg_.min_points) continue;
      lb::Obstacle o;
      o.id = static_cast<int>(out.obstacles.size());
      o.centre = {(e.x_min + e.x_max) / 2, (e.y_min + e.y_max) / 2, (ground_z + e.z_max) / 2};
      o.length_m = e.x_max - e.x_min;  // the points' extent: no padding by the cell size
      o.width_m = e.y_max - e.y_min;
      o.height_m = e.z_max - ground_z;
      o.point_indices = e.points;
      out.obstacles.push_back(std::move(o));
    }
    return out;
  }
  std::string name() const override { return "height_grid"; }
  // Each frame on its own (no tracker): a resumed run need not replay it.
  bool carries_state() const override { return false; }

 private:
  std::int32_t cell_of(double v) const {
    return static_cast<std::int32_t>(std::floor(v / cfg_.cell_m));
  }
  // Both cell indices packed into one key (32 bits each, two's complement).
  static CellKey key(std::int32_t ix, std::int32_t iy) {
    return (static_cast<CellKey>(static_cast<std::uint32_t>(ix)) << 32) |
           static_cast<std::uint32_t>(iy);
  }

  // Collects the 8-connected group of occupied cells containing `start`.
  Extent flood(CellKey start, const CellMap& cells, std::unordered_map<CellKey, bool>& seen,
               const lb::LidarFrame& frame) const {
    Extent e;
    std::vector<CellKey> stack{start};
    seen[start] = true;
    while (!stack.empty()) {
      const CellKey k = stack.back();
      stack.pop_back();
      for (std::uint32_t i : cells.at(k)) e.add(frame.points[i], i);
      const auto ix = static_cast<std::int32_t>(k >> 32);
      const auto iy = static_cast<std::int32_t>(k & 0xffffffffu);
      for (std::int32_t dx = -1; dx <= 1; ++dx)
        for (std::int32_t dy = -1; dy <= 1; ++dy) {
          const CellKey n = key(ix + dx, iy + dy);
          if (!cells.count(n) || seen[n]) continue;
          seen[n] = true;
          stack.push_back(n);
        }
    }
    return e;
  }

  HeightGridConfig cfg_;
};

}  // namespace

LB_DEFINE_DETECTOR_PLUGIN(HeightGridDetector)
