/** @file Experience: the sparse frequency matrix N(s, a, s1) the learner fills during play. */
#pragma once

#include "dodge/learning/transition_count.hpp"

#include <cassert>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <span>
#include <vector>

namespace dodge::learning {

/**
 * Counts of observed transitions for S states and A actions, plus per (s, a) the visit count
 * N(s, a) = sum_s1 N(s, a, s1) and the sum of observed rewards, each reward weighted like its
 * count, so meanReward() is the weighted running mean.
 *
 * Storage is one small vector of (s1, count) per (s, a), searched linearly: movement reaches only
 * a handful of successors from a pair, so the search is a few compares in one cache line and
 * recording allocates nothing once a successor has been seen. Never dense in S x A x S.
 *
 * decay() fades old experience in O(1): every stored number is kept in units of a global scale,
 * true value = stored * scale. When the scale leaves [1e-150, 1e150] all stored values are
 * renormalised (O(nnz), rare enough to vanish in the amortised cost). Every read returns true
 * values. Counts that fade to zero keep their entry: "distinct" means "ever seen since clear()".
 *
 * Indices are the caller's responsibility: checked by assert in debug builds only.
 */
class Experience {
    struct Entry {
        std::uint32_t s1;
        double count; // scaled
    };

public:
    /** One successor of (s, a) with its true (unscaled) count. */
    struct Successor {
        std::size_t s1;
        double count;
    };

    /** Forward range over the successors of one (s, a), in first-seen order. */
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
            Successor operator*() const { return {p_->s1, p_->count * scale_}; }
            Iterator& operator++() {
                ++p_;
                return *this;
            }
            Iterator operator++(int) {
                Iterator old = *this;
                ++p_;
                return old;
            }
            bool operator==(const Iterator& o) const { return p_ == o.p_; }

        private:
            friend class SuccessorRange;
            Iterator(const Entry* p, double scale) : p_(p), scale_(scale) {}
            const Entry* p_ = nullptr;
            double scale_ = 1.0;
        };

        Iterator begin() const { return {first_, scale_}; }
        Iterator end() const { return {first_ + size_, scale_}; }
        std::size_t size() const { return size_; }
        bool empty() const { return size_ == 0; }

    private:
        friend class Experience;
        SuccessorRange(const Entry* first, std::size_t size, double scale)
            : first_(first), size_(size), scale_(scale) {}
        const Entry* first_;
        std::size_t size_;
        double scale_;
    };

    /** An empty experience over S states and A actions (S < 2^32). */
    Experience(std::size_t S, std::size_t A);

    std::size_t stateCount() const { return S_; }
    std::size_t actionCount() const { return A_; }

    /**
     * Observe s --a--> s1 with the given reward, counted `weight` times (weight >= 0).
     * O(successors of (s, a)); allocates only the first time (s, a, s1) is seen.
     */
    void record(std::size_t s, std::size_t a, std::size_t s1, double reward, double weight = 1.0) {
        assert(s < S_ && a < A_ && s1 < S_ && weight >= 0.0);
        const std::size_t row = s * A_ + a;
        const double w = weight * invScale_;
        Pair& p = pairs_[row];
        p.visits += w;
        p.rewardSum += w * reward;
        ++records_;
        std::vector<Entry>& succ = rows_[row];
        for (Entry& e : succ) {
            if (e.s1 == s1) {
                e.count += w;
                return;
            }
        }
        addSuccessor(succ, s1, w);
    }

    /**
     * Add n to N(s, a, s1) and N(s, a) without touching rewards or recordCount(): for loaders
     * that restore a saved experience (together with addRewardSum() and setRecordCount()).
     */
    void addCount(std::size_t s, std::size_t a, std::size_t s1, double n);
    /** Add r to the reward sum of (s, a): see addCount(). */
    void addRewardSum(std::size_t s, std::size_t a, double r);
    void setRecordCount(std::uint64_t n) { records_ = n; }

    /**
     * @name Reward features (docs/IRL.md): K sums per (s, a) of weight * phi, kept beside the
     * reward sums and decayed with them. Off (K = 0) unless set, so saves and every existing
     * reader are unchanged; nothing here is saved yet.
     */
    ///@{
    /** Keep K feature sums per (s, a), all zero (K = 0: none). */
    void setFeatureCount(std::size_t K);
    std::size_t featureCount() const { return K_; }
    /** Add weight * phi (K entries) to the sums of (s, a): call beside record(), same weight. */
    void
    recordFeatures(std::size_t s, std::size_t a, std::span<const double> phi, double weight = 1.0) {
        assert(s < S_ && a < A_ && phi.size() == K_ && weight >= 0.0);
        const double w = weight * invScale_;
        double* out = features_.data() + (s * A_ + a) * K_;
        for (std::size_t k = 0; k < K_; ++k) {
            out[k] += w * phi[k];
        }
    }
    /** For loaders: add v to feature sum k of (s, a). */
    void addFeatureSum(std::size_t s, std::size_t a, std::size_t k, double v);
    double featureSum(std::size_t s, std::size_t a, std::size_t k) const {
        assert(s < S_ && a < A_ && k < K_);
        return features_[(s * A_ + a) * K_ + k] * scale_;
    }
    ///@}

    /** Multiply every count and reward sum by factor (finite, > 0) in O(1) amortised. */
    void decay(double factor);
    /** Forget everything; keeps S, A and the allocated capacity. */
    void clear();

    /** N(s, a, s1): O(successors of (s, a)). */
    double count(std::size_t s, std::size_t a, std::size_t s1) const;
    /** N(s, a) = sum over s1 of N(s, a, s1). */
    double visits(std::size_t s, std::size_t a) const {
        assert(s < S_ && a < A_);
        return pairs_[s * A_ + a].visits * scale_;
    }
    double rewardSum(std::size_t s, std::size_t a) const {
        assert(s < S_ && a < A_);
        return pairs_[s * A_ + a].rewardSum * scale_;
    }
    /** Weighted mean of the rewards observed on (s, a); 0 if never visited. Decay-invariant. */
    double meanReward(std::size_t s, std::size_t a) const {
        assert(s < S_ && a < A_);
        const Pair& p = pairs_[s * A_ + a];
        return p.visits > 0.0 ? p.rewardSum / p.visits : 0.0;
    }
    SuccessorRange successors(std::size_t s, std::size_t a) const {
        assert(s < S_ && a < A_);
        const std::vector<Entry>& v = rows_[s * A_ + a];
        return {v.data(), v.size(), scale_};
    }

    /** A hint for bulk readers (LaplaceModel): start loading the successors of (s, a). */
    void prefetch(std::size_t s, std::size_t a) const {
        assert(s < S_ && a < A_);
        __builtin_prefetch(rows_[s * A_ + a].data());
    }

    /** Number of record() calls since clear() (not decayed). */
    std::uint64_t recordCount() const { return records_; }
    /** Distinct (s, a, s1) seen since clear(). */
    std::size_t distinctTransitions() const { return distinctTransitions_; }
    /** Distinct (s, a) seen since clear(). */
    std::size_t distinctPairs() const { return distinctPairs_; }

    /** All stored counts as a list (row-major in (s, a), first-seen order within a pair). */
    std::vector<TransitionCount> transitions() const;

private:
    struct Pair {
        double visits = 0.0;    // scaled
        double rewardSum = 0.0; // scaled
    };

    void addSuccessor(std::vector<Entry>& succ, std::size_t s1, double w);
    void renormalise();

    std::size_t S_;
    std::size_t A_;
    std::vector<std::vector<Entry>> rows_; // row s*A + a
    std::vector<Pair> pairs_;              // row s*A + a
    std::size_t K_ = 0;
    std::vector<double> features_; // (s*A + a) * K + k, scaled
    double scale_ = 1.0;
    double invScale_ = 1.0;
    std::uint64_t records_ = 0;
    std::size_t distinctTransitions_ = 0;
    std::size_t distinctPairs_ = 0;
};

} // namespace dodge::learning
