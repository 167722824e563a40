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
 * The file is read in bounded chunks (a regular file or stdin, at most the memory budget / 8
 * bytes), its header and counts are checked against the memory budget and the solve's estimated
 * work (sweeps x (S x A + counts)) against the work budget (core/budget.hpp) before anything
 * large is allocated or solved. Returns 0 after a solve (converged or not); 2 on an unreadable,
 * malformed or over-budget file or a bad option; 1 when the output cannot be written or the read
 * failed mid-file; with one line `dodgeball mdp solve: ...` on `err`.
 */
int runMdpSolve(const MdpSolveOptions& options, std::ostream& out, std::ostream& err);

} // namespace dodge::app
