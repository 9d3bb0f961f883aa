#pragma once
// Reading a whole file into memory: the one helper every loader and report uses (its writer
// counterpart is atomic_file.hpp).
#include <filesystem>
#include <optional>
#include <string>

namespace lb {

// The file's bytes; std::nullopt when it cannot be opened (absent, unreadable). A folder opens
// on Linux and reads as no bytes.
std::optional<std::string> read_file_if_present(const std::filesystem::path& file);

// The file's bytes; ConfigError(file, 0, "", what) when it cannot be opened.
std::string read_file(const std::filesystem::path& file, const std::string& what = "cannot read");

}  // namespace lb
