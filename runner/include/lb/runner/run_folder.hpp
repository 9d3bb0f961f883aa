#pragma once
// A run folder (docs/architecture.md): every file written under a temporary name and renamed
// when complete; run.json says "incomplete" while the run goes on and "complete" last.
#include <filesystem>
#include <lb/core/folder_name.hpp>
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
  // Marks the run failed with the one-line cause (a library, the disk, SUMO).
  void mark_failed(const std::string& why);
  const nlohmann::json& info() const { return info_; }

 private:
  void write_info() const;
  std::filesystem::path dir_;
  nlohmann::json info_;
};

// Reads a run folder's run.json; null when absent or unreadable.
nlohmann::json read_run_info(const std::filesystem::path& dir);

// Removes the temporaries (".NAME.tmpPID") that a process which died mid-write left under
// dir (recursively); those of live processes are kept. Returns how many were removed.
std::size_t remove_stale_temporaries(const std::filesystem::path& dir);

// A stable hash (FNV-1a 64, 16 hex digits) of a scenario's text, recorded in run.json as
// "scenario_hash" so that --resume can refuse a folder of another scenario.
std::string scenario_hash(const std::string& scenario_text);

// Throws ConfigError naming DIR/run.json and the field "--resume" unless DIR holds a run that
// can be resumed: run.json present, status not "complete", the same scenario_hash.
void check_resumable(const std::filesystem::path& dir, const std::string& hash);

}  // namespace lb
