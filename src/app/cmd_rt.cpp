#include "commands.hpp"

namespace wavecue::app {
// Filled in by the rt subsystem.
void add_rt_commands(CLI::App& /*app*/) {}
}  // namespace wavecue::app
