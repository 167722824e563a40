/** @file solvePolicy: Gauss-Seidel value iteration with the span stopping rule. */
#include "dodge/learning/policy_solver.hpp"

#include "learning/csr_kernel.hpp"

#include <algorithm>
#include <cassert>
#include <limits>

namespace dodge::learning {

PolicySolution solvePolicy(const LaplaceModel& model,
                           const Rewards& R,
                           const Eigen::VectorXd& warmStart,
                           PolicySolverSettings settings) {
    constexpr double kInf = std::numeric_limits<double>::infinity();
    const std::size_t S = model.stateCount();
    const std::size_t A = model.actionCount();
    assert(settings.gamma > 0.0 && settings.gamma <= 1.0 && settings.epsilon > 0.0);
    assert(static_cast<std::size_t>(R.rows()) == S && static_cast<std::size_t>(R.cols()) == A);
    assert(warmStart.size() == 0 || static_cast<std::size_t>(warmStart.size()) == S);

    PolicySolution sol;
    sol.values = warmStart.size() == 0 ? Eigen::VectorXd::Zero(static_cast<Eigen::Index>(S))
                                       : warmStart;
    sol.span = kInf;
    const std::uint32_t* rowStart = model.rowStart().data();
    const std::uint32_t* cols = model.cols().data();
    const double* w = model.weights().data();
    const double* base = model.base().data();
    const double* r = R.data();
    double* v = sol.values.data();
    const double gamma = settings.gamma;
    const double threshold = settings.epsilon * (1.0 - gamma) / gamma;

    while (sol.sweeps < settings.maxSweeps) {
        double sumV = sol.values.sum(); // exact each sweep; updated incrementally within it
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
        ++sol.sweeps;
        sol.span = hi - lo;
        if (sol.span < threshold) {
            sol.converged = true;
            break;
        }
    }
    sol.policy = greedyPolicy(bellmanQ(model, R, gamma, sol.values));
    return sol;
}

} // namespace dodge::learning
