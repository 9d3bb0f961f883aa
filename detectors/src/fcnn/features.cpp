#include <cmath>
#include <lb/core/limits.hpp>
#include <lb/detectors/fcnn_features.hpp>
#include <stdexcept>
#include <string>

namespace lb {

const char* to_string(FcnnVariant v) { return v == FcnnVariant::kFull ? "full" : "compact"; }

void validate(const FcnnGridConfig& grid) {
  if (grid.cells <= 0 || grid.cells % 32 != 0)
    throw std::invalid_argument("grid: " + std::to_string(grid.cells) +
                                " cells is not a positive multiple of 32 (the network's stride)");
  if (!(grid.range_m > 0)) throw std::invalid_argument("range_m: must be > 0");
  if (!(grid.max_z_m > grid.min_z_m)) throw std::invalid_argument("max_z_m: must exceed min_z_m");
  if (grid.channels != 6 && grid.channels != 8)
    throw std::invalid_argument("channels: must be 6 or 8, not " + std::to_string(grid.channels));
  // OpenCV keeps every layer's output: the full network's activations sum to about 175 floats
  // per input cell (60 at full resolution, 72 at 1/2, 28 at 1/4, 14 below; the compact model
  // half), 700 bytes. cells^2 x 700 B within one buffer's budget: at most 1751 cells a side.
  constexpr double kActivationBytesPerCell = 700.0;
  const double bytes = double(grid.cells) * double(grid.cells) * kActivationBytesPerCell;
  if (bytes > double(kBufferBudgetBytes))
    throw std::invalid_argument(
        "grid: " + std::to_string(grid.cells) + " cells a side need " +
        std::to_string(static_cast<long long>(bytes / double(1 << 20))) +
        " MiB of network activations, over the " + std::to_string(kBufferBudgetBytes >> 20) +
        " MiB budget of one buffer (at most " +
        std::to_string(static_cast<int>(std::sqrt(kBufferBudgetBytes / kActivationBytesPerCell)) /
                       32 * 32) +
        ")");
}

std::optional<GridCell> fcnn_cell_of(double x_m, double y_m, const FcnnGridConfig& grid) {
  // Apollo's F2I(val, ori, scale) = floor((ori - val) * scale): row follows -x, column -y.
  const double inv_res = grid.cells_per_m();
  const double row = std::floor((grid.range_m - x_m) * inv_res);
  const double col = std::floor((grid.range_m - y_m) * inv_res);
  if (!(row >= 0 && row < grid.cells && col >= 0 && col < grid.cells)) return std::nullopt;
  return GridCell{static_cast<int>(row), static_cast<int>(col)};
}

Eigen::Vector2d fcnn_cell_centre(int row, int col, const FcnnGridConfig& grid) {
  const double res = grid.cell_m();
  return {grid.range_m - (row + 0.5) * res, grid.range_m - (col + 0.5) * res};
}

namespace {

struct ChannelLayout {
  int max_h, mean_h, log_count, top_i, mean_i, nonempty, direction, distance;
};

ChannelLayout layout_for(int channels) {
  if (channels == 8)
    return {kF8MaxHeight,     kF8MeanHeight, kF8LogCount,  kF8TopIntensity,
            kF8MeanIntensity, kF8NonEmpty,   kF8Direction, kF8Distance};
  return {kF6MaxHeight,     kF6MeanHeight, kF6LogCount, kF6TopIntensity,
          kF6MeanIntensity, kF6NonEmpty,   -1,          -1};
}

// The constant channels of the 8-channel layout depend only on the cell centre.
void fill_constant_channels(FcnnFeatures& f, const ChannelLayout& ch, const FcnnGridConfig& grid) {
  if (ch.direction < 0) return;
  const std::size_t plane = static_cast<std::size_t>(f.rows) * f.cols;
  for (int r = 0; r < f.rows; ++r) {
    for (int c = 0; c < f.cols; ++c) {
      const Eigen::Vector2d centre = fcnn_cell_centre(r, c, grid);
      const std::size_t i = static_cast<std::size_t>(r) * f.cols + c;
      f.data[ch.direction * plane + i] =
          static_cast<float>(std::atan2(centre.y(), centre.x()) / (2.0 * M_PI));
      f.data[ch.distance * plane + i] =
          static_cast<float>(std::hypot(centre.x(), centre.y()) / 60.0 - 0.5);
    }
  }
}

}  // namespace

FcnnFeatures fcnn_features(const std::vector<LidarPoint>& points, const FcnnGridConfig& grid) {
  FcnnFeatures f;
  fcnn_features(points, grid, f);
  return f;
}

void fcnn_features(const std::vector<LidarPoint>& points, const FcnnGridConfig& grid,
                   FcnnFeatures& f) {
  validate(grid);
  f.channels = grid.channels;
  f.rows = f.cols = grid.cells;
  const std::size_t plane = static_cast<std::size_t>(f.rows) * f.cols;
  f.data.assign(plane * f.channels, 0.0f);
  f.point_cell.assign(points.size(), -1);
  f.cell_point_count.assign(plane, 0);
  const ChannelLayout ch = layout_for(grid.channels);
  float* max_h = f.data.data() + ch.max_h * plane;
  float* mean_h = f.data.data() + ch.mean_h * plane;
  float* top_i = f.data.data() + ch.top_i * plane;
  float* mean_i = f.data.data() + ch.mean_i * plane;
  for (std::size_t p = 0; p < points.size(); ++p) {
    const LidarPoint& pt = points[p];
    if (!(pt.z >= grid.min_z_m && pt.z <= grid.max_z_m)) continue;
    const auto cell = fcnn_cell_of(pt.x, pt.y, grid);
    if (!cell) continue;
    const int i = cell->row * f.cols + cell->col;
    f.point_cell[p] = i;
    // The highest point sets max height and top intensity; the first point of a cell always does.
    if (f.cell_point_count[i] == 0 || pt.z > max_h[i]) {
      max_h[i] = pt.z;
      top_i[i] = pt.intensity / 255.0f;
    }
    mean_h[i] += pt.z;
    mean_i[i] += pt.intensity / 255.0f;
    ++f.cell_point_count[i];
  }
  float* log_count = f.data.data() + ch.log_count * plane;
  float* nonempty = f.data.data() + ch.nonempty * plane;
  for (std::size_t i = 0; i < plane; ++i) {
    const int n = f.cell_point_count[i];
    if (n == 0) continue;  // empty cells stay 0 in every per-point channel
    mean_h[i] /= static_cast<float>(n);
    mean_i[i] /= static_cast<float>(n);
    log_count[i] = static_cast<float>(std::log1p(static_cast<double>(n)));
    nonempty[i] = 1.0f;
  }
  fill_constant_channels(f, ch, grid);
}

}  // namespace lb
