/** The command line: parses flags (CLI11) and dispatches to play, headless, mdp and experiment. */
#pragma once

#include <iosfwd>
#include <string>

namespace dodge::app {

/**
 * `--new` in the interactive game over an existing save asks first (issue 12): prints the
 * question on `out` and reads one line from `in`; true only for an answer starting with y or Y.
 * (Headless runs and scripts are not asked.)
 */
bool confirmFresh(const std::string& savePath, std::istream& in, std::ostream& out);

/** Runs the program; returns the process exit code (2 for usage errors). */
int runCli(int argc, char** argv);

} // namespace dodge::app
