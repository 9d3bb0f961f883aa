// Test-time mirror averaging (docs/fcnn.md "Mirror passes"). The 6-channel BEV features are
// unchanged by a mirror of the grid (heights, counts, intensities and the non-empty flag belong
// to a cell, not to its direction from the sensor), so the network also sees the row-mirrored
// (x -> -x), column-mirrored (y -> -y) and doubly mirrored grids. Each output is mirrored back,
// the offset along a mirrored axis and sin 2 theta (for one mirror) change sign, and the raw
// outputs (logits, metres, cos/sin 2 theta) are averaged. The same mirrors train the shipped
// model (train_fcnn.py --flip).
#include <lb/detectors/fcnn_cluster.hpp>
#include <lb/detectors/fcnn_model.hpp>
#include <stdexcept>

namespace lb {
namespace {

// Mirrors every H x W plane of a channel-major C x H x W block.
std::vector<float> mirror_planes(const std::vector<float>& in, int channels, int rows, int cols,
                                 bool mirror_rows, bool mirror_cols) {
  std::vector<float> out(in.size());
  for (int ch = 0; ch < channels; ++ch) {
    const std::size_t plane = static_cast<std::size_t>(ch) * rows * cols;
    for (int r = 0; r < rows; ++r) {
      const int rs = mirror_rows ? rows - 1 - r : r;
      const float* src = in.data() + plane + static_cast<std::size_t>(rs) * cols;
      float* dst = out.data() + plane + static_cast<std::size_t>(r) * cols;
      for (int c = 0; c < cols; ++c) dst[c] = src[mirror_cols ? cols - 1 - c : c];
    }
  }
  return out;
}

void negate_plane(FcnnRawOutput& out, int channel) {
  const std::size_t plane = static_cast<std::size_t>(out.rows) * out.cols;
  float* v = out.data.data() + channel * plane;
  for (std::size_t i = 0; i < plane; ++i) v[i] = -v[i];
}

}  // namespace

FcnnFeatures mirror_features(const FcnnFeatures& features, bool mirror_rows, bool mirror_cols) {
  FcnnFeatures m;
  m.channels = features.channels;
  m.rows = features.rows;
  m.cols = features.cols;
  m.data = mirror_planes(features.data, m.channels, m.rows, m.cols, mirror_rows, mirror_cols);
  return m;  // point_cell and cell_point_count stay empty: forward() reads only data
}

FcnnRawOutput unmirror_output(const FcnnRawOutput& out, bool mirror_rows, bool mirror_cols) {
  FcnnRawOutput back;
  back.rows = out.rows;
  back.cols = out.cols;
  back.data =
      mirror_planes(out.data, kFcnnOutputChannels, out.rows, out.cols, mirror_rows, mirror_cols);
  if (mirror_rows) negate_plane(back, kChOffsetRow);
  if (mirror_cols) negate_plane(back, kChOffsetCol);
  // theta -> pi - theta (rows) or -theta (columns): sin 2 theta changes sign once per mirror.
  if (mirror_rows != mirror_cols) negate_plane(back, kChHeadingSin);
  return back;
}

void check_mirror_passes(int passes) {
  if (passes != 1 && passes != 2 && passes != 4)
    throw std::invalid_argument("mirror_passes: " + std::to_string(passes) + " is not 1, 2 or 4");
}

FcnnRawOutput forward_mirror_averaged(FcnnNet& net, const FcnnFeatures& features, int passes) {
  check_mirror_passes(passes);
  FcnnRawOutput sum = net.forward(features);
  if (passes == 1) return sum;
  // Pass 2 mirrors the rows; passes 3 and 4 the columns, then both.
  const bool rows[] = {true, false, true}, cols[] = {false, true, true};
  for (int k = 0; k + 1 < passes; ++k) {
    const FcnnRawOutput back =
        unmirror_output(net.forward(mirror_features(features, rows[k], cols[k])), rows[k], cols[k]);
    if (back.data.size() != sum.data.size())
      throw std::invalid_argument("fcnn: a mirrored pass changed the output size");
    for (std::size_t i = 0; i < sum.data.size(); ++i) sum.data[i] += back.data[i];
  }
  const float scale = 1.0f / static_cast<float>(passes);
  for (float& v : sum.data) v *= scale;
  return sum;
}

}  // namespace lb
