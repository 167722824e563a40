/** @file OptionStats: durations and per-tick reward sums of option executions (semi-MDP data). */
#pragma once

#include <cassert>
#include <cstddef>
#include <span>
#include <vector>

namespace dodge::learning {

/**
 * For S states and A options with executions of at most H ticks, per (s, o):
 *   executions(s, o, k)  = how many executions lasted k ticks (k = 1..H),
 *   rewardAt(s, o, t)    = the sum over executions of the reward of their tick t (t = 0..H-1).
 * Both are independent of the discount, so a change of gamma needs no new data:
 *   discount(s, o)        = E[gamma^k]                  (the semi-MDP's folded discount)
 *   discountedReward(s,o) = E[sum_{t<k} gamma^t r_t]    (the option's reward, Sutton et al. 1999)
 * decay() is O(1) amortised, like Experience: stored values are in units of a global scale.
 * Indices are the caller's responsibility (asserted in debug builds).
 */
class OptionStats {
public:
    OptionStats() = default;
    OptionStats(std::size_t S, std::size_t A, std::size_t H);

    std::size_t stateCount() const { return S_; }
    std::size_t optionCount() const { return A_; }
    std::size_t maxTicks() const { return H_; }

    /** One execution of o from s that lasted rewards.size() ticks (1..H), weight w >= 0. */
    void add(std::size_t s, std::size_t o, std::span<const double> rewards, double w = 1.0);
    /** For loaders: add to executions(s, o, k) and to rewardAt(s, o, t) directly. */
    void addExecutions(std::size_t s, std::size_t o, std::size_t k, double n);
    void addRewardAt(std::size_t s, std::size_t o, std::size_t t, double r);

    double executions(std::size_t s, std::size_t o, std::size_t k) const {
        assert(k >= 1 && k <= H_);
        return dur_[cell(s, o, k - 1)] * scale_;
    }
    double rewardAt(std::size_t s, std::size_t o, std::size_t t) const {
        assert(t < H_);
        return rew_[cell(s, o, t)] * scale_;
    }
    /** sum_k executions(s, o, k). */
    double count(std::size_t s, std::size_t o) const;
    /** E[gamma^k] over the executions of (s, o); `fallback` when there are none. */
    double discount(std::size_t s, std::size_t o, double gamma, double fallback) const;
    /** E[sum_{t<k} gamma^t r_t] over the executions of (s, o); 0 when there are none. */
    double discountedReward(std::size_t s, std::size_t o, double gamma) const;
    /** E[gamma^k] over every execution of option o in any state; `fallback` when none. */
    double meanDiscount(std::size_t o, double gamma, double fallback) const;

    /**
     * @name Reward features per tick (docs/IRL.md): featureAt(s, o, t, k) = the sum over
     * executions of feature k at their tick t, beside rewardAt() and decayed with it. Off
     * (K = 0) unless set; nothing here is saved yet.
     */
    ///@{
    /** Keep K features per (s, o, t), all zero (K = 0: none). */
    void setFeatureCount(std::size_t K);
    std::size_t featureCount() const { return K_; }
    /** One execution's features, tick-major (phi.size() = ticks * K, ticks 1..H): call beside
     *  add() with the same weight. */
    void addFeatures(std::size_t s, std::size_t o, std::span<const double> phi, double w = 1.0);
    /** For loaders: add v to featureAt(s, o, t, k). */
    void addFeatureAt(std::size_t s, std::size_t o, std::size_t t, std::size_t k, double v);
    double featureAt(std::size_t s, std::size_t o, std::size_t t, std::size_t k) const {
        assert(k < K_);
        return feat_[cell(s, o, t) * K_ + k] * scale_;
    }
    /** E[sum_{t<k} gamma^t phi_t] over the executions of (s, o) into out (K); 0 when none. */
    void
    discountedFeatures(std::size_t s, std::size_t o, double gamma, std::span<double> out) const;
    ///@}

    void decay(double factor);
    void clear();
    /** True when (s, o) has any stored value (for sparse writers). */
    bool touched(std::size_t s, std::size_t o) const;

private:
    std::size_t cell(std::size_t s, std::size_t o, std::size_t i) const {
        assert(s < S_ && o < A_ && i < H_);
        return (s * A_ + o) * H_ + i;
    }
    void renormalise();

    std::size_t S_ = 0;
    std::size_t A_ = 0;
    std::size_t H_ = 0;
    std::vector<double> dur_; ///< (s, o, k-1), scaled
    std::vector<double> rew_; ///< (s, o, t), scaled
    std::size_t K_ = 0;
    std::vector<double> feat_; ///< (s, o, t) * K + k, scaled
    double scale_ = 1.0;
    double invScale_ = 1.0;
};

} // namespace dodge::learning
