#include "commands.hpp"

namespace wavecue::app {
// Filled in by the safety subsystem.
void add_safety_commands(CLI::App& /*app*/) {}
}  // namespace wavecue::app
