#pragma once
// The one rule for names that become folders under an output folder (runs, suite members, studies).
#include <string>

namespace lb {

// Why `name` cannot be a folder name under an output folder ("" when it can): a run, suite
// member or study is written to OUT/NAME/, so "..", "." and a '/' would leave OUT (issue 26).
// Allowed: 1 to 100 of A-Z a-z 0-9 . _ -, not starting with '.' or '-'.
std::string folder_name_problem(const std::string& name);

}  // namespace lb
