#pragma once
// A small CSV table reader for the run folder's own files (gt.csv, gnss.csv, trajectories.csv,
// per_frame.csv): a header row, columns looked up by name, numbers checked, errors as
// ConfigError naming the file, line and column. Shared by offline evaluation and MCAP export.
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <lb/core/error.hpp>
#include <lb/formats/csv.hpp>
#include <map>
#include <string>
#include <vector>

namespace lb::detail {

// A CSV file with a header: rows as fields, columns looked up by name.
struct Csv {
  std::string file;
  std::map<std::string, std::size_t> col;
  std::vector<std::vector<std::string>> rows;
  std::vector<int> lines;  // 1-based file line of each row

  bool has(const std::string& name) const { return col.count(name) != 0; }
  std::size_t index(const std::string& name) const {
    const auto it = col.find(name);
    if (it == col.end()) throw ConfigError(file, 1, name, "column missing from the header");
    return it->second;
  }
  double num(std::size_t r, std::size_t c, const std::string& field) const {
    try {
      std::size_t used = 0;
      const double v = std::stod(rows[r][c], &used);
      if (used == rows[r][c].size()) return v;
    } catch (const std::exception&) {
    }
    throw ConfigError(file, lines[r], field, "not a number: '" + rows[r][c] + "'");
  }
  // A whole number in [0, max], checked before any cast (a corrupt file must not reach one).
  std::uint64_t count(std::size_t r, std::size_t c, const std::string& field,
                      double max = 4294967295.0) const {
    const double v = num(r, c, field);
    if (!(v >= 0.0 && v <= max) || v != std::floor(v))
      throw ConfigError(file, lines[r], field,
                        "not a whole number in 0.." + std::to_string(std::uint64_t(max)) + ": '" +
                            rows[r][c] + "'");
    return static_cast<std::uint64_t>(v);
  }
};

inline Csv read_csv(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path.string(), 0, "", "cannot read");
  Csv csv{path.string(), {}, {}, {}};
  std::string line;
  if (!std::getline(in, line)) throw ConfigError(csv.file, 1, "header", "empty file");
  const std::vector<std::string> head = split_csv_line(line);
  for (std::size_t i = 0; i < head.size(); ++i) csv.col[head[i]] = i;
  for (int n = 2; std::getline(in, line); ++n) {
    if (line.empty() || line == "\r") continue;
    csv.rows.push_back(split_csv_line(line));
    if (csv.rows.back().size() != head.size())
      throw ConfigError(csv.file, n, "line",
                        std::to_string(head.size()) + " fields expected, got " +
                            std::to_string(csv.rows.back().size()));
    csv.lines.push_back(n);
  }
  return csv;
}

}  // namespace lb::detail
