#include <lb/formats/json_path.hpp>

namespace lb {

const nlohmann::json* find_json_path(const nlohmann::json& node, const std::string& path) {
  if (node.is_object()) {
    for (std::size_t end = path.size(); end != std::string::npos && end > 0;
         end = path.rfind('.', end - 1)) {
      const auto it = node.find(path.substr(0, end));
      if (it == node.end()) continue;
      if (end == path.size()) return &*it;
      if (const nlohmann::json* hit = find_json_path(*it, path.substr(end + 1))) return hit;
    }
    return nullptr;
  }
  if (node.is_array()) {
    const std::size_t dot = path.find('.');
    const std::string head = path.substr(0, dot);
    // At most 9 digits: std::stoul throws beyond unsigned long, and no list is that long.
    if (head.empty() || head.size() > 9 ||
        head.find_first_not_of("0123456789") != std::string::npos)
      return nullptr;
    const std::size_t i = std::stoul(head);
    if (i >= node.size()) return nullptr;
    return dot == std::string::npos ? &node[i] : find_json_path(node[i], path.substr(dot + 1));
  }
  return nullptr;
}

}  // namespace lb
