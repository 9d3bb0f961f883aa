#include <cctype>
#include <lb/core/folder_name.hpp>

namespace lb {

std::string folder_name_problem(const std::string& name) {
  if (name.empty()) return "must not be empty";
  if (name.size() > 100) return "longer than 100 characters";
  if (name[0] == '.' || name[0] == '-') return "must not start with '.' or '-' (it names a folder)";
  for (const char c : name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '_' && c != '-')
      return std::string("'") + c +
             "' is not allowed: letters, digits, '.', '_' and '-' only "
             "(it names a folder)";
  return "";
}

}  // namespace lb
