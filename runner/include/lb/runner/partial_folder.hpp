#pragma once
// Output folders of `detect` and `eval` (private to lb_scenarios): written beside their final
// place as `.NAME.partial-PID` and renamed into it when complete, so a reader finds all of an
// output folder or none of it.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace lb::detail {

class PartialFolder {
 public:
  // Creates out's parent and the partial folder beside `out` (RuntimeError when it cannot).
  explicit PartialFolder(const std::filesystem::path& out);
  ~PartialFolder();  // removes the partial folder unless commit() ran
  PartialFolder(const PartialFolder&) = delete;
  PartialFolder& operator=(const PartialFolder&) = delete;

  const std::filesystem::path& path() const { return path_; }
  // Replaces `out` (absent, empty, or an earlier output the caller checked) with the folder.
  void commit();

 private:
  std::filesystem::path out_, path_;
  bool committed_ = false;
};

// Merges `patch` into dir/results.json (RFC 7396 merge patch: objects merged key by key), then
// renders dir's HTML report titled `title`; a report without figures is a warning, not an error.
void patch_results_and_report(const std::filesystem::path& dir, const nlohmann::json& patch,
                              const std::string& title);

}  // namespace lb::detail
