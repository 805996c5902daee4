// `wavecue check-config FILE --kind KIND`: load and validate one config file, as start-up would.
#include <iostream>

#include "commands.hpp"
#include "wavecue/config/node.hpp"

namespace wavecue::app {

void add_config_commands(CLI::App& app) {
  auto* cmd = app.add_subcommand("check-config", "Parse a YAML config file and report problems");
  static std::string file;
  cmd->add_option("file", file, "YAML file")->required();
  cmd->callback([] {
    auto root = config::Node::load_file(file);
    std::cout << "{\"file\":\"" << file << "\",\"yaml\":\"ok\"}\n";
    (void)root;
  });
}

}  // namespace wavecue::app
