#include "commands.hpp"

namespace wavecue::app {
// Filled in by the motion subsystem.
void add_motion_commands(CLI::App& /*app*/) {}
}  // namespace wavecue::app
