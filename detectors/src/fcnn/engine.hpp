#pragma once
// The inference engines behind FcnnNet (private to detectors/src/fcnn). Each library's types
// stay in its one adapter file: OpenCV DNN in dnn_adapter.cpp, oneDNN in onednn_adapter.cpp;
// net.cpp picks one.
#include <lb/detectors/fcnn_config.hpp>
#include <lb/detectors/fcnn_model.hpp>
#include <lb/detectors/fcnn_network.hpp>
#include <memory>
#include <string>

namespace lb {

// One loaded network. forward() fills `out` (12 x H x W, channel-major), reusing its storage.
struct FcnnNet::Impl {
  virtual ~Impl() = default;
  virtual void forward(const FcnnFeatures& features, FcnnRawOutput& out) = 0;
};

// The layers and blobs of a model file, in the project's vocabulary.
struct FcnnFileNet {
  FcnnArchitecture arch;
  FcnnWeights weights;
};

// model_check.cpp: the model path's checks before any importer reads it, for loading and
// validation alike. std::invalid_argument for a missing model or weights file or an extension
// that is neither .onnx nor .prototxt; the Caffe weights file of a .prototxt (weights_path, or
// the model's stem with .caffemodel), "" for an .onnx.
std::string fcnn_caffe_weights(const std::string& model_path, const std::string& weights_path);

// dnn_adapter.cpp: RuntimeError unless this OpenCV runs `backend` (cuda needs its CUDA build).
void require_fcnn_backend(FcnnBackend backend);
// dnn_adapter.cpp: OpenCV DNN networks from a file or from the layer list.
std::unique_ptr<FcnnNet::Impl> load_opencv_net(const std::string& model_path,
                                               const std::string& weights_path,
                                               FcnnBackend backend);
std::unique_ptr<FcnnNet::Impl> build_opencv_net(const FcnnArchitecture& arch,
                                                const FcnnWeights& weights, FcnnBackend backend);
// The file's convolution blobs (read by OpenCV's importers) matched, in order, to
// fcnn_architecture(variant, channels) of the variant their widths give. Throws RuntimeError
// naming the file when its layers are not the project's network (another layer count, kernel,
// stride or pad).
FcnnFileNet read_fcnn_file(const std::string& model_path, const std::string& weights_path);

// onednn_adapter.cpp: RuntimeError unless this CPU runs `precision` (bf16 needs AVX512_BF16).
void require_fcnn_precision(FcnnPrecision precision);
// onednn_adapter.cpp: the network as oneDNN primitives.
std::unique_ptr<FcnnNet::Impl> build_onednn_net(const FcnnArchitecture& arch,
                                                const FcnnWeights& weights,
                                                FcnnPrecision precision);
// The OpenMP thread count oneDNN runs with (0 = OpenMP's default, one per allowed core).
void set_onednn_threads(int threads);

}  // namespace lb
