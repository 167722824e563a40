/** @file `dodgeball mdp solve`: solve a model file headlessly with the paper's value iteration. */
#pragma once

#include <iosfwd>
#include <optional>
#include <string>

namespace dodge::app {

/** Options of `mdp solve`; a flag that is set overrides the file's setting. */
struct MdpSolveOptions {
    std::string file; ///< path, or "-" for stdin
    std::optional<double> gamma;
    std::optional<double> epsilon;
    std::optional<double> alpha;
    int maxSweeps = 100000;
    bool trace = false;
};

/**
 * Reads a `dodgeball-mdp 1` file, builds the Laplace model, runs Jacobi value iteration
 * (learning::ValueIteration) and prints to `out`:
 *   with trace, first one `# sweep t residual r` line per sweep;
 *   one `s value action` line per state (values %.9g);
 *   `# sweeps N residual R bound B time_ms T converged yes|no` (time excludes parsing).
 * Returns 0 after a solve (converged or not), 2 on an unreadable or malformed file or a bad
 * option, with one line `dodgeball mdp solve: FILE: ...` on `err`.
 */
int runMdpSolve(const MdpSolveOptions& options, std::ostream& out, std::ostream& err);

} // namespace dodge::app
