#pragma once
// Decoding of the network output and Apollo's Cluster2D (cnnseg cluster2d.h): union-find over
// the cells that point at object centres.
#include <array>
#include <lb/core/types.hpp>
#include <lb/detectors/fcnn_config.hpp>
#include <lb/detectors/fcnn_features.hpp>
#include <lb/detectors/fcnn_model.hpp>
#include <vector>

namespace lb {

// Channels of the decoded maps (the same order as the raw "deconv0" output).
enum FcnnChannel : int {
  kChObjectness = 0,   // sigmoid(logit) * non-empty
  kChOffsetRow = 1,    // [m] toward the object centre along +row (= -x)
  kChOffsetCol = 2,    // [m] toward the object centre along +col (= -y)
  kChConfidence = 3,   // sigmoid
  kChClass = 4,        // 5 sigmoids, ObjectClass order: unknown, small motor, big motor, ...
  kChHeadingCos = 9,   // cos 2 theta
  kChHeadingSin = 10,  // sin 2 theta
  kChHeight = 11,      // [m] obstacle height (sensor frame, like the features)
};
constexpr int kFcnnClasses = 5;

// Decoded per-cell outputs: 12 x rows x cols, channel-major.
struct FcnnMaps {
  int rows = 0;
  int cols = 0;
  std::vector<float> data;
  float at(int channel, int row, int col) const {
    return data[(static_cast<std::size_t>(channel) * rows + row) * cols + col];
  }
  float& at(int channel, int row, int col) {
    return data[(static_cast<std::size_t>(channel) * rows + row) * cols + col];
  }
};

// Zero maps of the given size (tests fill them by hand).
FcnnMaps make_fcnn_maps(int rows, int cols);

// Applies the sigmoids (objectness, confidence, classes) and the non-empty mask.
FcnnMaps decode_fcnn_output(const FcnnRawOutput& raw, const FcnnFeatures& features);
// Which cells decode_fcnn_output turns into probabilities.
enum class FcnnDecodeCells : std::uint8_t {
  kAll,       // every cell
  kNonEmpty,  // the confidence and class sigmoids only in cells with points, 0 elsewhere (where
              // the masked objectness is 0 anyway): all Cluster2D reads of them unless it may
              // take empty cells as objects (fcnn_decode_cells); a 16-beam 672-cell grid is
              // mostly empty cells, whose sigmoids were most of the decoding's time
};
// kNonEmpty unless Cluster2D can make an empty cell an object cell (use_all_grids with
// objectness_thresh <= 0), where it reads their confidence and classes.
FcnnDecodeCells fcnn_decode_cells(const Cluster2DConfig& config);
// The same into `out`, whose storage is reused from frame to frame. Objectness, offsets,
// heading and height are decoded in every cell whatever `cells` says.
void decode_fcnn_output(const FcnnRawOutput& raw, const FcnnFeatures& features, FcnnMaps& out,
                        FcnnDecodeCells cells = FcnnDecodeCells::kAll);

// Test-time mirrors (mirror.cpp). The features of the grid mirrored along its rows (x -> -x)
// and/or columns (y -> -y); only `data` is filled, which is all FcnnNet::forward reads.
FcnnFeatures mirror_features(const FcnnFeatures& features, bool mirror_rows, bool mirror_cols);
// A mirrored grid's raw output mapped back onto the unmirrored grid: cells mirrored again, the
// offset along each mirrored axis negated, sin 2 theta negated when exactly one axis is.
FcnnRawOutput unmirror_output(const FcnnRawOutput& out, bool mirror_rows, bool mirror_cols);
// Throws std::invalid_argument("mirror_passes: ...") unless passes is 1, 2 or 4.
void check_mirror_passes(int passes);
// The raw output averaged over `passes` (1, 2 or 4) networks runs: the grid as it is, then its
// row mirror, its column mirror and both. Throws std::invalid_argument for another count.
FcnnRawOutput forward_mirror_averaged(FcnnNet& net, const FcnnFeatures& features, int passes);

// One Cluster2D component that passed the filters.
struct FcnnCluster {
  std::vector<int> cells;                          // row * cols + col
  std::vector<std::uint32_t> point_indices;        // into the frame's points
  double score = 0.0;                              // mean confidence
  double height_m = 0.0;                           // mean height output
  std::array<double, kFcnnClasses> class_probs{};  // mean class scores
  ObjectClass cls = ObjectClass::kUnknown;         // argmax of class_probs
  double yaw_rad = 0.0;                            // 0.5 atan2(sum sin 2t, sum cos 2t)
  // Where the cells' centre offsets point, objectness-weighted [cells, fractional]: the
  // network's estimate of the whole object's centre, also for the faces the sensor cannot see.
  double centre_row = 0.0;
  double centre_col = 0.0;
};

// Clusters the object cells. `point_cell` maps each point to its cell (-1 dropped),
// `cells_per_m` scales the metre offsets to cells. Components with mean confidence below the
// threshold or fewer than min_points points (after the height cut) are dropped.
std::vector<FcnnCluster> cluster2d(const FcnnMaps& maps, const std::vector<int>& point_cell,
                                   const std::vector<LidarPoint>& points, double cells_per_m,
                                   const Cluster2DConfig& config);

}  // namespace lb
