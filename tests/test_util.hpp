#pragma once
// Small helpers shared by the tests.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace lb_test {

// The whole file as bytes ("" when it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace lb_test
