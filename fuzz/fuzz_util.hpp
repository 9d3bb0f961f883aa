#pragma once
// Shared by the libFuzzer targets (docs/reliability.md): the input goes to a file of this
// process (the parsers take paths, as the binary gives them), the parser runs on it, and the
// two errors a bad file may raise are caught. Anything else (another exception, a sanitizer
// report, a crash) ends the run and libFuzzer keeps the input.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <lb/core/error.hpp>
#include <string>

namespace lb_fuzz {

// One file per process and extension (libFuzzer -jobs/-workers run several processes).
inline std::filesystem::path input_file(const std::uint8_t* data, std::size_t size,
                                        const std::string& extension) {
  const char* dir = std::getenv("LB_FUZZ_TMP");
  const std::filesystem::path p =
      std::filesystem::path(dir ? dir : std::filesystem::temp_directory_path().string()) /
      ("lb_fuzz_" + std::to_string(::getpid()) + extension);
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return p;
}

// Runs `parse`; the expected rejections (bad input, exit 2; a run-time failure, exit 1) end it.
template <class F>
void expect_only_lb_errors(F&& parse) {
  try {
    parse();
  } catch (const lb::ConfigError&) {
  } catch (const lb::RuntimeError&) {
  }
}

}  // namespace lb_fuzz
