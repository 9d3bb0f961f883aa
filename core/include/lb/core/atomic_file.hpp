#pragma once
// Outputs are written under a temporary name and renamed when complete, so a reader never sees
// a half-written file (DEVELOPERS.md: nothing lost).
#include <filesystem>
#include <fstream>
#include <string>

namespace lb {

// Writes `contents` to `path` atomically (temp file in the same folder, then rename).
// Throws RuntimeError naming the path when the folder is unwritable or the disk is full.
void write_file_atomic(const std::filesystem::path& path, const std::string& contents);

// A stream to a temporary file that becomes `path` on commit(); dropped if never committed.
class AtomicOfstream {
 public:
  explicit AtomicOfstream(std::filesystem::path path, bool binary = false);
  ~AtomicOfstream();
  AtomicOfstream(const AtomicOfstream&) = delete;
  AtomicOfstream& operator=(const AtomicOfstream&) = delete;
  std::ofstream& stream() { return out_; }
  void commit();

 private:
  std::filesystem::path path_;
  std::filesystem::path tmp_;
  std::ofstream out_;
  bool committed_ = false;
};

}  // namespace lb
