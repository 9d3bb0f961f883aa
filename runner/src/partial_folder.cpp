#include <lb/runner/partial_folder.hpp>

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <lb/core/atomic_file.hpp>
#include <lb/core/error.hpp>
#include <lb/eval/results.hpp>
#include <lb/report/report.hpp>

namespace lb::detail {
namespace fs = std::filesystem;

PartialFolder::PartialFolder(const fs::path& out)
    : out_(out),
      path_(out.parent_path() /
            ("." + out.filename().string() + ".partial-" + std::to_string(::getpid()))) {
  std::error_code ec;
  fs::create_directories(out_.parent_path(), ec);
  if (ec) throw RuntimeError("cannot create " + out_.parent_path().string() + ": " + ec.message());
  fs::remove_all(path_, ec);
  if (!fs::create_directory(path_, ec))
    throw RuntimeError("cannot create " + path_.string() + ": " + ec.message());
}

PartialFolder::~PartialFolder() {
  std::error_code ec;
  if (!committed_) fs::remove_all(path_, ec);
}

void PartialFolder::commit() {
  std::error_code ec;
  if (fs::exists(out_, ec)) fs::remove_all(out_, ec);
  fs::rename(path_, out_, ec);
  if (ec) throw RuntimeError("cannot move the output to " + out_.string() + ": " + ec.message());
  committed_ = true;
}

void patch_results_and_report(const fs::path& dir, const nlohmann::json& patch,
                              const std::string& title) {
  nlohmann::json results = eval::read_json_file(dir / eval::kResultsJson);
  results.merge_patch(patch);
  write_file_atomic(dir / eval::kResultsJson, results.dump(2) + "\n");
  report::ReportOptions ro;
  ro.title = title;
  const report::ReportResult rr = report::render_report(dir, ro);
  if (!rr.plots_ok) spdlog::warn("report without figures: {}", rr.plot_error);
}

}  // namespace lb::detail
