/** @file The shared Bellman backup over the CSR model. */
#include "learning/csr_kernel.hpp"

#include <cassert>

namespace dodge::learning::detail {

void backupAll(
    const LaplaceModel& model, const Rewards& R, double gamma, const double* v, double* q) {
    const std::size_t S = model.stateCount();
    const std::size_t rows = S * model.actionCount();
    assert(static_cast<std::size_t>(R.size()) == rows);
    const std::uint32_t* rowStart = model.rowStart().data();
    const std::uint32_t* cols = model.cols().data();
    const double* w = model.weights().data();
    const double* base = model.base().data();
    const double* r = R.data();
    double sumV = 0.0;
    for (std::size_t s = 0; s < S; ++s) {
        sumV += v[s];
    }
    for (std::size_t row = 0; row < rows; ++row) {
        const double tv = rowDot(cols, w, v, rowStart[row], rowStart[row + 1]);
        q[row] = r[row] + gamma * (tv + base[row] * sumV);
    }
}

} // namespace dodge::learning::detail
