/** @file Greedy policy and Bellman backup. */
#include "dodge/learning/policy.hpp"

#include "learning/csr_kernel.hpp"

#include <cassert>

namespace dodge::learning {

Policy greedyPolicy(const StateActionMatrix& Q) {
    Policy pi(static_cast<std::size_t>(Q.rows()), 0);
    for (Eigen::Index s = 0; s < Q.rows(); ++s) {
        Eigen::Index best = 0;
        for (Eigen::Index a = 1; a < Q.cols(); ++a) {
            if (Q(s, a) > Q(s, best)) {
                best = a;
            }
        }
        pi[static_cast<std::size_t>(s)] = static_cast<std::size_t>(best);
    }
    return pi;
}

StateActionMatrix bellmanQ(const LaplaceModel& model,
                           const Rewards& R,
                           double gamma,
                           const Eigen::VectorXd& V) {
    const std::size_t S = model.stateCount();
    const std::size_t A = model.actionCount();
    assert(static_cast<std::size_t>(R.rows()) == S && static_cast<std::size_t>(R.cols()) == A);
    assert(static_cast<std::size_t>(V.size()) == S);
    StateActionMatrix Q(R.rows(), R.cols());
    const std::uint32_t* rowStart = model.rowStart().data();
    const std::uint32_t* cols = model.cols().data();
    const double* w = model.weights().data();
    const double* base = model.base().data();
    const double* r = R.data();
    const double* v = V.data();
    double* q = Q.data();
    const double sumV = V.sum();
    for (std::size_t row = 0; row < S * A; ++row) {
        const double tv = detail::rowDot(cols, w, v, rowStart[row], rowStart[row + 1]);
        q[row] = r[row] + gamma * (tv + base[row] * sumV);
    }
    return Q;
}

} // namespace dodge::learning
