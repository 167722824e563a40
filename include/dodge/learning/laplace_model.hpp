/** @file LaplaceModel: transition probabilities from counts with an add-alpha (Laplace) prior. */
#pragma once

#include "dodge/learning/transition_count.hpp"

#include <Eigen/Core>
#include <cassert>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <optional>
#include <span>
#include <vector>

namespace dodge::learning {

/** The Laplace prior per successor when none is given: 1 / |S| (a prior as heavy as one
 *  observation). The one copy of the default: every model of a learner is built with it. */
inline double defaultAlpha(std::size_t states) {
    return 1.0 / static_cast<double>(states);
}
/** `alpha` when given, else defaultAlpha(states). */
inline double alphaOr(std::optional<double> alpha, std::size_t states) {
    return alpha ? *alpha : defaultAlpha(states);
}

class Experience;

/**
 * An immutable snapshot T(s, a, s1) = (N(s, a, s1) + alpha) / (N(s, a) + alpha * S).
 *
 * alpha > 0 is the paper's prior: every T > 0, so every chain is ergodic. With alpha = 0 it is
 * the maximum-likelihood model, and an unobserved (s, a) is a self-loop T(s, a, s) = 1 (as in
 * AI-Toolbox): "nothing known happens" rather than a division by zero.
 *
 * Stored as CSR over rows r = s * A + a holding only the observed successors (sorted by s1),
 * their probabilities' count part N(s, a, s1) / (N(s, a) + alpha S), and per row the prior part
 * base(r) = alpha / (N(s, a) + alpha S), so that
 *   T(s, a, s1) = weight(s1) + base(r),
 *   sum_s1 T(s, a, s1) V(s1) = sum_observed weight V + base(r) * sum_s1 V(s1).
 * Memory O(nnz + S * A); the S x A x S tensor is never built. Rows sum to 1 up to rounding.
 * A self-loop of an unobserved pair under alpha = 0 is stored as one entry of weight 1, count 0.
 */
class LaplaceModel {
public:
    /** One stored successor of (s, a): its count and its full probability T(s, a, s1). */
    struct Successor {
        std::size_t s1;
        double count;
        double prob;
    };

    /** Range over the stored (observed, or self-loop) successors of one (s, a), by s1. */
    class SuccessorRange {
    public:
        class Iterator {
        public:
            using iterator_category = std::forward_iterator_tag;
            using value_type = Successor;
            using difference_type = std::ptrdiff_t;
            using pointer = void;
            using reference = Successor;

            Iterator() = default;
            Successor operator*() const {
                return {m_->cols_[k_], m_->counts_[k_], m_->weights_[k_] + base_};
            }
            Iterator& operator++() {
                ++k_;
                return *this;
            }
            Iterator operator++(int) {
                Iterator old = *this;
                ++k_;
                return old;
            }
            bool operator==(const Iterator& o) const { return k_ == o.k_; }

        private:
            friend class SuccessorRange;
            Iterator(const LaplaceModel* m, std::size_t k, double base)
                : m_(m), k_(k), base_(base) {}
            const LaplaceModel* m_ = nullptr;
            std::size_t k_ = 0;
            double base_ = 0.0;
        };

        Iterator begin() const { return {m_, first_, base_}; }
        Iterator end() const { return {m_, last_, base_}; }
        std::size_t size() const { return last_ - first_; }
        bool empty() const { return first_ == last_; }

    private:
        friend class LaplaceModel;
        SuccessorRange(const LaplaceModel* m, std::size_t first, std::size_t last, double base)
            : m_(m), first_(first), last_(last), base_(base) {}
        const LaplaceModel* m_;
        std::size_t first_;
        std::size_t last_;
        double base_;
    };

    /** Snapshot of an experience's true (decayed) counts; alpha >= 0. */
    LaplaceModel(const Experience& experience, double alpha);

    /**
     * Bring this snapshot of `experience` up to date after changes confined to the rows
     * `changed` (r = s * A + a; any order, repeats allowed): afterwards every array is exactly
     * what LaplaceModel(experience, alpha()) would build. O(changed entries) while no changed
     * row gains or loses a successor; otherwise the CSR arrays are spliced (a copy of the clean
     * runs, O(nnz)) and the slices rebuilt only if a slice's longest row changed. A decay or a
     * clear changes every row: build a new model instead.
     */
    void update(const Experience& experience, std::span<const std::uint32_t> changed);
    /**
     * From a list of counts (any order; repeats add up; zero counts are dropped). S < 2^32,
     * every index in range, every n >= 0 and finite, alpha >= 0.
     */
    LaplaceModel(std::size_t S,
                 std::size_t A,
                 std::span<const TransitionCount> counts,
                 double alpha);

    std::size_t stateCount() const { return S_; }
    std::size_t actionCount() const { return A_; }
    double alpha() const { return alpha_; }
    /** Number of stored entries (observed successors plus alpha = 0 self-loops). */
    std::size_t nonZeros() const { return cols_.size(); }

    /** T(s, a, s1): O(log successors). */
    double prob(std::size_t s, std::size_t a, std::size_t s1) const;
    /** N(s, a, s1). */
    double count(std::size_t s, std::size_t a, std::size_t s1) const;
    /** N(s, a). */
    double visits(std::size_t s, std::size_t a) const {
        assert(s < S_ && a < A_);
        return visits_[s * A_ + a];
    }
    /** sum_a N(s, a). */
    double totalVisits(std::size_t s) const;

    /** sum_s1 T(s, a, s1) V(s1) given sumV = sum_s1 V(s1): O(successors). */
    double expectation(std::size_t s, std::size_t a, const Eigen::VectorXd& V, double sumV) const {
        assert(s < S_ && a < A_ && static_cast<std::size_t>(V.size()) == S_);
        const std::size_t r = s * A_ + a;
        double acc = 0.0;
        for (std::uint32_t k = rowStart_[r]; k < rowStart_[r + 1]; ++k) {
            acc += weights_[k] * V[cols_[k]];
        }
        return acc + base_[r] * sumV;
    }
    /** sum_s1 T(s, a, s1) V(s1): O(S + successors). */
    double expectation(std::size_t s, std::size_t a, const Eigen::VectorXd& V) const {
        return expectation(s, a, V, V.sum());
    }

    SuccessorRange successors(std::size_t s, std::size_t a) const {
        assert(s < S_ && a < A_);
        const std::size_t r = s * A_ + a;
        return {this, rowStart_[r], rowStart_[r + 1], base_[r]};
    }

    /** @name Raw CSR arrays for solvers' inner loops (row r = s * A + a). */
    ///@{
    /** Size S*A + 1; the entries of row r are [rowStart[r], rowStart[r+1]). */
    std::span<const std::uint32_t> rowStart() const { return rowStart_; }
    /** Successor state per entry, ascending within a row. */
    std::span<const std::uint32_t> cols() const { return cols_; }
    /** Count part of T per entry: N(s, a, s1) / (N(s, a) + alpha S) (1 for a self-loop). */
    std::span<const double> weights() const { return weights_; }
    /** Prior part of T per row: alpha / (N(s, a) + alpha S), the same for every s1. */
    std::span<const double> base() const { return base_; }
    ///@}

    /**
     * The same entries laid out for SIMD kernels (SELL-4): rows in slices of four, r = 4k + lane.
     * Slice k owns the groups [start[k], start[k+1]); slot `lane` of group j (index 4j + lane in
     * cols and weights) is entry j - start[k] of row 4k + lane, or, past that row's end, padding
     * of weight 0 and column 0. Within a row the entries keep the CSR order, so a kernel that adds
     * the products lane by lane in slot order gets exactly the sums of a sequential loop over the
     * CSR row. Only full slices are stored: the last (S*A mod 4) rows live in CSR alone.
     */
    struct Slices {
        std::span<const std::uint32_t> start; ///< size count + 1, in groups of four slots
        std::span<const std::uint32_t> cols;  ///< 4 per group
        std::span<const double> weights;      ///< 4 per group
        std::size_t count = 0;                ///< full slices: (S * A) / 4
    };
    Slices slices() const {
        return {sliceStart_, sliceCols_, sliceWeights_, sliceStart_.size() - 1};
    }

    /** Heap bytes held by the model (CSR, per-row arrays and slices), for memory reports. */
    std::size_t memoryBytes() const;

private:
    /** One stored entry of a row being built: successor and count. */
    struct RowEntry {
        std::uint32_t s1;
        double n;
    };
    /** The entries this model stores for experience row (s, a): count > 0, ascending s1. */
    static void gatherRow(const Experience& experience,
                          std::size_t s,
                          std::size_t a,
                          std::vector<RowEntry>& row,
                          std::vector<RowEntry>& scratch);
    void build(std::vector<TransitionCount> counts);
    /** Write row r's entries at k (visits, base, cols, counts, weights); returns the next k. */
    std::uint32_t
    writeRow(std::size_t r, std::span<const RowEntry> row, std::uint32_t k, double alphaS);
    /** Copy CSR row r into its slice lane (padding past its end), the slice's length unchanged. */
    void writeSliceRow(std::size_t r);
    void finish();
    void buildSlices();

    std::size_t S_;
    std::size_t A_;
    double alpha_;
    std::vector<std::uint32_t> rowStart_;
    std::vector<std::uint32_t> cols_;
    std::vector<double> counts_;
    std::vector<double> weights_;
    std::vector<double> base_;
    std::vector<double> visits_;
    std::vector<std::uint32_t> sliceStart_;
    std::vector<std::uint32_t> sliceCols_;
    std::vector<double> sliceWeights_;
};

} // namespace dodge::learning
