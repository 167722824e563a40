/** How far the learned model has moved since the last solve: the trigger for a re-solve. */
#pragma once

#include "dodge/learning/experience.hpp"
#include "dodge/learning/level_journal.hpp"

#include <cstdint>
#include <vector>

namespace dodge::learning {

/**
 * D = sum over (s, a) changed since the last solve of w(s, a) * KL(T_now(s,a,.) || T_then(s,a,.)),
 * with w(s, a) = N_now(s, a) / (observations recorded), the share of experience on that pair.
 * Exact, in O(successors of the changed pairs): both models give every unobserved successor the
 * same probability (alpha / (N + alpha S)), so the |S| - k unobserved terms collapse into one.
 * Under alpha = 0 a newly seen successor makes the KL infinite, so the trigger smooths with
 * alpha = 1/|S| in that case. Recording the pre-change row costs O(successors) once per pair per
 * solve; the buffers keep their capacity, so steady state does not allocate.
 * Fading (half-life) rescales every pair at once and is not tracked here: the minimum re-solve
 * interval covers it.
 */
class ModelDivergence {
public:
    ModelDivergence(std::size_t S, std::size_t A);

    /** Call before `experience` applies `entry`: a Transition's pair, the first time it changes,
     *  has its counts as of the last solve saved (other entries change nothing here). */
    void beforeApply(const Experience& experience, const JournalEntry& entry);
    /** D against the counts saved since the last reset(). */
    double divergence(const Experience& experience, double alpha) const;
    /** The model was just handed to a solver: changes are counted from here. */
    void reset();
    std::size_t changedPairs() const { return changed_.size(); }
    /** The pairs changed since the last reset(). */
    const ChangedRows& changed() const { return changed_; }

private:
    struct Saved {
        std::uint32_t first = 0; ///< into oldSucc_
        std::uint32_t count = 0;
        double visits = 0;
    };
    std::size_t S_;
    std::size_t A_;
    ChangedRows changed_;
    std::vector<Saved> saved_; ///< per changed_ row, in its order
    std::vector<Experience::Successor> oldSucc_;
};

} // namespace dodge::learning
