/** @file solvePolicy: fast value iteration with the span stopping rule, for policies in play. */
#pragma once

#include "dodge/learning/laplace_model.hpp"
#include "dodge/learning/policy.hpp"
#include "dodge/learning/rewards.hpp"

#include <Eigen/Core>
#include <cstddef>

namespace dodge::learning {

/** How solvePolicy() sweeps. */
enum class PolicySweep {
    /** All of V_t from V_{t-1}: the shifts V_t - V_{t-1} become uniform as fast as the chain
        mixes, which is what the span rule detects. The fast choice with alpha > 0. */
    Jacobi,
    /** In place: each new value is used at once by the states after it. Contracts faster in the
        max norm, but its shifts stay non-uniform, so the span rule waits for them to vanish. */
    GaussSeidel,
};

/** gamma in (0, 1], epsilon > 0. */
struct PolicySolverSettings {
    double gamma = 0.95;
    double epsilon = 1e-6;
    std::size_t maxSweeps = 100000;
    PolicySweep sweep = PolicySweep::Jacobi;
};

struct PolicySolution {
    /** V after the last sweep. The span rule bounds V - V* only up to a near-constant offset:
        rank states by it, do not read it as V*. */
    Eigen::VectorXd values;
    Policy policy; ///< greedy in values, ties to the lowest action index
    /** bellmanQ(model, R, gamma, values): the Q the policy is greedy in (S x A). */
    StateActionMatrix q;
    std::size_t sweeps = 0;
    double span = 0.0;      ///< span(V_t - V_{t-1}) of the last sweep (+inf if none)
    bool converged = false; ///< the span rule was met before maxSweeps
};

/**
 * Value iteration for play: warm-started from `warmStart` (size S; empty means 0) and stopped by
 * the relative-value-iteration span rule
 *   span(V_t - V_{t-1}) < epsilon * (1 - gamma) / gamma,  span(x) = max_s x(s) - min_s x(s),
 * after which the policy greedy in V_t is epsilon-optimal (Puterman, Thm 6.6.6, Jacobi sweeps).
 * The rule ignores the uniform drift that the paper's max-norm rule spends most of its sweeps
 * waiting out. No reference value is subtracted, so values stay on ValueIteration's scale and
 * serve as the next warm start. At gamma = 1 the threshold is 0: it stops at maxSweeps.
 *
 * Measured on a 1250-state, 4-action model (22k nonzeros, gamma 0.95, epsilon 1e-6), where
 * ValueIteration takes 230-290 sweeps: Jacobi 5 sweeps at alpha = 1, ~80 at alpha = 1/S, ~280 at
 * alpha = 0; Gauss-Seidel ~160-180 at every alpha (its in-place updates keep the shifts uneven).
 * Hence Jacobi is the default, and Gauss-Seidel the better choice at alpha = 0.
 *
 * Not the paper's algorithm: ValueIteration is, and the debug pane steps that one.
 */
PolicySolution solvePolicy(const LaplaceModel& model,
                           const Rewards& R,
                           const Eigen::VectorXd& warmStart = Eigen::VectorXd(),
                           PolicySolverSettings settings = {});

} // namespace dodge::learning
