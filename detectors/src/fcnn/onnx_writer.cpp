// ONNX ModelProto writer (field numbers from onnx/onnx.proto, IR version 7, opset 11).
#include <lb/core/atomic_file.hpp>
#include <lb/detectors/fcnn_model.hpp>

#include "proto_wire.hpp"

namespace lb {
namespace {

using proto::Message;

enum OnnxAttrType { kAttrInt = 2, kAttrInts = 7 };
constexpr int kOnnxFloat = 1;

Message ints_attribute(const std::string& name, const std::vector<std::int64_t>& v) {
  Message a;
  a.string_field(1, name);
  a.packed_varints(8, v);
  a.varint_field(20, kAttrInts);
  return a;
}

Message int_attribute(const std::string& name, std::int64_t v) {
  Message a;
  a.string_field(1, name);
  a.varint_field(3, static_cast<std::uint64_t>(v));
  a.varint_field(20, kAttrInt);
  return a;
}

Message tensor(const std::string& name, const std::vector<std::int64_t>& dims,
               const std::vector<float>& values) {
  Message t;
  t.packed_varints(1, dims);
  t.varint_field(2, kOnnxFloat);
  t.string_field(8, name);
  std::string raw(values.size() * sizeof(float), '\0');
  std::memcpy(raw.data(), values.data(), raw.size());
  t.string_field(9, raw);
  return t;
}

Message node(const std::string& op, const std::string& name, const std::vector<std::string>& in,
             const std::string& out, const std::vector<Message>& attributes) {
  Message n;
  for (const std::string& s : in) n.string_field(1, s);
  n.string_field(2, out);
  n.string_field(3, name);
  n.string_field(4, op);
  for (const Message& a : attributes) n.message_field(5, a);
  return n;
}

// float tensor 1 x C x "height" x "width" (symbolic spatial size: one file serves every grid).
Message value_info(const std::string& name, int channels) {
  Message shape;
  const auto dim_value = [&](std::int64_t v) {
    Message d;
    d.varint_field(1, static_cast<std::uint64_t>(v));
    shape.message_field(1, d);
  };
  const auto dim_param = [&](const std::string& p) {
    Message d;
    d.string_field(2, p);
    shape.message_field(1, d);
  };
  dim_value(1);
  dim_value(channels);
  dim_param("height");
  dim_param("width");
  Message tensor_type;
  tensor_type.varint_field(1, kOnnxFloat);
  tensor_type.message_field(2, shape);
  Message type;
  type.message_field(1, tensor_type);
  Message v;
  v.string_field(1, name);
  v.message_field(2, type);
  return v;
}

void add_layer(Message& graph, const FcnnLayer& l, const FcnnLayerWeights* w) {
  if (l.kind == FcnnLayerKind::kConcat) {
    graph.message_field(1, node("Concat", l.name, l.inputs, l.name, {int_attribute("axis", 1)}));
    return;
  }
  const std::vector<std::int64_t> dims(w->shape.begin(), w->shape.end());
  graph.message_field(5, tensor(l.name + ".weight", dims, w->weight));
  graph.message_field(5, tensor(l.name + ".bias", {l.out_channels}, w->bias));
  const std::int64_t k = l.kernel, s = l.stride, p = l.pad;
  const std::string conv_out = l.relu ? l.name + "_pre" : l.name;
  graph.message_field(
      1, node(l.kind == FcnnLayerKind::kConv ? "Conv" : "ConvTranspose", l.name,
              {l.inputs[0], l.name + ".weight", l.name + ".bias"}, conv_out,
              {ints_attribute("kernel_shape", {k, k}), ints_attribute("strides", {s, s}),
               ints_attribute("pads", {p, p, p, p}), ints_attribute("dilations", {1, 1}),
               int_attribute("group", 1)}));
  if (l.relu) graph.message_field(1, node("Relu", l.name + "_relu", {conv_out}, l.name, {}));
}

}  // namespace

void write_fcnn_onnx(const std::filesystem::path& path, const FcnnArchitecture& arch,
                     const FcnnWeights& weights) {
  check_weights(arch, weights);
  Message graph;
  for (const FcnnLayer& l : arch.layers) {
    const auto it = weights.find(l.name);
    add_layer(graph, l, it == weights.end() ? nullptr : &it->second);
  }
  graph.string_field(2, "fcnn_cnnseg");
  graph.message_field(11, value_info(arch.input_name, arch.in_channels));
  graph.message_field(12, value_info(arch.output_name, kFcnnOutputChannels));
  Message opset;
  opset.string_field(1, "");
  opset.varint_field(2, 11);
  Message model;
  model.varint_field(1, 7);
  model.string_field(2, "lidarbench");
  model.message_field(7, graph);
  model.message_field(8, opset);
  write_file_atomic(path, model.bytes());
}

}  // namespace lb
