// Temporary: command families not yet implemented register nothing. Each owner deletes its
// line here when its apps/cmd_<family>.cpp lands.
#include "commands.hpp"
namespace lb::app {
}  // namespace lb::app
