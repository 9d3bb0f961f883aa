#pragma once
// A what-if study (docs/sweeps.md): a base scenario, axes of values for dotted scenario paths,
// and the grid of their cartesian product. Every point's patched scenario is validated by the
// normal scenario loader when the study is loaded, so a bad value fails before anything runs.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace lb {

struct StudyAxis {
  std::string path;                 // dotted scenario path, e.g. "sensors.lidar.rotation_hz"
  std::vector<std::string> values;  // YAML scalars as written (ranges: "%.10g" of each step)
  int line = 0;                     // of the axis key in the study file (1-based)
};

struct StudyOverride {
  std::string path;  // dotted scenario path
  std::string yaml;  // the value (any YAML node), emitted as text
  int line = 0;      // in the study file
};

struct Study {
  std::string name = "study";            // sweep name (the report title, point scenario names)
  std::string file;                      // the study file (or the label given to load_study_text)
  std::string base;                      // the base scenario, absolute
  std::vector<StudyAxis> axes;           // grid order: the first axis varies slowest
  std::vector<StudyOverride> overrides;  // applied to every point before the axis values
  std::vector<std::string> metrics;      // sweep.csv columns (default_study_metrics())
  std::size_t point_count() const;       // product of the axis sizes (1 when no axes)
};

// The point's value on each axis (one per axis). Point I: the last axis varies fastest,
// I = ((i0 * n1 + i1) * n2 + i2) ... for axis value indices i0, i1, ...
std::vector<std::string> study_point_values(const Study& s, std::size_t index);

// The patched scenario of point I as YAML text: the base, then `overrides`, then the axis
// values; `name` becomes "<study>-NNNN"; relative paths (track, lidar model, detector plugin,
// model, weights) made absolute (base's relative to the base file, the study's to the study).
std::string study_point_scenario(const Study& s, std::size_t index);

// Headline metrics when the study names none: availability, recall/precision at 1 m, mean
// x/y localisation offsets (exact ground truth), mean points on target, frames, wall time.
std::vector<std::string> default_study_metrics();

// Both throw ConfigError (file:line:field) on bad input, never crash: unknown path, empty
// axis, bad range, a point whose scenario fails validation, more than kMaxStudyPoints points.
// kStructure checks the study file alone (base present, axes, overrides, metrics) and skips
// the points' scenarios: `sweep --count` at 10,000 points took minutes (~50 ms a point).
enum class StudyChecks { kEveryPoint, kStructure };
Study load_study_file(const std::filesystem::path& path,
                      StudyChecks checks = StudyChecks::kEveryPoint);
Study load_study_text(const std::string& text, const std::string& file_label);

inline constexpr std::size_t kMaxStudyPoints = 10000;

}  // namespace lb
