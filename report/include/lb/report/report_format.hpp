#pragma once
// Small text helpers shared by the report and the comparison: number cells, base64 for data
// URIs (HTML escaping is formats' html_escape).
#include <lb/formats/escape.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace lb::report {

// A number with `decimals` places, or "–" for null / a missing key / not a number.
std::string cell(const nlohmann::json& v, int decimals = 2);
std::string cell(const std::optional<double>& v, int decimals = 2);

// Follows a path of object keys ("exact", "x_loc", "mean_offset_m"); null when any is missing.
nlohmann::json at_path(const nlohmann::json& j, std::initializer_list<const char*> keys);

// "barrier 120, tree 4" from a static_detections block (its "total" left out); "–" if none.
std::string static_detections_text(const nlohmann::json& statics);

// Standard base64 (RFC 4648) with padding.
std::string base64_encode(const std::string& bytes);
// Inverse of base64_encode; nullopt on a character outside the alphabet or a bad length.
std::optional<std::string> base64_decode(const std::string& text);

}  // namespace lb::report
