/** @file solveActing: value iteration that backs up exactly what the agent acts on. */
#pragma once

#include "dodge/learning/laplace_model.hpp"
#include "dodge/learning/policy.hpp"
#include "dodge/learning/rewards.hpp"

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace dodge::learning {

/**
 * How each state is backed up, S x A each (row-major like Rewards):
 *  - a *decide* state (decide[s] = 1) acts by actingDistribution() over the actions with
 *    allowed(s, a) > 0, weighted by prior(s, a) (the player's frequencies to a power beta);
 *  - a *follow* state (decide[s] = 0) is one where something else picks the move (the FSM
 *    fallback, or the other level): it backs up the fixed distribution follow(s, .).
 * valueLoss = delta >= 0: the stochastic policy may cost at most delta in expected Q per
 * decision (0 = greedy, ties broken towards the larger prior, then the lower index).
 */
struct ActingSpec {
    StateActionMatrix allowed;
    StateActionMatrix prior;
    StateActionMatrix follow;
    std::vector<std::uint8_t> decide;
    double valueLoss = 0.0;
};

/**
 * The acting distribution in one state. Over the allowed actions, with p = prior normalised
 * (uniform if the prior is zero there), and m = max q:
 *   pi(a) ∝ p(a) exp((q(a) - m) / tau)  with tau the largest temperature whose expected loss
 *   m - sum pi q <= valueLoss (bisection on log tau; tau = inf, i.e. pi = p, when p itself loses
 *   no more than valueLoss). Near a ball the Q gaps are large, so tau is small and pi greedy;
 *   when calm the gaps are small and pi reproduces the player's frequencies. A temperature in
 *   reward units per state: one global tau would be either greedy when calm or reckless near
 *   a ball. `out` gets probabilities (0 where not allowed); every span has A entries. If no
 *   action is allowed, out is all zero.
 */
void actingDistribution(std::span<const double> q,
                        std::span<const double> allowed,
                        std::span<const double> prior,
                        double valueLoss,
                        std::span<double> out);

struct ActingSettings {
    double epsilon = 1e-6;
    std::size_t maxSweeps = 20000;
};

struct ActingSolution {
    Eigen::VectorXd values;
    StateActionMatrix q;
    /** The most probable action of the acting distribution (decide states) or of the follow
     *  distribution; for display and for saves' policy field. */
    Policy policy;
    std::size_t sweeps = 0;
    double residual = 0.0; ///< max_s |V_t(s) - V_{t-1}(s)| of the last sweep (+inf if none)
    bool converged = false;
    bool diverged = false; ///< V overflowed to inf/NaN
};

/**
 * Semi-MDP value iteration with a per-(s, a) folded discount (Sutton, Precup & Singh 1999):
 *   Q(s, a) = R(s, a) + discount(s, a) * sum_s1 T(s, a, s1) V(s1),
 *   V(s)    = sum_a pi(a|s) Q(s, a),   pi = actingDistribution (decide) or follow (follow),
 * Jacobi sweeps from `warm` (empty: 0) until the max-norm residual <= epsilon (the span rule
 * assumes one global gamma, so it does not apply here). discount(s, a) = E[gamma^k] <= gamma < 1
 * makes the greedy operator a contraction; with valueLoss > 0 each backup is within valueLoss of
 * it. With discount = gamma everywhere, every state deciding over every action and valueLoss 0,
 * this is the paper's value iteration (ties aside).
 */
ActingSolution solveActing(const LaplaceModel& model,
                           const Rewards& R,
                           const StateActionMatrix& discount,
                           const ActingSpec& spec,
                           const Eigen::VectorXd& warm = Eigen::VectorXd(),
                           ActingSettings settings = {});

} // namespace dodge::learning
