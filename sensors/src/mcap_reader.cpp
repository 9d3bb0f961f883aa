// The MCAP reader (https://mcap.dev/spec): the data section is scanned record by record (chunks
// decompressed, their uncompressed_crc checked), DataEnd's data_section_crc and the Footer's
// summary_crc are checked, and the summary section (schemas, channels, Statistics, ChunkIndex,
// SummaryOffset) is decoded. Unknown opcodes are skipped, as the spec asks of readers.
#include <cinttypes>
#include <cstdio>
#include <fstream>
#include <lb/core/error.hpp>
#include <lb/core/read_file.hpp>
#include <lb/sensors/mcap.hpp>
#include <sstream>

#include "mcap_bytes.hpp"
#include "mcap_compression.hpp"
#include "mcap_records.hpp"

namespace lb {
namespace {
using mcap_detail::Get;
using mcap_detail::get_channel;
using mcap_detail::get_chunk_index;
using mcap_detail::get_schema;
using mcap_detail::get_statistics;

const std::string kMagic("\x89MCAP0\r\n", 8);
constexpr std::size_t kFooterRecord = 1 + 8 + 20;  // opcode, length, three fields

std::string hex32(std::uint32_t v) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%08" PRIx32, v);
  return b;
}

class Parser {
 public:
  Parser(const std::string& bytes, std::string label, const McapReadOptions& opt)
      : b_(bytes), label_(std::move(label)), opt_(opt) {}

  McapFile run() {
    check_magic();
    const std::size_t footer_at = b_.size() - kMagic.size() - kFooterRecord;
    read_footer(footer_at);
    read_data_section(footer_at);
    if (f_.summary_start != 0) read_summary(footer_at);
    return std::move(f_);
  }

 private:
  [[noreturn]] void fail(const std::string& field, const std::string& why) const {
    throw ConfigError(label_, 0, field, why);
  }

  void check_magic() const {
    if (b_.size() < 8 || b_.compare(0, 8, kMagic) != 0)
      fail("magic", "not an MCAP file (it does not start with the MCAP magic)");
    if (b_.size() < 2 * kMagic.size() + kFooterRecord || b_.compare(b_.size() - 8, 8, kMagic) != 0)
      fail("magic", "truncated or unfinished MCAP file: no magic at its end");
  }

  void read_footer(std::size_t at) {
    Get g{b_.data(), b_.size(), at};
    if (g.u8() != std::uint8_t(McapOp::kFooter) || g.u64() != 20)
      fail("footer", "no Footer record before the closing magic");
    f_.summary_start = g.u64();
    f_.summary_offset_start = g.u64();
    f_.summary_crc = g.u32();
    if (f_.summary_start > at || f_.summary_offset_start > at)
      fail("footer", "summary offsets point past the footer");
  }

  // One record at `at`: its opcode and a reader over its content; `at` moves past it.
  std::pair<std::uint8_t, Get> next(const char* data, std::size_t size, std::size_t& at,
                                    const char* where) const {
    Get g{data, size, at};
    std::uint8_t op = 0;
    std::uint64_t len = 0;
    try {
      op = g.u8();
      len = g.u64();
      g.need(len);
    } catch (const mcap_detail::Truncated&) {
      fail(std::string(where) + " record at byte " + std::to_string(at),
           "truncated (its length runs past the end)");
    }
    at = g.at + len;
    return {op, Get{data + g.at, static_cast<std::size_t>(len)}};
  }

  void read_data_section(std::size_t footer_at) {
    std::size_t at = kMagic.size();
    bool header = false;
    while (true) {
      if (at >= footer_at) fail("DataEnd", "missing: the data section runs into the footer");
      const std::size_t start = at;
      auto rec = next(b_.data(), footer_at, at, "data section");
      const std::uint8_t op = rec.first;
      Get& g = rec.second;
      guard(start, [&] {
        if (!header && op != std::uint8_t(McapOp::kHeader))
          fail("header", "the first record is not a Header");
        if (op == std::uint8_t(McapOp::kHeader)) {
          header = true;
          f_.profile = g.str();
          f_.library = g.str();
        } else if (op == std::uint8_t(McapOp::kChunk)) {
          read_chunk(g, start);
        } else if (op == std::uint8_t(McapOp::kMessageIndex)) {
          McapMessageIndex mi;
          mi.file_offset = start;
          mi.channel_id = g.u16();
          const std::uint32_t n = g.u32();
          if (n % 16 != 0) fail("message index at byte " + std::to_string(start), "bad length");
          for (std::uint32_t i = 0; i < n / 16; ++i) {
            const std::uint64_t t = g.u64();
            mi.records.emplace_back(t, g.u64());
          }
          f_.message_indexes.push_back(std::move(mi));
        } else if (op == std::uint8_t(McapOp::kDataEnd)) {
          f_.data_section_crc = g.u32();
        } else {
          content(op, g);
        }
      });
      if (op == std::uint8_t(McapOp::kDataEnd)) {
        check_data_crc(start);
        return;
      }
    }
  }

  void check_data_crc(std::size_t end) const {
    if (f_.data_section_crc == 0) return;  // 0: not computed (spec "Data End")
    const std::uint32_t crc = mcap_detail::crc32(0, b_.data(), end);
    if (crc != f_.data_section_crc)
      fail("DataEnd.data_section_crc", "CRC mismatch: the file says " + hex32(f_.data_section_crc) +
                                           ", the data gives " + hex32(crc) + " (corrupt file)");
  }

  // Schema, Channel and Message: in the data section or inside a chunk.
  void content(std::uint8_t op, Get& g) {
    if (op == std::uint8_t(McapOp::kSchema)) {
      McapSchema s = get_schema(g);
      f_.schemas[s.id] = std::move(s);
    } else if (op == std::uint8_t(McapOp::kChannel)) {
      McapChannel c = get_channel(g);
      f_.channels[c.id] = std::move(c);
    } else if (op == std::uint8_t(McapOp::kMessage)) {
      McapMessage m;
      m.channel_id = g.u16();
      m.sequence = g.u32();
      m.log_time_ns = g.u64();
      m.publish_time_ns = g.u64();
      const auto ch = f_.channels.find(m.channel_id);
      if (ch == f_.channels.end())
        fail("message",
             "on channel " + std::to_string(m.channel_id) + " before its Channel record");
      if (opt_.topic && ch->second.topic != *opt_.topic) return;
      if (opt_.schema_name) {
        const auto s = f_.schemas.find(ch->second.schema_id);
        if (s == f_.schemas.end() || s->second.name != *opt_.schema_name) return;
      }
      m.data = g.bytes(g.size - g.at);
      f_.messages.push_back(std::move(m));
    }
  }

  void read_chunk(Get& g, std::size_t start) {
    const std::string where = "chunk at byte " + std::to_string(start);
    g.u64();  // message_start_time
    g.u64();  // message_end_time
    const std::uint64_t size = g.u64();
    const std::uint32_t crc = g.u32();
    const std::string compression = g.str();
    const std::string packed = g.bytes(g.u64());
    McapCompression c{};
    if (!mcap_detail::compression_from_string(compression, c))
      fail(where + ": compression", "unknown compression '" + compression + "'");
    std::string raw;
    try {
      raw = mcap_detail::decompress(c, packed, size);
    } catch (const std::runtime_error& e) {
      fail(where + ": records", e.what());
    }
    if (crc != 0 && mcap_detail::crc32(raw) != crc)
      fail(where + ": uncompressed_crc", "CRC mismatch: the file says " + hex32(crc) +
                                             ", the records give " +
                                             hex32(mcap_detail::crc32(raw)) + " (corrupt file)");
    ++f_.chunks;
    for (std::size_t at = 0; at < raw.size();) {
      auto rec = next(raw.data(), raw.size(), at, (where + ": inner").c_str());
      content(rec.first, rec.second);
    }
  }

  void read_summary(std::size_t footer_at) {
    if (f_.summary_crc != 0) {
      const std::size_t end = footer_at + 1 + 8 + 16;  // through summary_offset_start
      const std::uint32_t crc =
          mcap_detail::crc32(0, b_.data() + f_.summary_start, end - f_.summary_start);
      if (crc != f_.summary_crc)
        fail("Footer.summary_crc", "CRC mismatch: the file says " + hex32(f_.summary_crc) +
                                       ", the summary gives " + hex32(crc) + " (corrupt file)");
    }
    for (std::size_t at = f_.summary_start; at < footer_at;) {
      const std::size_t start = at;
      auto rec = next(b_.data(), footer_at, at, "summary");
      guard(start, [&] { summary_record(rec.first, rec.second); });
    }
  }

  void summary_record(std::uint8_t op, Get& g) {
    if (op == std::uint8_t(McapOp::kSchema)) {
      McapSchema s = get_schema(g);
      ++f_.summary_schemas;
      f_.schemas[s.id] = std::move(s);
    } else if (op == std::uint8_t(McapOp::kChannel)) {
      McapChannel c = get_channel(g);
      ++f_.summary_channels;
      f_.channels[c.id] = std::move(c);
    } else if (op == std::uint8_t(McapOp::kStatistics)) {
      f_.statistics = get_statistics(g);
    } else if (op == std::uint8_t(McapOp::kChunkIndex)) {
      f_.chunk_indexes.push_back(get_chunk_index(g));
    } else if (op == std::uint8_t(McapOp::kSummaryOffset)) {
      McapSummaryOffset o;
      o.group_opcode = g.u8();
      o.group_start = g.u64();
      o.group_length = g.u64();
      f_.summary_offsets.push_back(o);
    }
  }

  // Runs `f`, turning a read past a record's end into one line naming the record.
  template <class F>
  void guard(std::size_t start, F&& f) const {
    try {
      f();
    } catch (const mcap_detail::Truncated& e) {
      fail("record at byte " + std::to_string(start), std::string("malformed: ") + e.what());
    }
  }

  const std::string& b_;
  std::string label_;
  const McapReadOptions& opt_;
  McapFile f_;
};

}  // namespace

McapFile parse_mcap(const std::string& bytes, const std::string& file_label,
                    const McapReadOptions& options) {
  return Parser(bytes, file_label, options).run();
}

McapFile read_mcap(const std::filesystem::path& path, const McapReadOptions& options) {
  return parse_mcap(read_file(path), path.string(), options);
}

const McapChannel* find_channel(const McapFile& file, const std::string& topic) {
  for (const auto& [id, c] : file.channels)
    if (c.topic == topic) return &c;
  return nullptr;
}

}  // namespace lb
