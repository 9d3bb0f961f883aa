#include <fstream>
#include <iterator>
#include <lb/core/error.hpp>
#include <lb/core/read_file.hpp>

namespace lb {

std::optional<std::string> read_file_if_present(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::string read_file(const std::filesystem::path& file, const std::string& what) {
  std::optional<std::string> bytes = read_file_if_present(file);
  if (!bytes) throw ConfigError(file.string(), 0, "", what);
  return std::move(*bytes);
}

}  // namespace lb
