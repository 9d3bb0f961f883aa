#include <fstream>
#include <lb/core/atomic_file.hpp>
#include <lb/core/error.hpp>
#include <lb/scenarios/run_folder.hpp>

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

}  // namespace lb
