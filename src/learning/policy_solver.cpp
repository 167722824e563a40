/** @file solvePolicy: Jacobi or Gauss-Seidel value iteration with the span stopping rule. */
#include "dodge/learning/policy_solver.hpp"

#include "dodge/learning/value_iteration.hpp"
#include "learning/csr_kernel.hpp"
#include "learning/jacobi_engine.hpp"

#include <algorithm>
#include <cassert>
#include <limits>
#include <optional>
#include <vector>

namespace dodge::learning {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/** One in-place sweep over v; returns span(V_t - V_{t-1}). */
double gaussSeidelSweep(const LaplaceModel& model, const Rewards& R, double gamma, double* v) {
    const std::size_t S = model.stateCount();
    const std::size_t A = model.actionCount();
    const std::uint32_t* rowStart = model.rowStart().data();
    const std::uint32_t* cols = model.cols().data();
    const double* w = model.weights().data();
    const double* base = model.base().data();
    const double* r = R.data();
    double sumV = 0.0; // exact at the start of each sweep, then updated incrementally
    for (std::size_t s = 0; s < S; ++s) {
        sumV += v[s];
    }
    double lo = kInf;
    double hi = -kInf;
    std::size_t row = 0;
    for (std::size_t s = 0; s < S; ++s) {
        double best = -kInf;
        for (std::size_t a = 0; a < A; ++a, ++row) {
            const double tv = detail::rowDot(cols, w, v, rowStart[row], rowStart[row + 1]);
            const double qa = r[row] + gamma * (tv + base[row] * sumV);
            best = qa > best ? qa : best;
        }
        const double d = best - v[s];
        lo = std::min(lo, d);
        hi = std::max(hi, d);
        sumV += d;
        v[s] = best;
    }
    return hi - lo;
}

} // namespace

PolicySolution solvePolicy(const LaplaceModel& model,
                           const Rewards& R,
                           const Eigen::VectorXd& warmStart,
                           PolicySolverSettings settings) {
    const std::size_t S = model.stateCount();
    [[maybe_unused]] const std::size_t A = model.actionCount();
    assert(settings.gamma > 0.0 && settings.gamma <= 1.0 && settings.epsilon > 0.0);
    assert(static_cast<std::size_t>(R.rows()) == S && static_cast<std::size_t>(R.cols()) == A);
    assert(warmStart.size() == 0 || static_cast<std::size_t>(warmStart.size()) == S);
    const double gamma = settings.gamma;
    const double threshold = spanThreshold(settings.epsilon, gamma);

    PolicySolution sol;
    sol.values =
        warmStart.size() == 0 ? Eigen::VectorXd::Zero(static_cast<Eigen::Index>(S)) : warmStart;
    sol.span = kInf;
    const bool jacobi = settings.sweep == PolicySweep::Jacobi;
    Eigen::VectorXd next(jacobi ? sol.values.size() : 0);
    std::optional<detail::JacobiEngine> engine;
    if (jacobi) {
        // Warm-started, the greedy actions are usually settled from the first sweep on.
        engine.emplace(model, R, gamma, warmStart.size() == 0 ? 2 : 0);
    }
    while (sol.sweeps < settings.maxSweeps) {
        if (jacobi) {
            sol.span = engine->sweep(sol.values.data(), next.data()).span();
            sol.values.swap(next);
        } else {
            sol.span = gaussSeidelSweep(model, R, gamma, sol.values.data());
        }
        ++sol.sweeps;
        if (sol.span < threshold) {
            sol.converged = true;
            break;
        }
    }
    if (!sol.values.allFinite()) {
        sol.converged = false; // overflowed to inf or NaN: a NaN span can pass the test
    }
    sol.q = bellmanQ(model, R, gamma, sol.values);
    sol.policy = greedyPolicy(sol.q);
    return sol;
}

} // namespace dodge::learning
