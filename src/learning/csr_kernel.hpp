/** @file The inner loops every solver shares: CSR rows of the model dotted with V. */
#pragma once

#include "dodge/learning/laplace_model.hpp"
#include "dodge/learning/rewards.hpp"

#include <cstddef>
#include <cstdint>

namespace dodge::learning::detail {

/**
 * sum over k in [j, end) of w[k] * v[cols[k]]. Unrolled by four into two accumulators: rows are
 * short (a handful of successors), so one serial chain of adds would make the loop
 * latency-bound; this keeps it bound by the three loads per entry instead, under -O2 and -O3.
 */
inline double rowDot(const std::uint32_t* cols,
                     const double* w,
                     const double* v,
                     std::uint32_t j,
                     std::uint32_t end) {
    double a0 = 0.0;
    double a1 = 0.0;
    for (; j + 3 < end; j += 4) {
        a0 += w[j] * v[cols[j]] + w[j + 2] * v[cols[j + 2]];
        a1 += w[j + 1] * v[cols[j + 1]] + w[j + 3] * v[cols[j + 3]];
    }
    for (; j < end; ++j) {
        a0 += w[j] * v[cols[j]];
    }
    return a0 + a1;
}

/**
 * q[s*A + a] = R(s, a) + gamma * sum_s1 T(s, a, s1) v[s1] for every row: one branch-free stream
 * over the CSR arrays, O(nnz + S*A). Out of line so that every solver runs the same code.
 */
void backupAll(
    const LaplaceModel& model, const Rewards& R, double gamma, const double* v, double* q);

} // namespace dodge::learning::detail
