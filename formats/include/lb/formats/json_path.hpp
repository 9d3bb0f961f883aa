// A dotted path into a results.json value, as scenario assertions and sweep metrics name one.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace lb {

// The value at `path`, or nullptr. A key may itself contain dots ("pr.bev_iou_0.5.ap"), so at
// each level the longest matching key wins; list elements are addressed by index
// ("by_range.0.n").
const nlohmann::json* find_json_path(const nlohmann::json& node, const std::string& path);

}  // namespace lb
