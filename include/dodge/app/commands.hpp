/** Subcommands register themselves on the root CLI11 app through these hooks. */
#pragma once

#include <CLI/CLI.hpp>

namespace dodge::app {

/** Shared by the subcommands: the exit code the chosen one produced. */
struct CommandContext {
    int exitCode = 0;
};

/** `mdp solve FILE ...`; calls addMdpExportCommand on the `mdp` subcommand. */
void addMdpCommands(CLI::App& root, CommandContext& ctx);
/** `mdp export --save PATH [-o FILE]` (src/app/cmd_save.cpp). */
void addMdpExportCommand(CLI::App& mdp, CommandContext& ctx);
/** `save info PATH` (src/app/cmd_save.cpp). */
void addSaveCommands(CLI::App& root, CommandContext& ctx);
/** `experiment ...` (src/app/cmd_experiment.cpp). */
void addExperimentCommand(CLI::App& root, CommandContext& ctx);
/** `replay FILE [--headless] ...` (src/app/cmd_replay.cpp). */
void addReplayCommand(CLI::App& root, CommandContext& ctx);

} // namespace dodge::app
