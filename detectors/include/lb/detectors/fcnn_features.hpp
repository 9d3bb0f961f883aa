#pragma once
// Apollo's bird's-eye-view feature generator (cnnseg feature_generator.cc): per cell max height,
// mean height, log(1 + count), top intensity, mean intensity, non-empty, and optionally the cell
// centre's direction and distance.
#include <lb/core/types.hpp>
#include <lb/detectors/fcnn_config.hpp>
#include <optional>
#include <vector>

namespace lb {

// Channel indices of the 6-channel layout (velodyne16).
enum FcnnFeature6 : int {
  kF6MaxHeight = 0,
  kF6MeanHeight = 1,
  kF6LogCount = 2,
  kF6TopIntensity = 3,
  kF6MeanIntensity = 4,
  kF6NonEmpty = 5,
};
// Channel indices of the 8-channel layout (Apollo 2.x order).
enum FcnnFeature8 : int {
  kF8MaxHeight = 0,
  kF8MeanHeight = 1,
  kF8LogCount = 2,
  kF8Direction = 3,  // atan2(cy, cx) / (2 pi) of the cell centre
  kF8TopIntensity = 4,
  kF8MeanIntensity = 5,
  kF8Distance = 6,  // hypot(cx, cy) / 60 - 0.5 of the cell centre
  kF8NonEmpty = 7,
};

struct GridCell {
  int row = 0;
  int col = 0;
};

// The network input (channels x rows x cols, row-major, as a 1 x C x H x W blob) and where each
// point of the frame went.
struct FcnnFeatures {
  int channels = 0;
  int rows = 0;
  int cols = 0;
  std::vector<float> data;            // C * H * W
  std::vector<int> point_cell;        // per frame point: row * cols + col, or -1 when dropped
  std::vector<int> cell_point_count;  // H * W
  float at(int channel, int row, int col) const {
    return data[(static_cast<std::size_t>(channel) * rows + row) * cols + col];
  }
  int nonempty_channel() const { return channels - 1; }
};

// The cell holding (x, y) [m, sensor frame]: row = floor((R - x) W / 2R),
// col = floor((R - y) W / 2R); nullopt outside the grid.
std::optional<GridCell> fcnn_cell_of(double x_m, double y_m, const FcnnGridConfig& grid);

// Centre of a cell [m, sensor frame]: x = R - (row + 0.5) 2R / W, y = R - (col + 0.5) 2R / W.
Eigen::Vector2d fcnn_cell_centre(int row, int col, const FcnnGridConfig& grid);

// Builds the features; points with z outside [min_z, max_z] or outside the grid are dropped.
// Throws std::invalid_argument for a bad grid (cells not a positive multiple of 32, channels not
// 6 or 8, range or z limits not increasing).
FcnnFeatures fcnn_features(const std::vector<LidarPoint>& points, const FcnnGridConfig& grid);
// The same into `out`, whose storage is reused from frame to frame.
void fcnn_features(const std::vector<LidarPoint>& points, const FcnnGridConfig& grid,
                   FcnnFeatures& out);

void validate(const FcnnGridConfig& grid);

}  // namespace lb
