/** @file Rewards R(s, a): a plain S x A matrix, and builders from experience. */
#pragma once

#include <Eigen/Core>

namespace dodge::learning {

class Experience;

/**
 * An S x A table indexed (s, a). Row-major, so element s * A + a of data() is the same (s, a)
 * as row s * A + a of a LaplaceModel: solvers walk both in one pass. A column-major
 * Eigen::MatrixXd converts implicitly (by copy) wherever one is expected.
 */
using StateActionMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/** R(s, a), S x A. */
using Rewards = StateActionMatrix;

/** R(s, a) = the mean reward observed on (s, a), 0 where never visited. */
Rewards meanRewards(const Experience& experience);

/**
 * log pi(a | s) for the smoothed demonstrator policy pi(a | s) = (n(s, a) + 1) / (n(s) + A),
 * from an S x A matrix of action counts n >= 0. The +1 keeps every log finite, so an action the
 * demonstrator never took is discouraged, not forbidden.
 */
StateActionMatrix imitationLogPolicy(const StateActionMatrix& actionCounts);

/**
 * meanRewards(experience) + lambda * log pi(a | s) (see imitationLogPolicy()). An empty
 * actionCounts (0 x 0) or lambda = 0 adds nothing; otherwise it must be S x A.
 */
Rewards buildRewards(const Experience& experience,
                     double lambda = 0.0,
                     const StateActionMatrix& actionCounts = StateActionMatrix());

} // namespace dodge::learning
