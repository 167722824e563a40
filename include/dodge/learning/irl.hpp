/** @file Maximum causal entropy IRL on a learned (semi-)MDP: soft value iteration, the exact
 *  log-likelihood gradient, and a bounded L-BFGS fit with a Gaussian prior (docs/IRL.md). */
#pragma once

#include "dodge/learning/laplace_model.hpp"
#include "dodge/learning/rewards.hpp"

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace dodge::learning {

/**
 * Reward features phi(s, a) in R^K, one row per (s, a) in the LaplaceModel's row order
 * r = s * A + a: (S * A) x K. For an option (semi-MDP) the row is the option's discounted
 * feature sum E[sum_{t<k} gamma^t phi_t], so that R = Phi w is the option's reward.
 */
using FeatureMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

class Experience;
class OptionStats;

/** Phi(s, a) = featureSum(s, a, .) / visits(s, a), 0 where never visited: a one-tick level's
 *  features from the sums stored at record time (experience.featureCount() columns). */
FeatureMatrix meanFeatures(const Experience& experience);
/** Phi(s, o) = E[sum_{t<k} gamma^t phi_t]: an option level's features (discountedFeatures). */
FeatureMatrix optionFeatures(const OptionStats& options, double gamma);

/** R(s, a) = phi(s, a) . w as an S x A matrix (S = phi.rows() / A). */
Rewards linearRewards(const FeatureMatrix& phi, std::size_t A, const Eigen::VectorXd& w);

/**
 * How the soft backup acts, S x A matrices row-major like Rewards:
 *   Q(s, a) = R(s, a) + discount(s, a) * sum_s1 T(s, a, s1) V(s1),
 *   decide state:  V(s) = tau_s log sum_{a allowed} exp(Q(s, a) / tau_s + logPrior(s, a)),
 *                  pi(a|s) = exp((Q(s, a) - V(s)) / tau_s + logPrior(s, a)),
 *   follow state:  V(s) = sum_a follow(s, a) Q(s, a), pi(.|s) = follow(s, .) (fixed).
 * With logPrior = beta log pi0 this is the game's soft policy pi ∝ pi0^beta exp(Q / tau); with
 * logPrior = 0 it is Ziebart's maximum causal entropy policy. discount(s, a) in [0, 1) is the
 * folded E[gamma^k] of an option, or gamma for one-tick actions; max discount < 1 makes the
 * backup a contraction. A decide state with no allowed action has V = 0 and pi = 0.
 */
struct SoftSpec {
    StateActionMatrix discount;       ///< S x A, each in [0, 1)
    StateActionMatrix allowed;        ///< S x A, > 0 = feasible; empty: every action
    StateActionMatrix logPrior;       ///< S x A, finite where allowed; empty: 0 everywhere
    Eigen::VectorXd tau;              ///< S temperatures > 0, or 1 for every state
    std::vector<std::uint8_t> decide; ///< S, 1 = decide, 0 = follow; empty: every state decides
    StateActionMatrix follow;         ///< S x A distributions, read where decide[s] == 0
};

/** A spec where every state decides over every action, constant discount, uniform prior. */
SoftSpec uniformSoftSpec(std::size_t S, std::size_t A, double discount, double tau);

struct SoftSettings {
    double epsilon = 1e-9; ///< stop when max_s |V_t(s) - V_{t-1}(s)| <= epsilon
    std::size_t maxSweeps = 100000;
};

struct SoftSolution {
    Eigen::VectorXd values;   ///< V, S
    StateActionMatrix q;      ///< Q of the final V, S x A
    StateActionMatrix policy; ///< pi(a|s) of that Q, S x A (rows sum to 1, or 0)
    std::size_t sweeps = 0;
    double residual = 0.0; ///< of the last sweep
    bool converged = false;
};

/** Soft value iteration (Jacobi sweeps from `warm`, empty: 0) over the model's kernel. */
SoftSolution solveSoft(const LaplaceModel& model,
                       const Rewards& R,
                       const SoftSpec& spec,
                       const Eigen::VectorXd& warm = Eigen::VectorXd(),
                       SoftSettings settings = {});

/**
 * The Gaussian prior N(mean, diag(sigma^2)) on the weights and their box [lower, upper]
 * (e.g. the hit weight's upper bound below zero: the NPC never learns to want to be hit).
 * sigma = +inf for a weight leaves it flat. mean must lie in the box.
 */
struct IrlPrior {
    Eigen::VectorXd mean;  ///< w0, K: the hand-set weights
    Eigen::VectorXd sigma; ///< K, > 0
    Eigen::VectorXd lower; ///< K (-inf allowed); empty: no lower bounds
    Eigen::VectorXd upper; ///< K (+inf allowed); empty: no upper bounds
};

/** A prior with one sigma for every weight and no bounds. */
IrlPrior gaussianPrior(const Eigen::VectorXd& mean, double sigma);

/** Where the iterations of one evaluation start: the values V (S) of the soft solve and the
 *  adjoint x (S * A) behind the gradient. Empty: V = 0, x = its source c. From a nearby w
 *  (the previous evaluation, the previous fit) both take far fewer sweeps. */
struct IrlWarmStart {
    Eigen::VectorXd values;
    Eigen::VectorXd adjoint;
};

/** The log-posterior at one w, its exact gradient, and the soft solution it was computed on. */
struct IrlEvaluation {
    /** sum over decide states s and allowed a of n(s, a) log pi_w(a|s). */
    double logLikelihood = 0.0;
    /** -sum_k (w_k - mean_k)^2 / (2 sigma_k^2). */
    double logPrior = 0.0;
    double objective() const { return logLikelihood + logPrior; }
    /** d(logLikelihood + logPrior) / dw, K. */
    Eigen::VectorXd gradient;
    SoftSolution solution;
    /** The adjoint (discounted occupancy) x, S * A, with dL/dw = Phi^T x + the prior's part. */
    Eigen::VectorXd adjoint;
    /** Sweeps of the adjoint iteration. */
    std::size_t adjointSweeps = 0;
    bool adjointConverged = false;
};

/**
 * log p(w | data) up to a constant, and its gradient, for the demonstrator's action counts
 * n(s, a) (S x A; counts in follow states or on actions not allowed are ignored: nothing in w
 * explains them). The gradient is exact up to the solvers' epsilon:
 *   dL/dw = sum_{s,a} n(s, a) (mu(s, a) - sum_a' pi(a'|s) mu(s, a')) / tau_s  -  (w - w0) / sigma^2
 * with mu(s, a) = dQ(s, a)/dw the discounted successor features under pi_w. Rather than K
 * successor-feature solves it runs the adjoint: x = c + (D T Pi)^T x from
 * c(s, a) = (n(s, a) - n(s) pi(a|s)) / tau_s (the empirical state-action counts minus the soft
 * policy's at the same states), a discounted occupancy measure, and dL/dw = Phi^T x:
 * expected feature counts under the soft policy from the empirical state distribution, one
 * sweep per iteration whatever K is.
 */
IrlEvaluation evaluateIrl(const LaplaceModel& model,
                          const FeatureMatrix& phi,
                          const SoftSpec& spec,
                          const StateActionMatrix& counts,
                          const IrlPrior& prior,
                          const Eigen::VectorXd& w,
                          const IrlWarmStart& warm = {},
                          SoftSettings settings = {});

struct IrlSettings {
    /** The soft solves' and the adjoint's stopping rule. The line search compares objectives
     *  that differ by ~gradientTolerance^2 per observation near the optimum, and warm starts
     *  make the solver's error path-dependent noise: 1e-7 already breaks line searches
     *  (docs/IRL.md), 1e-9 does not. */
    SoftSettings soft{1e-9, 100000};
    /** L-BFGS-B iterations; 0 = until converged. */
    int maxIterations = 100;
    /** Stop when the projected gradient of the objective per observation is below this. */
    double gradientTolerance = 1e-5;
    /** L-BFGS memory. */
    int memory = 6;
};

struct IrlResult {
    Eigen::VectorXd weights;
    double objective = 0.0;     ///< logLikelihood + logPrior at weights
    double logLikelihood = 0.0; ///< at weights
    int iterations =
        0; ///< L-BFGS-B iterations of the runs that ended without a line-search failure
    int evaluations = 0; ///< objective + gradient evaluations (soft solves)
    /** max_k of the projected gradient step of the objective per observation at weights. */
    double projectedGradient = 0.0;
    /** projectedGradient <= gradientTolerance (false: stopped by maxIterations, by the
     *  relative-decrease test or by line searches that failed; the best point seen is kept). */
    bool converged = false;
    SoftSolution solution; ///< the soft solution at weights
    /** The best evaluation's values and adjoint: pass them to the next fit. */
    IrlWarmStart warm;
    /** Empty, or why the optimiser gave up (LBFGSpp's line-search message). */
    std::string stopReason;
};

/**
 * Maximise the log-posterior over the box by L-BFGS-B (the Debian-packaged LBFGSpp), from
 * `start` (empty: the prior mean; clamped into the box), the first evaluation warm-started
 * from `warm` and each later one from the one before. With no counts the prior mean is the optimum
 * and is returned unchanged. No I/O.
 */
IrlResult fitIrl(const LaplaceModel& model,
                 const FeatureMatrix& phi,
                 const SoftSpec& spec,
                 const StateActionMatrix& counts,
                 const IrlPrior& prior,
                 IrlSettings settings = {},
                 const Eigen::VectorXd& start = Eigen::VectorXd(),
                 const IrlWarmStart& warm = {});

/**
 * The expected discounted reward V^pi of a fixed stochastic policy (S x A) under R:
 * V = sum_a pi (R + discount T V), Jacobi to epsilon (for measuring learned policies).
 */
Eigen::VectorXd evaluatePolicy(const LaplaceModel& model,
                               const Rewards& R,
                               const StateActionMatrix& discount,
                               const StateActionMatrix& policy,
                               SoftSettings settings = {});

} // namespace dodge::learning
