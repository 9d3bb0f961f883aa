// Temporary: command families not yet implemented register nothing. Each owner deletes its
// line here when its apps/cmd_<family>.cpp lands.
#include "commands.hpp"
namespace lb::app {
void add_track_commands(CLI::App&) {}
void add_world_commands(CLI::App&) {}
void add_run_command(CLI::App&) {}
void add_pcap_commands(CLI::App&) {}
}  // namespace lb::app
