// Readers of external detections (docs/offline_eval.md): KITTI label lines in the LiDAR frame
// (one file per frame) and the lidarbench detections CSV. Every malformed line is a
// ConfigError naming the file, line and field (a libFuzzer target drives read_detections_text).
#include <cctype>
#include <cmath>
#include <fstream>
#include <lb/core/error.hpp>
#include <lb/core/read_file.hpp>
#include <lb/formats/csv.hpp>
#include <lb/formats/kitti_classes.hpp>
#include <lb/offline_eval/offline_eval.hpp>
#include <sstream>

namespace lb {
namespace fs = std::filesystem;

namespace {

constexpr const char* kCsvHeader =
    "frame,id,x_m,y_m,z_m,length_m,width_m,height_m,yaw_rad,class,confidence";

std::string trim(const std::string& s) {
  std::size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return s.substr(a, b - a);
}

// A whole token as a double (std::stod accepts "nan", "inf" and hex; callers check finiteness).
std::optional<double> parse_double(const std::string& tok) {
  if (tok.empty() || tok.size() > 64) return std::nullopt;
  try {
    std::size_t used = 0;
    const double v = std::stod(tok, &used);
    if (used != tok.size()) return std::nullopt;
    return v;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

double number(const std::string& tok, const std::string& file, int line, const std::string& field,
              bool allow_nan = false) {
  const std::optional<double> v = parse_double(tok);
  if (!v) throw ConfigError(file, line, field, "not a number: '" + tok.substr(0, 40) + "'");
  if (!std::isfinite(*v) && !(allow_nan && std::isnan(*v)))
    throw ConfigError(file, line, field, "must be finite, got '" + tok.substr(0, 40) + "'");
  return *v;
}

double positive(const std::string& tok, const std::string& file, int line,
                const std::string& field) {
  const double v = number(tok, file, line, field);
  if (!(v > 0.0)) throw ConfigError(file, line, field, "must be > 0");
  return v;
}

double confidence_of(const std::string& tok, const std::string& file, int line) {
  if (tok.empty()) return 1.0;
  const double v = number(tok, file, line, "confidence");
  if (v < 0.0 || v > 1.0) throw ConfigError(file, line, "confidence", "must be in [0, 1]");
  return v;
}

// Digits only (no sign, no blanks), at most 18 of them: fits std::uint64_t.
std::optional<std::uint64_t> parse_index(const std::string& tok) {
  if (tok.empty() || tok.size() > 18) return std::nullopt;
  std::uint64_t v = 0;
  for (char c : tok) {
    if (c < '0' || c > '9') return std::nullopt;
    v = v * 10 + static_cast<std::uint64_t>(c - '0');
  }
  return v;
}

// One CSV line's fields, each trimmed.
std::vector<std::string> trimmed_fields(const std::string& line) {
  std::vector<std::string> out = split_csv_line(line);
  for (std::string& s : out) s = trim(s);
  return out;
}

ObjectClass class_of(const std::string& tok, const std::string& file, int line) {
  if (tok.empty()) return ObjectClass::kUnknown;
  const std::optional<ObjectClass> c = object_class_from_string(tok);
  if (!c) throw ConfigError(file, line, "class", "unknown class '" + tok.substr(0, 40) + "'");
  return *c;
}

// One KITTI label line in the LiDAR frame; false for a blank or DontCare line.
bool kitti_line(const std::string& text, const std::string& file, int n, Obstacle& o) {
  std::istringstream ls(text);
  std::vector<std::string> tok;
  for (std::string t; ls >> t && tok.size() < 17;) tok.push_back(t);
  if (tok.empty() || tok[0] == "DontCare") return false;
  if (tok.size() != 15 && tok.size() != 16)
    throw ConfigError(file, n, "label",
                      "15 or 16 fields expected (type ... yaw [score]), got " +
                          std::string(tok.size() > 16 ? "more" : std::to_string(tok.size())));
  o.cls = class_of(tok[0], file, n);
  static const char* kIgnored[] = {"truncated", "occluded",   "alpha",      "bbox_left",
                                   "bbox_top",  "bbox_right", "bbox_bottom"};
  for (int i = 0; i < 7; ++i) number(tok[std::size_t(i + 1)], file, n, kIgnored[i], true);
  o.height_m = positive(tok[8], file, n, "h");
  o.width_m = positive(tok[9], file, n, "w");
  o.length_m = positive(tok[10], file, n, "l");
  // KITTI's location is the bottom centre: the box centre is half a height above it.
  o.centre = Eigen::Vector3d(number(tok[11], file, n, "x"), number(tok[12], file, n, "y"),
                             number(tok[13], file, n, "z") + o.height_m / 2.0);
  const double yaw = number(tok[14], file, n, "yaw", true);
  if (!std::isnan(yaw)) o.yaw_rad = yaw;
  o.confidence = tok.size() == 16 ? confidence_of(tok[15], file, n) : 1.0;
  return true;
}

// One CSV data line; returns the frame index.
std::uint64_t csv_line(const std::string& text, const std::string& file, int n, Obstacle& o) {
  const std::vector<std::string> f = trimmed_fields(text);
  if (f.size() != 11)
    throw ConfigError(
        file, n, "line",
        "11 fields expected (" + std::string(kCsvHeader) + "), got " + std::to_string(f.size()));
  const std::optional<std::uint64_t> frame = parse_index(f[0]);
  if (!frame)
    throw ConfigError(file, n, "frame", "not a frame index: '" + f[0].substr(0, 40) + "'");
  const double id = number(f[1], file, n, "id");
  if (id != std::floor(id) || std::abs(id) > 1e9)
    throw ConfigError(file, n, "id", "must be a whole number");
  o.id = static_cast<int>(id);
  o.centre = Eigen::Vector3d(number(f[2], file, n, "x_m"), number(f[3], file, n, "y_m"),
                             number(f[4], file, n, "z_m"));
  o.length_m = positive(f[5], file, n, "length_m");
  o.width_m = positive(f[6], file, n, "width_m");
  o.height_m = positive(f[7], file, n, "height_m");
  if (!f[8].empty()) o.yaw_rad = number(f[8], file, n, "yaw_rad");
  o.cls = class_of(f[9], file, n);
  o.confidence = confidence_of(f[10], file, n);
  return *frame;
}

}  // namespace

const char* to_string(DetectionsFormat f) {
  return f == DetectionsFormat::kCsv ? "csv" : f == DetectionsFormat::kMcap ? "mcap" : "kitti";
}

std::optional<DetectionsFormat> detections_format_from_string(const std::string& s) {
  if (s == "kitti") return DetectionsFormat::kKitti;
  if (s == "csv") return DetectionsFormat::kCsv;
  if (s == "mcap") return DetectionsFormat::kMcap;
  return std::nullopt;
}

ExternalDetections read_detections_text(const std::string& text, const std::string& file_label,
                                        DetectionsFormat format) {
  ExternalDetections out;
  std::istringstream in(text);
  std::string line;
  bool header_seen = false;
  int index_in_file = 0;  // KITTI: obstacles are numbered by line order
  for (int n = 1; std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find('\0') != std::string::npos)
      throw ConfigError(file_label, n, "line", "contains a NUL byte (not a text file)");
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    Obstacle o;
    if (format == DetectionsFormat::kKitti) {
      if (!kitti_line(t, file_label, n, o)) continue;
      o.id = index_in_file++;
      out.by_frame[0].push_back(o);
      out.origin.emplace(0, ExternalDetections::Origin{file_label, 0});
    } else if (!header_seen) {
      std::string h;
      for (char c : t)
        if (!std::isspace(static_cast<unsigned char>(c))) h += c;
      if (h != kCsvHeader)
        throw ConfigError(file_label, n, "header", std::string("expected '") + kCsvHeader + "'");
      header_seen = true;
      continue;
    } else {
      const std::uint64_t frame = csv_line(t, file_label, n, o);
      out.by_frame[frame].push_back(o);
      out.origin.emplace(frame, ExternalDetections::Origin{file_label, n});
    }
    ++out.n_obstacles;
  }
  if (format == DetectionsFormat::kCsv && !header_seen)
    throw ConfigError(file_label, 1, "header", std::string("missing: '") + kCsvHeader + "'");
  return out;
}

ExternalDetections read_detections(const fs::path& path, DetectionsFormat format) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw ConfigError(path.string(), 0, "--detections", "no such path");
  if (format == DetectionsFormat::kCsv) {
    const fs::path file = fs::is_directory(path, ec) ? path / "detections.csv" : path;
    if (!fs::is_regular_file(file, ec))
      throw ConfigError(file.string(), 0, "--detections", "no detections CSV file");
    return read_detections_text(read_file(file, "cannot read the detections file"), file.string(),
                                format);
  }
  if (!fs::is_directory(path, ec))
    throw ConfigError(path.string(), 0, "--detections",
                      "KITTI detections are a folder of NNNNNN.txt files");
  ExternalDetections out;
  std::map<std::uint64_t, fs::path> seen;  // "1.txt" and "000001.txt" are the same frame
  for (const fs::directory_entry& e : fs::directory_iterator(path)) {
    if (e.path().extension() != ".txt") continue;
    const std::optional<std::uint64_t> frame = parse_index(e.path().stem().string());
    if (!frame)
      throw ConfigError(e.path().string(), 0, "file name",
                        "not a frame number (NNNNNN.txt, as frames/NNNNNN.pcd)");
    if (!seen.emplace(*frame, e.path()).second)
      throw ConfigError(e.path().string(), 0, "file name",
                        "same frame as " + seen[*frame].filename().string());
    ExternalDetections one = read_detections_text(
        read_file(e.path(), "cannot read the detections file"), e.path().string(), format);
    std::vector<Obstacle>& dst = out.by_frame[*frame];
    for (auto& [k, obs] : one.by_frame) dst.insert(dst.end(), obs.begin(), obs.end());
    out.origin[*frame] = {e.path().string(), 0};
    out.n_obstacles += one.n_obstacles;
  }
  return out;
}

}  // namespace lb
