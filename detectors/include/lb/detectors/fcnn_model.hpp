#pragma once
// Model files for the FCNN and the runtimes that run them (OpenCV DNN, oneDNN).
// Files: ONNX (input "data" 1 x C x H x W with symbolic H and W, output "deconv0" 1 x 12 x H x W)
// or Caffe (a .prototxt text plus a .caffemodel NetParameter holding the blobs), both written
// here by a protobuf-free serializer and loaded through OpenCV's readNetFromONNX /
// readNetFromCaffe. docs/fcnn.md gives the blob layout the training issue must export.
#include <filesystem>
#include <lb/detectors/fcnn_config.hpp>
#include <lb/detectors/fcnn_features.hpp>
#include <lb/detectors/fcnn_network.hpp>
#include <memory>
#include <string>
#include <vector>

namespace lb {

// Writes the network as an ONNX model (opset 11). Throws RuntimeError when the file cannot be
// written, std::invalid_argument for weights that do not fit `arch`.
void write_fcnn_onnx(const std::filesystem::path& path, const FcnnArchitecture& arch,
                     const FcnnWeights& weights);

// Writes the network as Caffe files: the layer text (input shape 1 x C x cells x cells) and the
// binary weights.
void write_fcnn_caffe(const std::filesystem::path& prototxt,
                      const std::filesystem::path& caffemodel, const FcnnArchitecture& arch,
                      const FcnnWeights& weights, int cells);

// The raw network output: 12 x rows x cols, channel-major.
struct FcnnRawOutput {
  int rows = 0;
  int cols = 0;
  std::vector<float> data;
};

// true when this OpenCV build can run DNN on CUDA.
bool fcnn_cuda_available();

// A loaded network. OpenCV DNN (dnn_adapter.cpp) or oneDNN (onednn_adapter.cpp) under the
// hood; those two files are the only ones that see the libraries' types. Building or loading
// one also sets glibc's allocator so that frame-sized blocks are reused, not mapped and
// unmapped per frame (docs/performance.md, "FCNN inference backends").
class FcnnNet {
 public:
  // .onnx -> readNetFromONNX; .prototxt -> readNetFromCaffe(prototxt, weights_path, or the
  // same stem with .caffemodel when empty). kOneDnn takes the file's blobs (read by OpenCV's
  // importer) into fcnn_architecture's layers, which the file must match. Throws
  // std::invalid_argument naming the file when it is missing, RuntimeError when it cannot be
  // parsed, is not the project's network (oneDNN) or the backend/precision is unavailable.
  static FcnnNet load(const std::string& model_path, const std::string& weights_path,
                      FcnnBackend backend, FcnnPrecision precision = FcnnPrecision::kFp32);
  // Builds the same network in memory layer by layer.
  static FcnnNet build(const FcnnArchitecture& arch, const FcnnWeights& weights,
                       FcnnBackend backend, FcnnPrecision precision = FcnnPrecision::kFp32);
  FcnnNet(FcnnNet&&) noexcept;
  FcnnNet& operator=(FcnnNet&&) noexcept;
  ~FcnnNet();

  // Runs one 1 x C x H x W feature blob; throws RuntimeError unless the output is 1 x 12 x H x W.
  FcnnRawOutput forward(const FcnnFeatures& features);
  // The same into `out`, whose storage is reused from frame to frame.
  void forward(const FcnnFeatures& features, FcnnRawOutput& out);

  // The engine interface, defined privately in detectors/src/fcnn/engine.hpp.
  struct Impl;

 private:
  explicit FcnnNet(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// Sets the inference thread count of both backends: OpenCV's worker pool and the OpenMP team
// oneDNN runs in (0 leaves the libraries' defaults, one thread per allowed core).
void set_fcnn_threads(int threads);

// Whether this build and CPU can run `precision` on the oneDNN backend (bf16: AVX512_BF16, as
// oneDNN's effective ISA says, so DNNL_MAX_CPU_ISA=AVX512_CORE turns it off; auto: always).
bool fcnn_precision_available(FcnnPrecision precision);

// The precision a net is built with: `precision` itself unless it is kAuto, which is kBf16 with
// the oneDNN backend on a CPU where fcnn_precision_available(kBf16), else kFp32. A property of
// the machine (and DNNL_MAX_CPU_ISA), so every run on one machine makes the same choice and
// gives the same outputs; machines with and without AVX512_BF16 differ (docs/fcnn.md).
FcnnPrecision resolve_fcnn_precision(FcnnPrecision precision, FcnnBackend backend);

}  // namespace lb
