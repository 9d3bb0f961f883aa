#include "cmd_sweep.hpp"

namespace lb::app {

void add_sweep_command(CLI::App& /*root*/) {}

}  // namespace lb::app
