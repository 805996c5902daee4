#include "commands.hpp"

namespace wavecue::app {
// Filled in by the can subsystem.
void add_can_commands(CLI::App& /*app*/) {}
}  // namespace wavecue::app
