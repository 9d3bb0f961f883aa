#pragma once
// A run folder (docs/architecture.md): every file written under a temporary name and renamed
// when complete; run.json says "incomplete" while the run goes on and "complete" last.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace lb {

class RunFolder {
 public:
  // Creates the folder (and parents); writes run.json with status "incomplete".
  RunFolder(std::filesystem::path dir, nlohmann::json info);
  const std::filesystem::path& dir() const { return dir_; }
  std::filesystem::path path(const std::string& name) const { return dir_ / name; }
  // Writes one file of the run atomically.
  void write(const std::string& name, const std::string& contents) const;
  // Adds fields to run.json and rewrites it.
  void update_info(const nlohmann::json& fields);
  // Marks the run complete (the last write of a run).
  void mark_complete();

 private:
  void write_info() const;
  std::filesystem::path dir_;
  nlohmann::json info_;
};

// Reads a run folder's run.json; null when absent or unreadable.
nlohmann::json read_run_info(const std::filesystem::path& dir);

}  // namespace lb
