#include "commands.hpp"

namespace wavecue::app {
// Filled in by the cueing subsystem.
void add_cueing_commands(CLI::App& /*app*/) {}
}  // namespace wavecue::app
