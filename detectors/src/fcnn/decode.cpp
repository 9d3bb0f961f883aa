#include <algorithm>
#include <cmath>
#include <lb/detectors/fcnn_cluster.hpp>
#include <stdexcept>

namespace lb {
namespace {
float sigmoid(float v) { return 1.0f / (1.0f + std::exp(-v)); }
}  // namespace

FcnnMaps make_fcnn_maps(int rows, int cols) {
  FcnnMaps m;
  m.rows = rows;
  m.cols = cols;
  m.data.assign(static_cast<std::size_t>(kFcnnOutputChannels) * rows * cols, 0.0f);
  return m;
}

// Apollo's deploy.prototxt applies Sigmoid to the objectness, confidence and class slices of
// deconv0 and multiplies objectness by the input's non-empty channel; done here on the CPU so
// the model file ends at deconv0.
FcnnMaps decode_fcnn_output(const FcnnRawOutput& raw, const FcnnFeatures& features) {
  FcnnMaps m;
  decode_fcnn_output(raw, features, m);
  return m;
}

FcnnDecodeCells fcnn_decode_cells(const Cluster2DConfig& config) {
  return config.use_all_grids && config.objectness_thresh <= 0.0 ? FcnnDecodeCells::kAll
                                                                 : FcnnDecodeCells::kNonEmpty;
}

void decode_fcnn_output(const FcnnRawOutput& raw, const FcnnFeatures& features, FcnnMaps& m,
                        FcnnDecodeCells cells) {
  if (raw.rows != features.rows || raw.cols != features.cols ||
      raw.data.size() != static_cast<std::size_t>(kFcnnOutputChannels) * raw.rows * raw.cols)
    throw std::invalid_argument("fcnn: output and features differ in size");
  m.rows = raw.rows;
  m.cols = raw.cols;
  const std::size_t plane = static_cast<std::size_t>(m.rows) * m.cols;
  m.data.resize(raw.data.size());
  const float* nonempty = features.data.data() + features.nonempty_channel() * plane;
  const float* in = raw.data.data();
  float* out = m.data.data();
  // Offsets, heading and height as they are.
  for (const int ch : {kChOffsetRow, kChOffsetCol, kChHeadingCos, kChHeadingSin, kChHeight})
    std::copy_n(in + ch * plane, plane, out + ch * plane);
  // The objectness masked by the non-empty channel. Where the mask is 0 the product is +0 for
  // any finite sigmoid, so only a NaN logit needs it computed.
  const float* obj_in = in + kChObjectness * plane;
  float* obj = out + kChObjectness * plane;
  for (std::size_t i = 0; i < plane; ++i)
    obj[i] = nonempty[i] != 0.0f || std::isnan(obj_in[i]) ? sigmoid(obj_in[i]) * nonempty[i] : 0.0f;
  for (int ch = kChConfidence; ch < kChClass + kFcnnClasses; ++ch) {
    const float* v_in = in + ch * plane;
    float* v = out + ch * plane;
    if (cells == FcnnDecodeCells::kAll) {
      for (std::size_t i = 0; i < plane; ++i) v[i] = sigmoid(v_in[i]);
    } else {
      for (std::size_t i = 0; i < plane; ++i) v[i] = nonempty[i] != 0.0f ? sigmoid(v_in[i]) : 0.0f;
    }
  }
}

}  // namespace lb
