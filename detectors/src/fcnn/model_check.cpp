// What building an FcnnDetector would refuse, found without building it: the model files, their
// form, the backend and precision. Validation (a scenario's detectors, `detect --config`) runs
// this instead of loading the network a second time (docs/detectors.md).
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <lb/core/error.hpp>
#include <lb/detectors/fcnn_detector.hpp>
#include <stdexcept>

#include "engine.hpp"

namespace lb {
namespace {

namespace fs = std::filesystem;

bool read_varint(std::istream& in, std::uint64_t& v) {
  v = 0;
  for (int shift = 0; shift < 64; shift += 7) {
    const int c = in.get();
    if (c == std::char_traits<char>::eof()) return false;
    v |= static_cast<std::uint64_t>(c & 0x7f) << shift;
    if (!(c & 0x80)) return true;
  }
  return false;
}

// Why `file` is not a protocol-buffers message with a length-delimited field `required` at
// its top level ("" when it is). Only the top-level tags are read, the fields themselves are
// skipped: an ONNX ModelProto's graph (field 7) is its weights, megabytes.
std::string proto_problem(const std::string& file, int required) {
  std::ifstream in(file, std::ios::binary);
  const std::uint64_t size = fs::file_size(file);
  bool found = false;
  for (std::uint64_t at = 0; at < size; at = static_cast<std::uint64_t>(in.tellg())) {
    std::uint64_t tag = 0, n = 0;
    if (!read_varint(in, tag) || tag >> 3 == 0) return "no field tag at byte " + std::to_string(at);
    const int wire = static_cast<int>(tag & 7);
    if (wire == 0) {
      if (!read_varint(in, n)) return "a truncated number at byte " + std::to_string(at);
      continue;
    }
    if (wire == 2 && !read_varint(in, n)) return "a truncated length at byte " + std::to_string(at);
    if (wire == 1 || wire == 5) n = wire == 1 ? 8 : 4;
    if (wire != 1 && wire != 2 && wire != 5)
      return "wire type " + std::to_string(wire) + " at byte " + std::to_string(at);
    const auto here = static_cast<std::uint64_t>(in.tellg());
    if (n > size - here) return "a field past the end at byte " + std::to_string(at);
    found = found || (wire == 2 && static_cast<int>(tag >> 3) == required);
    in.seekg(static_cast<std::streamoff>(here + n));
  }
  return found ? "" : "no graph";
}

void require_readable(const std::string& file) {
  if (!std::ifstream(file, std::ios::binary))
    throw RuntimeError("fcnn: cannot read '" + file + "'");
}

}  // namespace

std::string fcnn_caffe_weights(const std::string& model_path, const std::string& weights_path) {
  if (model_path.empty()) throw std::invalid_argument("model: no model file given");
  if (!fs::is_regular_file(model_path))
    throw std::invalid_argument("model: file '" + model_path + "' not found");
  const std::string ext = fs::path(model_path).extension().string();
  if (ext == ".onnx") return "";
  if (ext != ".prototxt")
    throw std::invalid_argument("model: '" + model_path + "' is neither .onnx nor .prototxt");
  const std::string weights = weights_path.empty()
                                  ? fs::path(model_path).replace_extension(".caffemodel").string()
                                  : weights_path;
  if (!fs::is_regular_file(weights))
    throw std::invalid_argument("weights: file '" + weights + "' not found");
  return weights;
}

void check_fcnn_config(const FcnnConfig& c) {
  const std::string weights = fcnn_caffe_weights(c.model_path, c.weights_path);
  require_readable(c.model_path);
  if (!weights.empty()) require_readable(weights);
  // ONNX is protocol buffers: a garbage file fails here, as the importer would refuse it.
  if (weights.empty())
    if (const std::string why = proto_problem(c.model_path, 7); !why.empty())
      throw RuntimeError("fcnn: '" + c.model_path + "' is not an ONNX model (" + why + ")");
  require_fcnn_backend(c.backend);
  if (c.backend == FcnnBackend::kOneDnn)
    require_fcnn_precision(resolve_fcnn_precision(c.precision, c.backend));
}

}  // namespace lb
