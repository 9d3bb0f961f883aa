#pragma once
// A minimal protocol-buffers wire-format encoder (varints, length-delimited fields, packed
// repeated scalars: https://protobuf.dev/programming-guides/encoding/), enough to write ONNX
// ModelProto and Caffe NetParameter files without the protobuf library.
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace lb::proto {

class Message {
 public:
  void varint_field(int field, std::uint64_t v) {
    tag(field, 0);
    varint(v);
  }
  void string_field(int field, const std::string& s) {
    tag(field, 2);
    varint(s.size());
    buf_ += s;
  }
  void message_field(int field, const Message& m) { string_field(field, m.buf_); }
  void float_field(int field, float v) {
    tag(field, 5);
    raw(&v, sizeof v);
  }
  // Packed repeated float (little-endian IEEE 754, as on x86/ARM hosts).
  void packed_floats(int field, const std::vector<float>& v) {
    tag(field, 2);
    varint(v.size() * sizeof(float));
    raw(v.data(), v.size() * sizeof(float));
  }
  void packed_varints(int field, const std::vector<std::int64_t>& v) {
    Message body;
    for (const std::int64_t x : v) body.varint(static_cast<std::uint64_t>(x));
    string_field(field, body.buf_);
  }
  const std::string& bytes() const { return buf_; }

 private:
  void tag(int field, int wire_type) {
    varint((static_cast<std::uint64_t>(field) << 3) | static_cast<std::uint64_t>(wire_type));
  }
  void varint(std::uint64_t v) {
    while (v >= 0x80) {
      buf_.push_back(static_cast<char>((v & 0x7f) | 0x80));
      v >>= 7;
    }
    buf_.push_back(static_cast<char>(v));
  }
  void raw(const void* p, std::size_t n) {
    const std::size_t old = buf_.size();
    buf_.resize(old + n);
    std::memcpy(&buf_[old], p, n);
  }
  std::string buf_;
};

}  // namespace lb::proto
