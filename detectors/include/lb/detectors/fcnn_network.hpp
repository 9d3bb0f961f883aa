#pragma once
// Apollo's cnnseg network (deploy.prototxt of modules/perception/.../cnnseg): a U-shaped
// encoder-decoder of total stride 32 whose 12-channel output "deconv0" holds, per cell,
// [0] objectness logit, [1-2] offset to the object centre in metres along row and column,
// [3] confidence logit, [4-8] class logits, [9-10] cos 2theta, sin 2theta, [11] height.
// This header describes the layers and their weights; fcnn_model.hpp writes and loads them.
#include <cstdint>
#include <lb/detectors/fcnn_config.hpp>
#include <map>
#include <string>
#include <vector>

namespace lb {

enum class FcnnLayerKind : std::uint8_t { kConv, kDeconv, kConcat };

// One layer. A conv/deconv followed by ReLU exposes the ReLU's output under the layer's name.
struct FcnnLayer {
  std::string name;
  FcnnLayerKind kind = FcnnLayerKind::kConv;
  std::vector<std::string> inputs;  // blob names ("data" is the network input)
  int in_channels = 0;
  int out_channels = 0;
  int kernel = 3;  // square kernel [cells]
  int stride = 1;
  int pad = 1;
  bool relu = true;
};

struct FcnnArchitecture {
  int in_channels = 6;
  std::vector<FcnnLayer> layers;        // in topological order
  std::string input_name = "data";      // 1 x C x H x W
  std::string output_name = "deconv0";  // 1 x 12 x H x W
};

constexpr int kFcnnOutputChannels = 12;

// Apollo's layers at full widths (24, 48, 64, 96, 128, 192) or halved for the compact variant.
FcnnArchitecture fcnn_architecture(FcnnVariant variant, int in_channels);

// Weights of one conv/deconv: conv [out, in, k, k]; deconv [in, out, k, k] (the Caffe, ONNX
// ConvTranspose and PyTorch ConvTranspose2d layout). Row-major float32.
struct FcnnLayerWeights {
  std::vector<int> shape;
  std::vector<float> weight;
  std::vector<float> bias;  // out_channels
};
using FcnnWeights = std::map<std::string, FcnnLayerWeights>;

// Weight shape of a conv/deconv layer (empty for concat).
std::vector<int> fcnn_weight_shape(const FcnnLayer& layer);

// He-normal weights and small biases from a seeded std::mt19937_64 (for tests and timing; real
// weights come from training).
FcnnWeights random_fcnn_weights(const FcnnArchitecture& arch, std::uint64_t seed);

// Number of learned parameters (weights + biases).
std::size_t fcnn_parameter_count(const FcnnArchitecture& arch);

// Throws std::invalid_argument unless `weights` has every layer with the right sizes.
void check_weights(const FcnnArchitecture& arch, const FcnnWeights& weights);

}  // namespace lb
