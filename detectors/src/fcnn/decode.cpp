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

void decode_fcnn_output(const FcnnRawOutput& raw, const FcnnFeatures& features, FcnnMaps& m) {
  if (raw.rows != features.rows || raw.cols != features.cols ||
      raw.data.size() != static_cast<std::size_t>(kFcnnOutputChannels) * raw.rows * raw.cols)
    throw std::invalid_argument("fcnn: output and features differ in size");
  m.rows = raw.rows;
  m.cols = raw.cols;
  m.data.assign(raw.data.begin(), raw.data.end());
  const std::size_t plane = static_cast<std::size_t>(m.rows) * m.cols;
  const float* nonempty = features.data.data() + features.nonempty_channel() * plane;
  float* obj = m.data.data() + kChObjectness * plane;
  for (std::size_t i = 0; i < plane; ++i) obj[i] = sigmoid(obj[i]) * nonempty[i];
  for (int ch = kChConfidence; ch < kChClass + kFcnnClasses; ++ch) {
    float* v = m.data.data() + ch * plane;
    for (std::size_t i = 0; i < plane; ++i) v[i] = sigmoid(v[i]);
  }
}

}  // namespace lb
