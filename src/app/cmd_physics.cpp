#include "commands.hpp"

namespace wavecue::app {
// Filled in by the physics subsystem.
void add_physics_commands(CLI::App& /*app*/) {}
}  // namespace wavecue::app
