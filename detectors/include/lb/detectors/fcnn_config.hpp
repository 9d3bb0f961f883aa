#pragma once
// Configuration of the FCNN detector (Apollo's CNN segmentation, "cnnseg"). Defaults are Apollo's
// velodyne16 configuration (modules/perception/production/data/perception/lidar/models/cnnseg/
// velodyne16/cnnseg_param.conf): 672 x 672 cells over +-70 m, heights in [-5, 5] m.
#include <cstdint>
#include <string>

namespace lb {

// Full: Apollo's widths (about 3.0 M parameters). Compact: every width halved (~0.75 M).
enum class FcnnVariant : std::uint8_t { kFull, kCompact };

// Which inference library runs the network (docs/fcnn.md "Inference backends").
enum class FcnnBackend : std::uint8_t {
  kOpenCvCpu,  // OpenCV DNN, DNN_BACKEND_OPENCV + DNN_TARGET_CPU
  kCuda,       // OpenCV DNN, DNN_BACKEND_CUDA + DNN_TARGET_CUDA, only where OpenCV has it
  kOneDnn,     // oneDNN (Debian's libdnnl 2.6) primitives, blocked layouts (default)
};

// Arithmetic of the oneDNN backend (the OpenCV backends are fp32 only).
enum class FcnnPrecision : std::uint8_t {
  kFp32,  // float throughout (default)
  kBf16,  // bfloat16 weights and activations, float accumulation (AVX512_BF16 CPUs)
  kAuto,  // bf16 where the backend is oneDNN and the CPU has AVX512_BF16, else fp32: the same
          // choice on every run of one machine (resolve_fcnn_precision)
};

// How an obstacle's box is fitted to its points.
enum class FcnnBoxMode : std::uint8_t {
  kMinArea,  // Apollo's MinBoxObjectBuilder: minimum-area rectangle over the convex hull
  kHeading,  // aligned with the network's heading output
  kAmodal,   // heading-aligned, centred on the network's centre vote, enclosing the points
};

// The bird's-eye-view feature grid. Points are taken in the SENSOR frame, as Apollo does (its
// feature generator runs on the cloud in the LiDAR frame), so heights are relative to the sensor.
struct FcnnGridConfig {
  int cells = 672;        // W = H, cells per side; a multiple of 32 (the network's stride)
  double range_m = 70.0;  // R: the grid covers x, y in [-R, R) [m]; cell = 2R/W [m]
  double min_z_m = -5.0;  // points with z below are dropped [m, sensor frame]
  double max_z_m = 5.0;   // points with z above are dropped [m, sensor frame]
  int channels = 6;       // 6 (velodyne16) or 8 (adds direction and distance)
  double cell_m() const { return 2.0 * range_m / cells; }
  double cells_per_m() const { return cells / (2.0 * range_m); }
};

// Cluster2D thresholds (Apollo's velodyne16 defaults).
struct Cluster2DConfig {
  double objectness_thresh = 0.5;  // a cell is an object cell at or above this [0..1]
  double confidence_thresh = 0.1;  // an obstacle's mean confidence must reach this [0..1]
  double height_thresh_m = 0.5;    // points above obstacle height + this are dropped [m]; <0 off
  int min_points = 3;              // fewer points than this: dropped [points]
  bool use_all_grids = false;      // object cells may be empty (no points) when true
};

struct FcnnConfig {
  std::string name = "fcnn";  // the detector's registry name (fcnn, fcnn_apollo)
  FcnnGridConfig grid;
  Cluster2DConfig cluster;
  FcnnVariant variant = FcnnVariant::kFull;
  FcnnBackend backend = FcnnBackend::kOneDnn;
  FcnnPrecision precision = FcnnPrecision::kFp32;
  FcnnBoxMode box = FcnnBoxMode::kMinArea;
  std::string model_path;     // .onnx, or a Caffe .prototxt
  std::string weights_path;   // the .caffemodel for a .prototxt (default: same stem)
  int threads = 0;            // inference threads (OpenCV's pool, or OpenMP's for oneDNN);
                              // 0 keeps the library's default: one per allowed core [threads]
  int mirror_passes = 1;      // network runs averaged: 1, 2 (+ row mirror), 4 (+ column, both)
  bool roi_track = false;     // `roi: track`: only points over the frame's drivable area reach
                              // the features (beyond the paper; off in its configuration)
  double min_height_m = 0.0;  // obstacles whose points span less height are dropped: road
                              // surface, not objects (beyond Apollo's cnnseg; 0 keeps all) [m]
};

const char* to_string(FcnnVariant v);
const char* to_string(FcnnBackend b);    // "opencv", "cuda", "onednn"
const char* to_string(FcnnPrecision p);  // "fp32", "bf16", "auto"

}  // namespace lb
