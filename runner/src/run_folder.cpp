#include <signal.h>
#include <cctype>

#include <cerrno>
#include <cinttypes>
#include <cstdio>
#include <fstream>
#include <lb/core/atomic_file.hpp>
#include <lb/core/error.hpp>
#include <lb/runner/run_folder.hpp>
#include <vector>

namespace lb {

RunFolder::RunFolder(std::filesystem::path dir, nlohmann::json info)
    : dir_(std::move(dir)), info_(std::move(info)) {
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec) throw RuntimeError("cannot create run folder " + dir_.string() + ": " + ec.message());
  info_["status"] = "incomplete";
  write_info();
}

void RunFolder::write(const std::string& name, const std::string& contents) const {
  write_file_atomic(path(name), contents);
}

void RunFolder::update_info(const nlohmann::json& fields) {
  info_.update(fields);
  write_info();
}

void RunFolder::mark_complete() {
  info_["status"] = "complete";
  write_info();
}

void RunFolder::mark_failed(const std::string& why) {
  info_["status"] = "failed";
  info_["error"] = why;
  write_info();
}

void RunFolder::write_info() const { write("run.json", info_.dump(2) + "\n"); }

nlohmann::json read_run_info(const std::filesystem::path& dir) {
  std::ifstream in(dir / "run.json");
  if (!in) return nullptr;
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception&) {
    return nullptr;
  }
}

std::size_t remove_stale_temporaries(const std::filesystem::path& dir) {
  std::size_t n = 0;
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return 0;
  std::vector<std::filesystem::path> stale;
  for (auto it = std::filesystem::recursive_directory_iterator(dir, ec);
       !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const size_t at = name.rfind(".tmp");
    if (name.empty() || name[0] != '.' || at == std::string::npos || at + 4 >= name.size())
      continue;
    const std::string pid = name.substr(at + 4);
    if (pid.find_first_not_of("0123456789") != std::string::npos) continue;
    // kill(pid, 0) fails with ESRCH when no such process is alive.
    if (::kill(static_cast<pid_t>(std::stol(pid)), 0) != 0 && errno == ESRCH)
      stale.push_back(it->path());
  }
  for (const auto& p : stale) n += std::filesystem::remove(p, ec) ? 1 : 0;
  return n;
}

std::string scenario_hash(const std::string& scenario_text) {
  std::uint64_t h = 1469598103934665603ULL;
  for (const unsigned char c : scenario_text) h = (h ^ c) * 1099511628211ULL;
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016" PRIx64, h);
  return buf;
}

void check_resumable(const std::filesystem::path& dir, const std::string& hash) {
  const std::string file = (dir / "run.json").string();
  const auto refuse = [&](const std::string& why) { throw ConfigError(file, 0, "--resume", why); };
  if (!std::filesystem::exists(dir / "run.json")) refuse("no run to resume in " + dir.string());
  const nlohmann::json info = read_run_info(dir);
  if (!info.is_object()) refuse("unreadable run.json: nothing to resume");
  if (info.value("status", "") == "complete") refuse("the run is complete: nothing to resume");
  if (info.value("scenario_hash", "") != hash)
    refuse("the folder holds a run of another scenario (scenario_hash " +
           info.value("scenario_hash", std::string("none")) + ", this one " + hash + ")");
}

}  // namespace lb
