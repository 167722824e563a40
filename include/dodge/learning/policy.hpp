/** @file Greedy policies and one-step Bellman backups shared by the solvers. */
#pragma once

#include "dodge/learning/laplace_model.hpp"
#include "dodge/learning/rewards.hpp"

#include <Eigen/Core>
#include <cstddef>
#include <vector>

namespace dodge::learning {

/** pi(s): one action index per state. */
using Policy = std::vector<std::size_t>;

/** argmax_a Q(s, a) per row; ties go to the lowest action index so results are reproducible. */
Policy greedyPolicy(const StateActionMatrix& Q);

/** Q(s, a) = R(s, a) + gamma * sum_s1 T(s, a, s1) V(s1), in O(nnz + S * A). */
StateActionMatrix
bellmanQ(const LaplaceModel& model, const Rewards& R, double gamma, const Eigen::VectorXd& V);

} // namespace dodge::learning
