#include "cmd_eval.hpp"

namespace lb::app {

void add_eval_command(CLI::App& /*root*/) {}

}  // namespace lb::app
