// per_frame.csv: one row per (frame, detector); empty cells where a value does not exist.
// The wall time of detect() is in the run's timings.csv (runner/src/detection_stage.cpp),
// so that per_frame.csv is byte-identical for one scenario and seed.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <lb/core/atomic_file.hpp>
#include <lb/core/error.hpp>
#include <lb/eval/results.hpp>
#include <lb/formats/csv.hpp>
#include <sstream>

namespace lb::eval {

namespace {

const char* const kColumns[] = {
    "t_s",         "frame",       "detector",   "phase",    "target_present", "matched",
    "matched_rtk", "failed",      "range_m",    "x_gt_m",   "y_gt_m",         "x_rtk_m",
    "y_rtk_m",     "x_est_m",     "y_est_m",    "l_est_m",  "w_est_m",        "l_gt_m",
    "w_gt_m",      "yaw_est_rad", "yaw_gt_rad", "track_id", "n_obstacles"};
constexpr std::size_t kNumColumns = sizeof(kColumns) / sizeof(kColumns[0]);

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}
std::string fmt(const std::optional<double>& v) { return v ? fmt(*v) : std::string(); }

// The optional double fields in column order from "range_m" to "yaw_gt_rad".
std::optional<double>* opt_fields(FrameRow& r, std::size_t i) {
  std::optional<double>* f[] = {&r.range_m, &r.x_gt_m,      &r.y_gt_m,    &r.x_rtk_m, &r.y_rtk_m,
                                &r.x_est_m, &r.y_est_m,     &r.l_est_m,   &r.w_est_m, &r.l_gt_m,
                                &r.w_gt_m,  &r.yaw_est_rad, &r.yaw_gt_rad};
  return i < 13 ? f[i] : nullptr;
}

double parse_num(const std::string& s, const std::string& file, int line, const char* col) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size()) throw ConfigError(file, line, col, "not a number");
  return v;
}

std::string per_frame_header() {
  std::string out;
  for (std::size_t i = 0; i < kNumColumns; ++i) out += (i ? "," : "") + std::string(kColumns[i]);
  return out + "\n";
}

std::string per_frame_line(FrameRow r) {
  std::string out = fmt(r.t_s) + "," + std::to_string(r.frame) + "," + csv_field(r.detector) + "," +
                    csv_field(r.phase) + ",";
  out += std::string(r.target_present ? "1" : "0") + "," + (r.matched ? "1" : "0") + "," +
         (r.matched_rtk ? "1" : "0") + "," + (r.failed ? "1" : "0");
  for (std::size_t i = 0; i < 13; ++i) out += "," + fmt(*opt_fields(r, i));
  out += "," + (r.track_id ? std::to_string(*r.track_id) : std::string());
  out += "," + std::to_string(r.n_obstacles) + "\n";
  return out;
}

// A header of this version, or of a run written before the wall time moved to timings.csv
// (one more column, frame_ms, ignored).
bool is_per_frame_header(const std::vector<std::string>& cells) {
  return cells.size() == kNumColumns ||
         (cells.size() == kNumColumns + 1 && cells.back() == "frame_ms");
}

}  // namespace

std::string per_frame_csv(const std::vector<FrameRow>& rows) {
  std::string out = per_frame_header();
  for (const FrameRow& r : rows) out += per_frame_line(r);
  return out;
}

PerFrameCsvWriter::PerFrameCsvWriter(const std::filesystem::path& file) : out_(file) {
  out_.stream() << per_frame_header();
}

void PerFrameCsvWriter::append(const FrameRow& r) { out_.stream() << per_frame_line(r); }

void PerFrameCsvWriter::commit() { out_.commit(); }

void write_per_frame_csv(const std::filesystem::path& file, const std::vector<FrameRow>& rows) {
  write_file_atomic(file, per_frame_csv(rows));
}

std::vector<FrameRow> read_per_frame_csv(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw RuntimeError("cannot read " + file.string());
  const std::string name = file.string();
  std::string line;
  const std::vector<std::string> header =
      std::getline(in, line) ? split_csv_line(line) : std::vector<std::string>{};
  if (!is_per_frame_header(header)) throw ConfigError(name, 1, "", "not a per_frame.csv header");
  const std::size_t columns = header.size();
  std::vector<FrameRow> rows;
  for (int ln = 2; std::getline(in, line); ++ln) {
    if (line.empty()) continue;
    const std::vector<std::string> c = split_csv_line(line);
    if (c.size() != columns)
      throw ConfigError(name, ln, "", "expected " + std::to_string(columns) + " columns");
    FrameRow r;
    r.t_s = parse_num(c[0], name, ln, kColumns[0]);
    r.frame = static_cast<std::uint64_t>(parse_num(c[1], name, ln, kColumns[1]));
    r.detector = c[2];
    r.phase = c[3];
    r.target_present = c[4] == "1";
    r.matched = c[5] == "1";
    r.matched_rtk = c[6] == "1";
    r.failed = c[7] == "1";
    for (std::size_t i = 0; i < 13; ++i)
      if (!c[8 + i].empty()) *opt_fields(r, i) = parse_num(c[8 + i], name, ln, kColumns[8 + i]);
    if (!c[21].empty()) r.track_id = static_cast<int>(parse_num(c[21], name, ln, kColumns[21]));
    r.n_obstacles = static_cast<std::size_t>(parse_num(c[22], name, ln, kColumns[22]));
    rows.push_back(std::move(r));
  }
  return rows;
}

}  // namespace lb::eval
