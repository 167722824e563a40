/** @file JacobiEngine: plain Jacobi sweeps, bit for bit, without the Q no max can come from. */
#pragma once

#include "dodge/learning/laplace_model.hpp"
#include "dodge/learning/rewards.hpp"
#include "learning/csr_kernel.hpp"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace dodge::learning::detail {

/**
 * Runs Jacobi sweeps V_t(s) = max_a Q_t(s, a), Q_t = R + gamma T V_{t-1}, and returns every V_t
 * bit for bit as a plain sweep (backupAll() then the max) would; but once the greedy actions have
 * settled it computes, per state, only the Q of the action that is the max and skips the others
 * while a bound proves they are below it (action elimination, MacQueen 1967):
 *
 *   Q_t(s, a) - Q_{t-1}(s, a) = gamma T(s, a, .) (V_{t-1} - V_{t-2}) <= gamma max(V_{t-1} -
 * V_{t-2}),
 *
 * so a row whose Q was q0 at sweep t0 is at most q0 + C_t - C_t0 at sweep t, with C_t the sum of
 * gamma max(V_u - V_{u-1}) over u < t. While that (plus a 1e-12 relative margin for rounding) is
 * below the computed max, the row cannot be the max, nor tie with it. A state whose bound fails
 * is evaluated in full in that sweep, so the result never depends on the bound being tight; it
 * only costs time. Rows that tie with the max are kept unless they are identical to it (the same
 * R, prior and entries, so always the same Q: a lower index never loses a tie to them).
 *
 * Why it pays: after the first few dozen of the paper's ~250 sweeps the policy no longer changes,
 * and its rows hold about a third of the model's entries (none at all where the best action is
 * an untried one, the prior's average), while the max-norm stop still waits for the uniform drift
 * of V to fall below epsilon.
 *
 * Every Q is computed by kernels that round each row identically (rowDotInOrder order), so
 * which kernel computed a row never shows in the result.
 */
class JacobiEngine {
public:
    struct Sweep {
        double lo = 0.0; ///< min over s of V_t(s) - V_{t-1}(s)
        double hi = 0.0; ///< max over s of V_t(s) - V_{t-1}(s)
        double residual() const { return std::max(hi, -lo); }
        double span() const { return hi - lo; }
    };

    /**
     * The engine keeps references: model and R must outlive it. It restricts sweeps once the
     * argmax of every state has not changed for `settle` full sweeps in a row (0: right after
     * the first sweep, for warm starts). Only speed depends on it, never the result.
     */
    JacobiEngine(const LaplaceModel& model, const Rewards& R, double gamma, std::size_t settle = 2);

    /** One sweep: out = V_t from v = V_{t-1} (both size S, distinct). */
    Sweep sweep(const double* v, double* out);

    std::size_t fullSweeps() const { return fullSweeps_; }
    std::size_t restrictedSweeps() const { return restrictedSweeps_; }
    /** States evaluated in full inside restricted sweeps (bound failed, or ties). */
    std::size_t stateEvaluations() const { return evaluations_; }
    /** Slots (entries plus padding) the restricted sweeps gather per sweep. */
    std::size_t restrictedSlots() const { return slices_.slots(); }

private:
    enum Kind : std::uint8_t { kRestricted, kDirty, kMulti };

    Sweep fullSweep(const double* v, double sumV, double* out);
    Sweep restrictedSweep(const double* v, double sumV, double* out);
    /** From the Q of all rows of s: record its max row and bound; returns the max. */
    double checkpoint(std::size_t s, const double* qs, bool& multi);
    /** All rows of s from v, then checkpoint(); kind becomes kDirty or kMulti. */
    double evaluate(std::size_t s, const double* v, double sumV);
    void enterRestricted();
    void rebuild();
    bool sameRow(std::size_t r1, std::size_t r2) const;

    const LaplaceModel& model_;
    const Rewards& R_;
    double gamma_;
    std::size_t S_;
    std::size_t A_;
    std::vector<double> q_;             ///< every row's Q in full sweeps; scratch otherwise
    std::vector<std::uint32_t> argmax_; ///< per state, of the last full sweep
    std::size_t settle_;                ///< see the constructor
    std::size_t stable_ = 0;            ///< full sweeps in a row without an argmax change
    double C_ = 0.0;                    ///< sum of gamma max(V_u - V_{u-1}) so far
    bool restricted_ = false;
    std::vector<std::uint32_t> pol_; ///< per state: the row of its max at the checkpoint
    std::vector<double> limit_; ///< per state: max Q of its other rows minus C then; -inf: skip
    std::vector<double> held_;  ///< per state: the same, from its last checkpoint
    std::vector<std::uint32_t> failed_;   ///< scratch: states whose bound failed this sweep
    std::vector<std::uint8_t> kind_;      ///< per state
    std::vector<std::uint32_t> pending_;  ///< the kDirty and kMulti states
    std::vector<std::uint32_t> lanes_;    ///< scratch for rebuild()
    std::vector<std::uint32_t> laneRows_; ///< scratch for rebuild()
    RowSlices slices_;                    ///< the kRestricted states' max rows
    std::size_t fullSweeps_ = 0;
    std::size_t restrictedSweeps_ = 0;
    std::size_t evaluations_ = 0;
};

} // namespace dodge::learning::detail
