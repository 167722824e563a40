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
            if (Q(s, a) > Q(s, best)) { // strict: ties keep the lowest index
                best = a;
            }
        }
        pi[static_cast<std::size_t>(s)] = static_cast<std::size_t>(best);
    }
    return pi;
}

StateActionMatrix
bellmanQ(const LaplaceModel& model, const Rewards& R, double gamma, const Eigen::VectorXd& V) {
    assert(static_cast<std::size_t>(R.rows()) == model.stateCount());
    assert(static_cast<std::size_t>(R.cols()) == model.actionCount());
    assert(static_cast<std::size_t>(V.size()) == model.stateCount());
    StateActionMatrix Q(R.rows(), R.cols());
    detail::backupAll(model, R, gamma, V.data(), Q.data());
    return Q;
}

} // namespace dodge::learning
