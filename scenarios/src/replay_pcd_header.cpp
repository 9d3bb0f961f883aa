// A PCD header check before PCL reads the file: PCL 1.13's PCDReader crashes (SIGSEGV) on some
// malformed headers (e.g. a text file without DATA) instead of returning an error.
// Header layout: PCD file format v0.7 (pointclouds.org, "The PCD file format").
#include <fstream>
#include <lb/core/error.hpp>
#include <lb/scenarios/replay.hpp>
#include <map>
#include <sstream>

namespace lb {

namespace {

bool is_count(const std::string& s) {
  return !s.empty() && s.size() < 12 && s.find_first_not_of("0123456789") == std::string::npos;
}

}  // namespace

void check_pcd_header(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  const std::string f = file.string();
  if (!in) throw ConfigError(f, 0, "", "cannot read the PCD file");
  std::map<std::string, std::vector<std::string>> kv;
  std::map<std::string, int> line_of;
  std::string line;
  for (int n = 1; n <= 100 && std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream ls(line);
    std::string key;
    if (!(ls >> key) || key[0] == '#') continue;
    static const char* const kKeys[] = {"VERSION", "FIELDS", "SIZE",      "TYPE",   "COUNT",
                                        "WIDTH",   "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};
    bool known = false;
    for (const char* k : kKeys) known = known || key == k;
    if (!known) throw ConfigError(f, n, key, "not a PCD header line (bad PCD header)");
    std::vector<std::string> values;
    for (std::string v; ls >> v;) values.push_back(v);
    kv[key] = values;
    line_of[key] = n;
    if (key == "DATA") break;
  }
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
      throw ConfigError(f, line_of[key], key,
                        std::to_string(kv[key].size()) + " values for " + std::to_string(n_fields) +
                            " FIELDS (bad PCD header)");
  }
  for (const char* key : {"WIDTH", "HEIGHT", "POINTS"}) {
    if (!kv.count(key) && std::string(key) != "WIDTH") continue;
    if (need(key).size() != 1 || !is_count(kv[key][0]))
      throw ConfigError(f, line_of[key], key, "not a whole number (bad PCD header)");
  }
  const std::string data = need("DATA")[0];
  if (data != "ascii" && data != "binary" && data != "binary_compressed")
    throw ConfigError(f, line_of["DATA"], "DATA",
                      "'" + data + "': expected ascii, binary or binary_compressed");
}

}  // namespace lb
