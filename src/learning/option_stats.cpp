/** @file OptionStats: durations and per-tick reward sums of option executions. */
#include "dodge/learning/option_stats.hpp"

#include <algorithm>
#include <cmath>

namespace dodge::learning {

namespace {
constexpr double kScaleLow = 1e-150;
constexpr double kScaleHigh = 1e150;
} // namespace

OptionStats::OptionStats(std::size_t S, std::size_t A, std::size_t H)
    : S_(S), A_(A), H_(H), dur_(S * A * H, 0.0), rew_(S * A * H, 0.0) {
    assert(H >= 1);
}

void OptionStats::add(std::size_t s, std::size_t o, std::span<const double> rewards, double w) {
    assert(!rewards.empty() && rewards.size() <= H_ && w >= 0.0);
    const double sw = w * invScale_;
    dur_[cell(s, o, rewards.size() - 1)] += sw;
    for (std::size_t t = 0; t < rewards.size(); ++t) {
        rew_[cell(s, o, t)] += sw * rewards[t];
    }
}

void OptionStats::addExecutions(std::size_t s, std::size_t o, std::size_t k, double n) {
    assert(k >= 1 && k <= H_);
    dur_[cell(s, o, k - 1)] += n * invScale_;
}

void OptionStats::addRewardAt(std::size_t s, std::size_t o, std::size_t t, double r) {
    rew_[cell(s, o, t)] += r * invScale_;
}

void OptionStats::setFeatureCount(std::size_t K) {
    K_ = K;
    feat_.assign(S_ * A_ * H_ * K, 0.0);
}

void OptionStats::addFeatures(std::size_t s, std::size_t o, std::span<const double> phi, double w) {
    assert(K_ > 0 && phi.size() % K_ == 0 && phi.size() / K_ >= 1 && phi.size() / K_ <= H_);
    assert(w >= 0.0);
    const double sw = w * invScale_;
    double* out = feat_.data() + cell(s, o, 0) * K_;
    for (std::size_t i = 0; i < phi.size(); ++i) {
        out[i] += sw * phi[i];
    }
}

void OptionStats::addFeatureAt(
    std::size_t s, std::size_t o, std::size_t t, std::size_t k, double v) {
    assert(k < K_);
    feat_[cell(s, o, t) * K_ + k] += v * invScale_;
}

void OptionStats::discountedFeatures(std::size_t s,
                                     std::size_t o,
                                     double gamma,
                                     std::span<double> out) const {
    assert(out.size() == K_);
    std::fill(out.begin(), out.end(), 0.0);
    double n = 0;
    double gt = 1.0;
    for (std::size_t i = 0; i < H_; ++i, gt *= gamma) {
        n += dur_[cell(s, o, i)];
        const double* f = feat_.data() + cell(s, o, i) * K_;
        for (std::size_t k = 0; k < K_; ++k) {
            out[k] += f[k] * gt;
        }
    }
    for (double& v : out) {
        v = n > 0 ? v / n : 0.0;
    }
}

double OptionStats::count(std::size_t s, std::size_t o) const {
    double n = 0;
    for (std::size_t i = 0; i < H_; ++i) {
        n += dur_[cell(s, o, i)];
    }
    return n * scale_;
}

double OptionStats::discount(std::size_t s, std::size_t o, double gamma, double fallback) const {
    double n = 0;
    double g = 0;
    double gk = gamma;
    for (std::size_t i = 0; i < H_; ++i, gk *= gamma) {
        const double d = dur_[cell(s, o, i)];
        n += d;
        g += d * gk;
    }
    return n > 0 ? g / n : fallback;
}

double OptionStats::discountedReward(std::size_t s, std::size_t o, double gamma) const {
    double n = 0;
    double r = 0;
    double gt = 1.0;
    for (std::size_t i = 0; i < H_; ++i, gt *= gamma) {
        n += dur_[cell(s, o, i)];
        r += rew_[cell(s, o, i)] * gt;
    }
    return n > 0 ? r / n : 0.0;
}

double OptionStats::meanDiscount(std::size_t o, double gamma, double fallback) const {
    double n = 0;
    double g = 0;
    for (std::size_t s = 0; s < S_; ++s) {
        double gk = gamma;
        for (std::size_t i = 0; i < H_; ++i, gk *= gamma) {
            const double d = dur_[cell(s, o, i)];
            n += d;
            g += d * gk;
        }
    }
    return n > 0 ? g / n : fallback;
}

void OptionStats::decay(double factor) {
    assert(std::isfinite(factor) && factor > 0.0);
    scale_ *= factor;
    if (scale_ < kScaleLow || scale_ > kScaleHigh) {
        renormalise();
    } else {
        invScale_ = 1.0 / scale_;
    }
}

void OptionStats::renormalise() {
    for (double& d : dur_) {
        d *= scale_;
    }
    for (double& r : rew_) {
        r *= scale_;
    }
    for (double& f : feat_) {
        f *= scale_;
    }
    scale_ = 1.0;
    invScale_ = 1.0;
}

void OptionStats::clear() {
    std::fill(dur_.begin(), dur_.end(), 0.0);
    std::fill(rew_.begin(), rew_.end(), 0.0);
    std::fill(feat_.begin(), feat_.end(), 0.0);
    scale_ = 1.0;
    invScale_ = 1.0;
}

bool OptionStats::touched(std::size_t s, std::size_t o) const {
    for (std::size_t i = 0; i < H_; ++i) {
        if (dur_[cell(s, o, i)] != 0.0 || rew_[cell(s, o, i)] != 0.0) {
            return true;
        }
    }
    return false;
}

} // namespace dodge::learning
