// A PCD header check before PCL reads the file: PCL 1.13's PCDReader crashes (SIGSEGV) on some
// malformed headers (e.g. a text file without DATA) instead of returning an error, and sizes
// its buffer from the header's WIDTH x HEIGHT x point size before it looks at the data (a
// 60-byte file claiming 4e9 points is a std::bad_alloc, docs/reliability.md).
// Header layout: PCD file format v0.7 (pointclouds.org, "The PCD file format").
#include <cstdint>
#include <fstream>
#include <lb/core/error.hpp>
#include <lb/formats/cloud_io.hpp>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace lb {

namespace {

// LZF (binary_compressed) expands at most ~88x (a 264-byte back reference in 3 bytes).
constexpr std::uint64_t kMaxCompressionRatio = 128;

bool is_count(const std::string& s) {
  return !s.empty() && s.size() < 12 && s.find_first_not_of("0123456789") == std::string::npos;
}

struct PcdHeader {
  std::map<std::string, std::vector<std::string>> kv;
  std::map<std::string, int> line_of;
  std::uint64_t data_offset = 0;  // bytes before the data [B]
};

// PCL 1.13 splits a header line at spaces, tabs and CRs only, a stream at any whitespace: a
// vertical tab or form feed would give the two a different number of values.
void check_plain_text(const std::string& line, const std::string& f, int n) {
  for (const char c : line)
    if ((static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\r') || c == 0x7f)
      throw ConfigError(f, n, "", "control character in a PCD header line (bad PCD header)");
}

// PCL 1.13's header loop does not stop at DATA: it goes on while lines are empty, comments or
// start with a header word (prefixes: "SIZEx" is SIZE, COLUMNS is FIELDS), so a SIZE or COUNT
// line after DATA redefines the layout that the size checks here were made for (SIGSEGV and a
// 128 GB allocation in PCL, found by pcd_fuzz). The first other line ends its header.
void check_nothing_pcl_reads_as_header(std::istream& in, const std::string& f, int data_line) {
  static const char* const kPclWords[] = {"VERSION", "FIELDS", "COLUMNS",  "SIZE",
                                          "TYPE",    "COUNT",  "WIDTH",    "HEIGHT",
                                          "POINTS",  "DATA",   "VIEWPOINT"};
  std::string line;
  for (int n = data_line + 1; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    std::istringstream ls(line);
    std::string word;
    if (!(ls >> word)) return;  // blanks only: PCL's header ends here
    if (word[0] == '#') continue;
    for (const char* key : kPclWords)
      if (word.rfind(key, 0) == 0)
        throw ConfigError(f, n, key, "header line after DATA (bad PCD header)");
    return;
  }
}

PcdHeader read_header(std::ifstream& in, const std::string& f) {
  PcdHeader h;
  std::string line;
  int last_index = -1;  // position in kKeys of the last header line read
  for (int n = 1; n <= 100 && std::getline(in, line); ++n) {
    const bool empty = line.empty();
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream ls(line);
    std::string key;
    // PCL 1.13 skips only an empty line: one of blanks (a lone CR) ends its header there, and
    // it then read a cloud without fields (SIGSEGV, found by pcd_fuzz).
    if (!(ls >> key) && !empty)
      throw ConfigError(f, n, "", "a line of only blanks in the PCD header (bad PCD header)");
    if (empty || key[0] == '#') continue;
    check_plain_text(line, f, n);
    static const char* const kKeys[] = {"VERSION", "FIELDS", "SIZE",      "TYPE",   "COUNT",
                                        "WIDTH",   "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};
    int index = -1;
    for (int k = 0; k < 10; ++k)
      if (key == kKeys[k]) index = k;
    if (index < 0) throw ConfigError(f, n, key, "not a PCD header line (bad PCD header)");
    // The format fixes the order and each line appears once; PCL 1.13 crashes (SIGSEGV) on a
    // SIZE line before FIELDS that is repeated after it (found by pcd_fuzz).
    if (index <= last_index)
      throw ConfigError(f, n, key,
                        "out of order or repeated (expected VERSION FIELDS SIZE TYPE COUNT WIDTH "
                        "HEIGHT VIEWPOINT POINTS DATA, each once)");
    last_index = index;
    std::vector<std::string> values;
    for (std::string v; ls >> v;) values.push_back(v);
    h.kv[key] = values;
    h.line_of[key] = n;
    if (key == "DATA") {
      const auto at = in.tellg();
      h.data_offset = at < 0 ? 0 : std::uint64_t(at);
      check_nothing_pcl_reads_as_header(in, f, n);
      break;
    }
  }
  return h;
}

struct PointLayout {
  std::uint64_t bytes = 0;   // sum of SIZE x COUNT (PCL's point_step) [B]
  std::uint64_t values = 0;  // sum of COUNT
};

PointLayout point_layout(PcdHeader& h, const std::string& f) {
  PointLayout p;
  const auto& sizes = h.kv["SIZE"];
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    const std::string count = h.kv.count("COUNT") ? h.kv["COUNT"][i] : "1";
    if (sizes[i] != "1" && sizes[i] != "2" && sizes[i] != "4" && sizes[i] != "8")
      throw ConfigError(f, h.line_of["SIZE"], "SIZE", "'" + sizes[i] + "': expected 1, 2, 4 or 8");
    if (!is_count(count) || count.size() > 6 || std::stoull(count) == 0)
      throw ConfigError(f, h.line_of["COUNT"], "COUNT", "'" + count + "': expected 1..999999");
    p.bytes += std::stoull(sizes[i]) * std::stoull(count);
    p.values += std::stoull(count);
  }
  return p;
}

// The points the header claims must fit in the bytes after it (checked before PCL allocates).
void check_data_size(PcdHeader& h, const std::string& f, std::uint64_t file_bytes) {
  const std::uint64_t width = std::stoull(h.kv["WIDTH"][0]);
  const std::uint64_t height = h.kv.count("HEIGHT") ? std::stoull(h.kv["HEIGHT"][0]) : 1;
  const std::uint64_t points = h.kv.count("POINTS") ? std::stoull(h.kv["POINTS"][0]) : width;
  if (width > UINT32_MAX || height > UINT32_MAX || width * height != points)
    throw ConfigError(f, h.line_of["POINTS"], "POINTS",
                      "WIDTH x HEIGHT is not POINTS (" + std::to_string(width) + " x " +
                          std::to_string(height) + " vs " + std::to_string(points) + ")");
  const std::string& data = h.kv["DATA"][0];
  const std::uint64_t left = file_bytes > h.data_offset ? file_bytes - h.data_offset : 0;
  const PointLayout p = point_layout(h, f);
  // Bytes a point needs at least: binary its layout, ascii a digit and a separator per value,
  // binary_compressed its layout / the best LZF ratio. a * b > c is tested as a > c / b (no
  // overflow for 10^11 points of a 100-line header's fields).
  const std::uint64_t per_point = data == "ascii" ? 2 * p.values : p.bytes;
  const std::uint64_t room = data == "binary_compressed" ? left * kMaxCompressionRatio : left;
  if (points > 0 && per_point > room / points)
    throw ConfigError(f, h.line_of["POINTS"], "POINTS",
                      std::to_string(points) + " points claimed, but the " + data +
                          " data after the header has only " + std::to_string(left) + " bytes");
  // PCL 1.13 reads POINTS into an int (a file this big is ~4 GB: only a hostile one).
  if (points > INT32_MAX)
    throw ConfigError(f, h.line_of["POINTS"], "POINTS", "more than 2^31 - 1 points (PCL's limit)");
}

// binary_compressed data starts with two little-endian uint32: the compressed and the
// uncompressed size. PCL allocates the uncompressed size as given (a 322-byte file claiming
// 0xFFFFFFF0 took 8 GB): it must be exactly the points' bytes, the compressed part must be
// in the file and LZF cannot expand it more than kMaxCompressionRatio.
void check_compressed_sizes(PcdHeader& h, const std::string& f, const std::filesystem::path& file,
                            std::uint64_t file_bytes) {
  const std::uint64_t points =
      h.kv.count("POINTS") ? std::stoull(h.kv["POINTS"][0]) : std::stoull(h.kv["WIDTH"][0]);
  unsigned char b[8] = {};
  std::ifstream in(file, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(h.data_offset));
  // An empty cloud may end at its header; if it has sizes, PCL still allocates the claimed
  // uncompressed size (WIDTH 0 claiming 1.1 GB ran pcd_fuzz out of memory), checked below.
  if (!in.read(reinterpret_cast<char*>(b), 8)) {
    if (points == 0) return;
    throw ConfigError(f, h.line_of["DATA"], "DATA", "binary_compressed data without its sizes");
  }
  const auto u32 = [&](int at) {
    return std::uint64_t(b[at]) | std::uint64_t(b[at + 1]) << 8 | std::uint64_t(b[at + 2]) << 16 |
           std::uint64_t(b[at + 3]) << 24;
  };
  const std::uint64_t compressed = u32(0), uncompressed = u32(4);
  const std::uint64_t expected = points * point_layout(h, f).bytes;
  if (uncompressed != expected)
    throw ConfigError(f, h.line_of["DATA"], "DATA",
                      "binary_compressed claims " + std::to_string(uncompressed) +
                          " uncompressed bytes; " + std::to_string(points) + " points are " +
                          std::to_string(expected));
  if (compressed > file_bytes - h.data_offset - 8 ||
      (expected > 0 && compressed * kMaxCompressionRatio < expected))
    throw ConfigError(f, h.line_of["DATA"], "DATA",
                      "binary_compressed claims " + std::to_string(compressed) +
                          " compressed bytes: not in the file or too few for its points");
}

}  // namespace

void check_pcd_header(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  const std::string f = file.string();
  if (!in) throw ConfigError(f, 0, "", "cannot read the PCD file");
  PcdHeader h = read_header(in, f);
  auto& kv = h.kv;
  const auto need = [&](const char* key) -> const std::vector<std::string>& {
    const auto it = kv.find(key);
    if (it == kv.end() || it->second.empty())
      throw ConfigError(f, 0, key, "missing from the PCD header");
    return it->second;
  };
  const std::size_t n_fields = need("FIELDS").size();
  for (const char* key : {"SIZE", "TYPE", "COUNT"}) {
    if (!kv.count(key) && std::string(key) == "COUNT") continue;
    if (need(key).size() != n_fields)
      throw ConfigError(f, h.line_of[key], key,
                        std::to_string(kv[key].size()) + " values for " + std::to_string(n_fields) +
                            " FIELDS (bad PCD header)");
  }
  for (const char* key : {"WIDTH", "HEIGHT", "POINTS"}) {
    if (!kv.count(key) && std::string(key) != "WIDTH") continue;
    if (need(key).size() != 1 || !is_count(kv[key][0]))
      throw ConfigError(f, h.line_of[key], key, "not a whole number below 10^11 (bad PCD header)");
  }
  const std::string data = need("DATA")[0];
  if (data != "ascii" && data != "binary" && data != "binary_compressed")
    throw ConfigError(f, h.line_of["DATA"], "DATA",
                      "'" + data + "': expected ascii, binary or binary_compressed");
  std::error_code ec;
  const auto file_bytes = std::filesystem::file_size(file, ec);
  if (ec) throw ConfigError(f, 0, "", "cannot read the PCD file's size");
  check_data_size(h, f, file_bytes);
  if (data == "binary_compressed") check_compressed_sizes(h, f, file, file_bytes);
}

}  // namespace lb
