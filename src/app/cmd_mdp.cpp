// `dodgeball mdp solve`: solve a model file with the paper's value iteration.
#include "dodge/app/budget.hpp"
#include "dodge/app/commands.hpp"
#include "dodge/app/mdp_solve.hpp"
#include "dodge/app/options.hpp"

#include <iostream>
#include <memory>

namespace dodge::app {

void addMdpCommands(CLI::App& root, CommandContext& ctx) {
    CLI::App* mdp =
        root.add_subcommand("mdp", "Work with MDP model files (dodgeball-mdp 1 format)");
    mdp->require_subcommand(1);
    auto opts = std::make_shared<MdpSolveOptions>();
    auto gamma = std::make_shared<double>(0.95);
    auto epsilon = std::make_shared<double>(1e-6);
    auto alpha = std::make_shared<double>(0.0);
    CLI::App* solve = mdp->add_subcommand("solve", "Solve a model by value iteration (Jacobi)");
    solve->add_option("FILE", opts->file, "Model file, or - for stdin")->required();
    // The ranges are the learner settings' rows (agent/agent_settings.hpp), as for the game.
    auto* g = checkAgentRange(
        solve->add_option("--gamma", *gamma, "Discount in (0, 1] (overrides the file)"), "gamma");
    auto* e = checkAgentRange(
        solve->add_option("--epsilon", *epsilon, "Stop when the max change <= epsilon"), "epsilon");
    auto* a = checkAgentRange(
        solve->add_option("--alpha", *alpha, "Laplace prior per successor (>= 0)"), "alpha");
    solve->add_option("--max-sweeps", opts->maxSweeps, "Cap on sweeps")
        ->check(CLI::Range(1, 1000000000))
        ->capture_default_str();
    solve->add_flag("--trace", opts->trace, "Print one '# sweep t residual r' line per sweep");
    addMemoryFlag(*solve);
    addWorkFlag(*solve);
    solve->callback([=, &ctx] {
        MdpSolveOptions o = *opts;
        if (g->count() > 0) {
            o.gamma = *gamma;
        }
        if (e->count() > 0) {
            o.epsilon = *epsilon;
        }
        if (a->count() > 0) {
            o.alpha = *alpha;
        }
        ctx.exitCode = runMdpSolve(o, std::cout, std::cerr);
    });
    addMdpExportCommand(*mdp, ctx);
}

} // namespace dodge::app
