// Caffe writer: the layer text (caffe.proto NetParameter in text format) and the binary
// .caffemodel (NetParameter field 100 "layer": name 1, type 2, blobs 7; BlobProto data 5,
// shape 7; BlobShape dim 1).
#include <lb/core/atomic_file.hpp>
#include <lb/detectors/fcnn_model.hpp>
#include <sstream>

#include "proto_wire.hpp"

namespace lb {
namespace {

using proto::Message;

const char* caffe_type(FcnnLayerKind k) {
  switch (k) {
    case FcnnLayerKind::kConv:
      return "Convolution";
    case FcnnLayerKind::kDeconv:
      return "Deconvolution";
    case FcnnLayerKind::kConcat:
      return "Concat";
  }
  return "";
}

void layer_text(std::ostream& os, const FcnnLayer& l) {
  os << "layer {\n  name: \"" << l.name << "\"\n  type: \"" << caffe_type(l.kind) << "\"\n";
  for (const std::string& in : l.inputs) os << "  bottom: \"" << in << "\"\n";
  os << "  top: \"" << l.name << "\"\n";
  if (l.kind == FcnnLayerKind::kConcat) {
    os << "  concat_param { axis: 1 }\n}\n";
    return;
  }
  os << "  convolution_param {\n    num_output: " << l.out_channels
     << "\n    kernel_size: " << l.kernel << "\n    stride: " << l.stride << "\n    pad: " << l.pad
     << "\n  }\n}\n";
  // ReLU in place, as in Apollo's deploy.prototxt.
  if (l.relu)
    os << "layer {\n  name: \"" << l.name << "_relu\"\n  type: \"ReLU\"\n  bottom: \"" << l.name
       << "\"\n  top: \"" << l.name << "\"\n}\n";
}

Message blob(const std::vector<int>& shape, const std::vector<float>& values) {
  Message dims;
  dims.packed_varints(1, std::vector<std::int64_t>(shape.begin(), shape.end()));
  Message b;
  b.packed_floats(5, values);
  b.message_field(7, dims);
  return b;
}

}  // namespace

void write_fcnn_caffe(const std::filesystem::path& prototxt,
                      const std::filesystem::path& caffemodel, const FcnnArchitecture& arch,
                      const FcnnWeights& weights, int cells) {
  check_weights(arch, weights);
  std::ostringstream text;
  text << "name: \"fcnn_cnnseg\"\ninput: \"" << arch.input_name << "\"\ninput_shape {\n  dim: 1\n"
       << "  dim: " << arch.in_channels << "\n  dim: " << cells << "\n  dim: " << cells << "\n}\n";
  Message net;
  net.string_field(1, "fcnn_cnnseg");
  for (const FcnnLayer& l : arch.layers) {
    layer_text(text, l);
    if (l.kind == FcnnLayerKind::kConcat) continue;
    const FcnnLayerWeights& w = weights.at(l.name);
    Message layer;
    layer.string_field(1, l.name);
    layer.string_field(2, caffe_type(l.kind));
    layer.message_field(7, blob(w.shape, w.weight));
    layer.message_field(7, blob({l.out_channels}, w.bias));
    net.message_field(100, layer);
  }
  write_file_atomic(prototxt, text.str());
  write_file_atomic(caffemodel, net.bytes());
}

}  // namespace lb
