/** @file Rewards builders. */
#include "dodge/learning/rewards.hpp"

#include "dodge/learning/experience.hpp"

#include <cassert>
#include <cmath>

namespace dodge::learning {

Rewards meanRewards(const Experience& experience) {
    const auto S = static_cast<Eigen::Index>(experience.stateCount());
    const auto A = static_cast<Eigen::Index>(experience.actionCount());
    Rewards R(S, A);
    for (Eigen::Index s = 0; s < S; ++s) {
        for (Eigen::Index a = 0; a < A; ++a) {
            R(s, a) =
                experience.meanReward(static_cast<std::size_t>(s), static_cast<std::size_t>(a));
        }
    }
    return R;
}

StateActionMatrix imitationLogPolicy(const StateActionMatrix& actionCounts) {
    const Eigen::Index A = actionCounts.cols();
    StateActionMatrix L(actionCounts.rows(), A);
    for (Eigen::Index s = 0; s < actionCounts.rows(); ++s) {
        const double ns = actionCounts.row(s).sum();
        const double denom = ns + static_cast<double>(A);
        for (Eigen::Index a = 0; a < A; ++a) {
            assert(actionCounts(s, a) >= 0.0);
            L(s, a) = std::log((actionCounts(s, a) + 1.0) / denom);
        }
    }
    return L;
}

Rewards
buildRewards(const Experience& experience, double lambda, const StateActionMatrix& actionCounts) {
    Rewards R = meanRewards(experience);
    if (lambda != 0.0 && actionCounts.size() > 0) {
        assert(actionCounts.rows() == R.rows() && actionCounts.cols() == R.cols());
        R += lambda * imitationLogPolicy(actionCounts);
    }
    return R;
}

} // namespace dodge::learning
