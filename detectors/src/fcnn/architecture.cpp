#include <cmath>
#include <lb/detectors/fcnn_network.hpp>
#include <random>
#include <stdexcept>

namespace lb {
namespace {

FcnnLayer conv(const std::string& name, const std::string& input, int in, int out, int kernel,
               int stride, bool relu = true) {
  FcnnLayer l;
  l.name = name;
  l.kind = FcnnLayerKind::kConv;
  l.inputs = {input};
  l.in_channels = in;
  l.out_channels = out;
  l.kernel = kernel;
  l.stride = stride;
  l.pad = kernel / 2;
  l.relu = relu;
  return l;
}

// 4 x 4 stride-2 pad-1 deconvolution: doubles the resolution exactly.
FcnnLayer deconv(const std::string& name, const std::string& input, int in, int out, bool relu) {
  FcnnLayer l = conv(name, input, in, out, 4, 2, relu);
  l.kind = FcnnLayerKind::kDeconv;
  l.pad = 1;
  return l;
}

FcnnLayer concat(const std::string& name, const std::string& a, const std::string& b,
                 int channels) {
  FcnnLayer l;
  l.name = name;
  l.kind = FcnnLayerKind::kConcat;
  l.inputs = {a, b};
  l.out_channels = channels;
  l.relu = false;
  return l;
}

}  // namespace

FcnnArchitecture fcnn_architecture(FcnnVariant variant, int in_channels) {
  const int d = variant == FcnnVariant::kFull ? 1 : 2;
  const int c0 = 24 / d, c1 = 48 / d, c2 = 64 / d, c3 = 96 / d, c4 = 128 / d, c5 = 192 / d;
  FcnnArchitecture a;
  a.in_channels = in_channels;
  auto& L = a.layers;
  // Encoder (deploy.prototxt conv0_1 .. conv5).
  L.push_back(conv("conv0_1", "data", in_channels, c0, 1, 1));
  L.push_back(conv("conv0", "conv0_1", c0, c0, 3, 1));
  L.push_back(conv("conv1_1", "conv0", c0, c1, 3, 2));
  L.push_back(conv("conv1", "conv1_1", c1, c1, 3, 1));
  L.push_back(conv("conv2_1", "conv1", c1, c2, 3, 2));
  L.push_back(conv("conv2_2", "conv2_1", c2, c2, 3, 1));
  L.push_back(conv("conv2", "conv2_2", c2, c2, 3, 1));
  L.push_back(conv("conv3_1", "conv2", c2, c3, 3, 2));
  L.push_back(conv("conv3_2", "conv3_1", c3, c3, 3, 1));
  L.push_back(conv("conv3", "conv3_2", c3, c3, 3, 1));
  L.push_back(conv("conv4_1", "conv3", c3, c4, 3, 2));
  L.push_back(conv("conv4_2", "conv4_1", c4, c4, 3, 1));
  L.push_back(conv("conv4", "conv4_2", c4, c4, 3, 1));
  L.push_back(conv("conv5_1", "conv4", c4, c5, 3, 2));
  L.push_back(conv("conv5", "conv5_1", c5, c5, 3, 1));
  // Decoder: each deconvolution is concatenated (encoder first) with the encoder output of the
  // same resolution and refined by a 3 x 3 conv.
  L.push_back(conv("deconv5_1", "conv5", c5, c5, 3, 1));
  const int widths[4] = {c4, c3, c2, c1};
  const char* levels[4] = {"4", "3", "2", "1"};
  std::string prev = "deconv5_1";
  int prev_ch = c5;
  for (int i = 0; i < 4; ++i) {
    const std::string lv = levels[i];
    L.push_back(deconv("deconv" + lv, prev, prev_ch, widths[i], true));
    L.push_back(concat("concat" + lv, "conv" + lv, "deconv" + lv, 2 * widths[i]));
    L.push_back(conv("deconv" + lv + "_1", "concat" + lv, 2 * widths[i], widths[i], 3, 1));
    prev = "deconv" + lv + "_1";
    prev_ch = widths[i];
  }
  L.push_back(deconv("deconv0", prev, prev_ch, kFcnnOutputChannels, false));
  return a;
}

std::vector<int> fcnn_weight_shape(const FcnnLayer& l) {
  if (l.kind == FcnnLayerKind::kConv) return {l.out_channels, l.in_channels, l.kernel, l.kernel};
  if (l.kind == FcnnLayerKind::kDeconv) return {l.in_channels, l.out_channels, l.kernel, l.kernel};
  return {};
}

std::size_t fcnn_parameter_count(const FcnnArchitecture& arch) {
  std::size_t n = 0;
  for (const FcnnLayer& l : arch.layers) {
    if (l.kind == FcnnLayerKind::kConcat) continue;
    n += static_cast<std::size_t>(l.in_channels) * l.out_channels * l.kernel * l.kernel +
         l.out_channels;
  }
  return n;
}

FcnnWeights random_fcnn_weights(const FcnnArchitecture& arch, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  FcnnWeights out;
  for (const FcnnLayer& l : arch.layers) {
    if (l.kind == FcnnLayerKind::kConcat) continue;
    FcnnLayerWeights w;
    w.shape = fcnn_weight_shape(l);
    const std::size_t n =
        static_cast<std::size_t>(w.shape[0]) * w.shape[1] * w.shape[2] * w.shape[3];
    // He initialisation keeps activations of the ReLU stack at unit scale.
    const double fan_in = static_cast<double>(l.in_channels) * l.kernel * l.kernel /
                          (l.kind == FcnnLayerKind::kDeconv ? 4.0 : 1.0);
    std::normal_distribution<float> weight(0.0f, static_cast<float>(std::sqrt(2.0 / fan_in)));
    std::uniform_real_distribution<float> bias(-0.1f, 0.1f);
    w.weight.resize(n);
    for (float& v : w.weight) v = weight(rng);
    w.bias.resize(l.out_channels);
    for (float& v : w.bias) v = bias(rng);
    out[l.name] = std::move(w);
  }
  return out;
}

void check_weights(const FcnnArchitecture& arch, const FcnnWeights& weights) {
  for (const FcnnLayer& l : arch.layers) {
    if (l.kind == FcnnLayerKind::kConcat) continue;
    const auto it = weights.find(l.name);
    if (it == weights.end()) throw std::invalid_argument("weights: layer '" + l.name + "' missing");
    const std::vector<int> shape = fcnn_weight_shape(l);
    const std::size_t n = static_cast<std::size_t>(shape[0]) * shape[1] * shape[2] * shape[3];
    if (it->second.shape != shape || it->second.weight.size() != n ||
        it->second.bias.size() != static_cast<std::size_t>(l.out_channels))
      throw std::invalid_argument("weights: layer '" + l.name + "' has the wrong size");
  }
}

}  // namespace lb
