/** @file Experience: sparse transition counts with O(1) decay. */
#include "dodge/learning/experience.hpp"

#include <algorithm>
#include <cmath>

namespace dodge::learning {

namespace {
constexpr double kScaleLow = 1e-150;
constexpr double kScaleHigh = 1e150;
} // namespace

Experience::Experience(std::size_t S, std::size_t A) : S_(S), A_(A), rows_(S * A), pairs_(S * A) {
    assert(S < (std::size_t{1} << 32));
}

void Experience::addSuccessor(std::vector<Entry>& succ, std::size_t s1, double w) {
    if (succ.empty()) {
        ++distinctPairs_;
    }
    succ.push_back({static_cast<std::uint32_t>(s1), w});
    ++distinctTransitions_;
}

void Experience::addCount(std::size_t s, std::size_t a, std::size_t s1, double n) {
    assert(s < S_ && a < A_ && s1 < S_ && n >= 0.0);
    const std::size_t row = s * A_ + a;
    const double w = n * invScale_;
    pairs_[row].visits += w;
    std::vector<Entry>& succ = rows_[row];
    for (Entry& e : succ) {
        if (e.s1 == s1) {
            e.count += w;
            return;
        }
    }
    addSuccessor(succ, s1, w);
}

void Experience::addRewardSum(std::size_t s, std::size_t a, double r) {
    assert(s < S_ && a < A_);
    pairs_[s * A_ + a].rewardSum += r * invScale_;
}

void Experience::setFeatureCount(std::size_t K) {
    K_ = K;
    features_.assign(S_ * A_ * K, 0.0);
}

void Experience::addFeatureSum(std::size_t s, std::size_t a, std::size_t k, double v) {
    assert(s < S_ && a < A_ && k < K_);
    features_[(s * A_ + a) * K_ + k] += v * invScale_;
}

void Experience::decay(double factor) {
    assert(std::isfinite(factor) && factor > 0.0);
    scale_ *= factor;
    if (scale_ < kScaleLow || scale_ > kScaleHigh) {
        renormalise();
    } else {
        invScale_ = 1.0 / scale_;
    }
}

void Experience::renormalise() {
    for (std::vector<Entry>& succ : rows_) {
        for (Entry& e : succ) {
            e.count *= scale_;
        }
    }
    for (Pair& p : pairs_) {
        p.visits *= scale_;
        p.rewardSum *= scale_;
    }
    for (double& f : features_) {
        f *= scale_;
    }
    scale_ = 1.0;
    invScale_ = 1.0;
}

void Experience::clear() {
    for (std::vector<Entry>& succ : rows_) {
        succ.clear();
    }
    for (Pair& p : pairs_) {
        p = Pair{};
    }
    std::fill(features_.begin(), features_.end(), 0.0);
    scale_ = 1.0;
    invScale_ = 1.0;
    records_ = 0;
    distinctTransitions_ = 0;
    distinctPairs_ = 0;
}

double Experience::count(std::size_t s, std::size_t a, std::size_t s1) const {
    assert(s < S_ && a < A_ && s1 < S_);
    for (const Entry& e : rows_[s * A_ + a]) {
        if (e.s1 == s1) {
            return e.count * scale_;
        }
    }
    return 0.0;
}

std::vector<TransitionCount> Experience::transitions() const {
    std::vector<TransitionCount> out;
    out.reserve(distinctTransitions_);
    for (std::size_t s = 0; s < S_; ++s) {
        for (std::size_t a = 0; a < A_; ++a) {
            for (const Entry& e : rows_[s * A_ + a]) {
                out.push_back({s, a, e.s1, e.count * scale_});
            }
        }
    }
    return out;
}

} // namespace dodge::learning
