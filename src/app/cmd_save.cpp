// Placeholder: `save info` and `mdp export` are registered here by the saves module.
#include "dodge/app/commands.hpp"

namespace dodge::app {
void addMdpExportCommand(CLI::App&, CommandContext&) {}
void addSaveCommands(CLI::App&, CommandContext&) {}
} // namespace dodge::app
