/** @file solvePolicy: a fast Gauss-Seidel value iteration for computing policies during play. */
#pragma once

#include "dodge/learning/laplace_model.hpp"
#include "dodge/learning/policy.hpp"
#include "dodge/learning/rewards.hpp"

#include <Eigen/Core>
#include <cstddef>

namespace dodge::learning {

/** gamma in (0, 1], epsilon > 0. */
struct PolicySolverSettings {
    double gamma = 0.95;
    double epsilon = 1e-6;
    std::size_t maxSweeps = 100000;
};

struct PolicySolution {
    Eigen::VectorXd values; ///< V after the last sweep (not renormalised)
    Policy policy;          ///< greedy in values, ties to the lowest action index
    std::size_t sweeps = 0;
    double span = 0.0;      ///< span(V_t - V_{t-1}) of the last sweep (+inf if none)
    bool converged = false; ///< the span rule was met before maxSweeps
};

/**
 * Gauss-Seidel sweeps in place (each state's new value is used at once by the states after it),
 * warm-started from `warmStart` (size S; empty means 0), stopped by the relative-value-iteration
 * span rule span(V_t - V_{t-1}) = max(V_t - V_{t-1}) - min(V_t - V_{t-1}) < epsilon (1 - gamma)
 * / gamma, which ignores the uniform drift plain value iteration spends most sweeps on and
 * (Puterman, Thm 6.6.6, for the Jacobi operator) makes the greedy policy epsilon-optimal.
 * Values are not shifted, so they stay comparable with ValueIteration's and serve as the next
 * warm start. At gamma = 1 the threshold is 0: it stops at maxSweeps.
 *
 * Not the paper's algorithm: ValueIteration is, and the debug pane steps that one.
 */
PolicySolution solvePolicy(const LaplaceModel& model,
                           const Rewards& R,
                           const Eigen::VectorXd& warmStart = Eigen::VectorXd(),
                           PolicySolverSettings settings = {});

} // namespace dodge::learning
