/** The command line: parses flags (CLI11) and dispatches to play, headless, mdp and experiment. */
#pragma once

namespace dodge::app {

/** Runs the program; returns the process exit code (2 for usage errors). */
int runCli(int argc, char** argv);

} // namespace dodge::app
