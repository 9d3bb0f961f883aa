// FcnnNet: picks the engine (engine.hpp) and sets the allocator once.
#include <malloc.h>

#include <climits>
#include <lb/core/error.hpp>
#include <lb/detectors/fcnn_model.hpp>
#include <mutex>

#include "engine.hpp"

namespace lb {
namespace {

// A 672-cell frame allocates blocks of 10-40 MB (features, OpenCV's layer buffers, the raw
// output and the decoded maps). glibc serves blocks above its mmap threshold (128 KiB, rising
// dynamically to at most 32 MiB) with mmap and unmaps them on free, so every frame faulted them
// in again: a quarter of OpenCV's inference time (docs/performance.md, "Profiling notes").
// Blocks up to 32 MiB (glibc's largest threshold on 64-bit) come from the heap, and the heap is
// not trimmed, so a frame reuses the previous frame's pages. Process-wide, set once.
void keep_frame_blocks_on_heap() {
  static std::once_flag once;
  std::call_once(once, [] {
    mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
    mallopt(M_TRIM_THRESHOLD, INT_MAX);
  });
}

}  // namespace

FcnnNet::FcnnNet(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
FcnnNet::FcnnNet(FcnnNet&&) noexcept = default;
FcnnNet& FcnnNet::operator=(FcnnNet&&) noexcept = default;
FcnnNet::~FcnnNet() = default;

const char* to_string(FcnnBackend b) {
  switch (b) {
    case FcnnBackend::kOpenCvCpu:
      return "opencv";
    case FcnnBackend::kCuda:
      return "cuda";
    case FcnnBackend::kOneDnn:
      return "onednn";
  }
  return "?";
}

const char* to_string(FcnnPrecision p) {
  switch (p) {
    case FcnnPrecision::kFp32:
      return "fp32";
    case FcnnPrecision::kBf16:
      return "bf16";
    case FcnnPrecision::kAuto:
      return "auto";
  }
  return "?";
}

FcnnPrecision resolve_fcnn_precision(FcnnPrecision precision, FcnnBackend backend) {
  if (precision != FcnnPrecision::kAuto) return precision;
  return backend == FcnnBackend::kOneDnn && fcnn_precision_available(FcnnPrecision::kBf16)
             ? FcnnPrecision::kBf16
             : FcnnPrecision::kFp32;
}

FcnnNet FcnnNet::load(const std::string& model_path, const std::string& weights_path,
                      FcnnBackend backend, FcnnPrecision precision) {
  keep_frame_blocks_on_heap();
  precision = resolve_fcnn_precision(precision, backend);
  if (backend != FcnnBackend::kOneDnn) {
    if (precision != FcnnPrecision::kFp32)
      throw RuntimeError("fcnn: precision '" + std::string(to_string(precision)) +
                         "' needs backend 'onednn'");
    return FcnnNet(load_opencv_net(model_path, weights_path, backend));
  }
  const FcnnFileNet file = read_fcnn_file(model_path, weights_path);
  return FcnnNet(build_onednn_net(file.arch, file.weights, precision));
}

FcnnNet FcnnNet::build(const FcnnArchitecture& arch, const FcnnWeights& weights,
                       FcnnBackend backend, FcnnPrecision precision) {
  keep_frame_blocks_on_heap();
  check_weights(arch, weights);
  precision = resolve_fcnn_precision(precision, backend);
  if (backend == FcnnBackend::kOneDnn) return FcnnNet(build_onednn_net(arch, weights, precision));
  if (precision != FcnnPrecision::kFp32)
    throw RuntimeError("fcnn: precision '" + std::string(to_string(precision)) +
                       "' needs backend 'onednn'");
  return FcnnNet(build_opencv_net(arch, weights, backend));
}

FcnnRawOutput FcnnNet::forward(const FcnnFeatures& features) {
  FcnnRawOutput out;
  forward(features, out);
  return out;
}

void FcnnNet::forward(const FcnnFeatures& features, FcnnRawOutput& out) {
  impl_->forward(features, out);
}

}  // namespace lb
