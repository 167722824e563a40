/** @file ValueIteration: the paper's Figure 1, steppable one Jacobi sweep at a time. */
#pragma once

#include "dodge/learning/laplace_model.hpp"
#include "dodge/learning/policy.hpp"
#include "dodge/learning/rewards.hpp"

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace dodge::learning {

/** The paper's bound on max_s |V(s) - V*(s)| once value iteration stops at a max change of
 *  `epsilon`: 2 epsilon gamma / (1 - gamma); +inf at gamma = 1. The one copy of the formula. */
double valueBound(double epsilon, double gamma);

/** Which rule stopped a solve: what its residual is, and what its bound bounds. */
enum class StopRule : std::uint8_t {
    /** max_s |V_t(s) - V_{t-1}(s)| <= epsilon: ValueIteration (the paper's) and solveActing.
     *  The residual is that max change; the bound, valueBound(), is on max_s |V(s) - V*(s)|. */
    MaxNorm,
    /** span(V_t - V_{t-1}) < spanThreshold(): solvePolicy, the background solver. The residual
     *  is that span; the bound, epsilon, is on the greedy policy's loss (Puterman, Thm 6.6.6).
     *  V itself is known only up to a near-constant offset. */
    Span,
};

/** solvePolicy()'s span threshold: epsilon (1 - gamma) / gamma (0 at gamma = 1). */
double spanThreshold(double epsilon, double gamma);

/** What the residual of a solve stopped by `rule` was held to: epsilon (MaxNorm, <=) or
 *  spanThreshold() (Span, <). */
double stopThreshold(StopRule rule, double epsilon, double gamma);

/** The bound of a solve stopped by `rule` (see StopRule): the one place that says which. */
double stopBound(StopRule rule, double epsilon, double gamma);

/** Solver settings; gamma in (0, 1], epsilon > 0. */
struct ValueIterationSettings {
    double gamma = 0.95;
    double epsilon = 1e-6;
    std::size_t maxSweeps = 100000;
};

/**
 * Exactly the paper's Figure 1: V_0 = 0, then Jacobi sweeps
 *   Q(s, a) = R(s, a) + gamma * sum_s1 T(s, a, s1) V_{t-1}(s1),   V_t(s) = max_a Q(s, a),
 * stopping once max_s |V_t(s) - V_{t-1}(s)| <= epsilon, when max_s |V_t(s) - V*(s)| < bound().
 *
 * This is the reference path, the one the CLI's `mdp solve` runs and the debug pane steps
 * (step() is one sweep, so a pane can show V_t, Q and the residual as they evolve). For play,
 * solvePolicy() (policy_solver.hpp) is faster: warm-started, with the span stopping rule.
 *
 * Owns its model and rewards (moved or copied in), so nothing dangles after a re-solve.
 * One sweep costs O(nnz + S * A). Before the first sweep: V = 0, Q = 0, policy 0 everywhere,
 * residual +inf.
 */
class ValueIteration {
public:
    ValueIteration(LaplaceModel model, Rewards R, ValueIterationSettings settings = {});

    /** One Jacobi sweep (even if already converged); returns converged(). */
    bool step();
    /**
     * Sweeps until converged() or sweeps() == maxSweeps; returns converged(). The result is that
     * of calling step() until then, bit for bit (values, q, policy, residual history), but
     * faster: once the greedy actions settle, a sweep computes only the Q of each state's max
     * action while a bound proves the others below it (action elimination), and the last
     * sweep's full Q is computed once at the end. 2.7 to 4.2 times faster on the game's
     * models (docs/BENCHMARKS.md).
     */
    bool solve();
    /** V = 0, sweeps 0, residual +inf, history cleared. */
    void reset();
    /** Warm start: like reset() but with V_0 = V (size S). */
    void setValues(const Eigen::VectorXd& V);

    std::size_t sweeps() const { return sweeps_; }
    /** Max-norm change of the last sweep; +inf before the first. */
    double residual() const { return residual_; }
    /** residual() <= epsilon, and V finite. */
    bool converged() const { return !diverged_ && residual_ <= settings_.epsilon; }
    /** V overflowed to inf or NaN (rewards too large for gamma): never converged. A NaN residual
     *  can look small, so this is checked on V itself after step() and solve(). */
    bool diverged() const { return diverged_; }
    /** 2 epsilon gamma / (1 - gamma): the error bound on V once converged; +inf at gamma = 1. */
    double bound() const;
    /** V_t. */
    const Eigen::VectorXd& values() const { return V_; }
    /** Q of the last sweep, S x A. */
    const StateActionMatrix& q() const { return Q_; }
    /** argmax of the last sweep's Q, ties to the lowest action index. */
    const Policy& policy() const { return policy_; }
    /** residual() of every sweep since the last reset(), in order (for a trace). */
    const std::vector<double>& residualHistory() const { return history_; }

    const ValueIterationSettings& settings() const { return settings_; }
    const LaplaceModel& model() const { return model_; }
    const Rewards& rewards() const { return R_; }

private:
    LaplaceModel model_;
    Rewards R_;
    ValueIterationSettings settings_;
    Eigen::VectorXd V_;
    Eigen::VectorXd next_;
    StateActionMatrix Q_;
    Policy policy_;
    std::size_t sweeps_ = 0;
    double residual_;
    bool diverged_ = false;
    std::vector<double> history_;
};

} // namespace dodge::learning
