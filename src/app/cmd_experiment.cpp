// Placeholder: `experiment` is registered here by the experiments module.
#include "dodge/app/commands.hpp"

namespace dodge::app {
void addExperimentCommand(CLI::App&, CommandContext&) {}
} // namespace dodge::app
