/** @file LaplaceModel: CSR construction and point queries. */
#include "dodge/learning/laplace_model.hpp"

#include "dodge/learning/experience.hpp"

#include <algorithm>
#include <cmath>

namespace dodge::learning {

LaplaceModel::LaplaceModel(const Experience& experience, double alpha)
    : S_(experience.stateCount()), A_(experience.actionCount()), alpha_(alpha) {
    build(experience.transitions());
}

LaplaceModel::LaplaceModel(std::size_t S,
                           std::size_t A,
                           std::span<const TransitionCount> counts,
                           double alpha)
    : S_(S), A_(A), alpha_(alpha) {
    build(std::vector<TransitionCount>(counts.begin(), counts.end()));
}

void LaplaceModel::build(std::vector<TransitionCount> counts) {
    assert(alpha_ >= 0.0 && std::isfinite(alpha_));
    assert(S_ >= 1 && A_ >= 1 && S_ < (std::size_t{1} << 32));
    const std::size_t rows = S_ * A_;
    std::erase_if(counts, [](const TransitionCount& c) { return !(c.n > 0.0); });
    std::sort(
        counts.begin(), counts.end(), [this](const TransitionCount& x, const TransitionCount& y) {
            const std::size_t rx = x.s * A_ + x.a;
            const std::size_t ry = y.s * A_ + y.a;
            return rx != ry ? rx < ry : x.s1 < y.s1;
        });

    rowStart_.assign(rows + 1, 0);
    visits_.assign(rows, 0.0);
    base_.assign(rows, 0.0);
    cols_.clear();
    counts_.clear();
    weights_.clear();
    cols_.reserve(counts.size() + rows / 8);
    counts_.reserve(counts.size() + rows / 8);

    const double alphaS = alpha_ * static_cast<double>(S_);
    std::size_t i = 0;
    for (std::size_t r = 0; r < rows; ++r) {
        rowStart_[r] = static_cast<std::uint32_t>(cols_.size());
        double n = 0.0;
        for (; i < counts.size() && counts[i].s * A_ + counts[i].a == r; ++i) {
            assert(counts[i].s < S_ && counts[i].a < A_ && counts[i].s1 < S_);
            const auto s1 = static_cast<std::uint32_t>(counts[i].s1);
            if (cols_.size() > rowStart_[r] && cols_.back() == s1) { // a repeat: add up
                counts_.back() += counts[i].n;
            } else {
                cols_.push_back(s1);
                counts_.push_back(counts[i].n);
            }
            n += counts[i].n;
        }
        visits_[r] = n;
        const double total = n + alphaS;
        if (total > 0.0) {
            base_[r] = alpha_ / total;
        } else {
            // alpha = 0 and never observed: a self-loop.
            cols_.push_back(static_cast<std::uint32_t>(r / A_));
            counts_.push_back(0.0);
        }
    }
    rowStart_[rows] = static_cast<std::uint32_t>(cols_.size());

    weights_.resize(cols_.size());
    for (std::size_t r = 0; r < rows; ++r) {
        const double total = visits_[r] + alphaS;
        for (std::uint32_t k = rowStart_[r]; k < rowStart_[r + 1]; ++k) {
            weights_[k] = total > 0.0 ? counts_[k] / total : 1.0;
        }
    }
}

double LaplaceModel::prob(std::size_t s, std::size_t a, std::size_t s1) const {
    assert(s < S_ && a < A_ && s1 < S_);
    const std::size_t r = s * A_ + a;
    const auto first = cols_.begin() + rowStart_[r];
    const auto last = cols_.begin() + rowStart_[r + 1];
    const auto it = std::lower_bound(first, last, static_cast<std::uint32_t>(s1));
    const double w =
        (it != last && *it == s1) ? weights_[static_cast<std::size_t>(it - cols_.begin())] : 0.0;
    return w + base_[r];
}

double LaplaceModel::count(std::size_t s, std::size_t a, std::size_t s1) const {
    assert(s < S_ && a < A_ && s1 < S_);
    const std::size_t r = s * A_ + a;
    const auto first = cols_.begin() + rowStart_[r];
    const auto last = cols_.begin() + rowStart_[r + 1];
    const auto it = std::lower_bound(first, last, static_cast<std::uint32_t>(s1));
    return (it != last && *it == s1) ? counts_[static_cast<std::size_t>(it - cols_.begin())] : 0.0;
}

double LaplaceModel::totalVisits(std::size_t s) const {
    assert(s < S_);
    double n = 0.0;
    for (std::size_t a = 0; a < A_; ++a) {
        n += visits_[s * A_ + a];
    }
    return n;
}

} // namespace dodge::learning
