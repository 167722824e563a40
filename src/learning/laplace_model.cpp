/** @file LaplaceModel: CSR construction and point queries. */
#include "dodge/learning/laplace_model.hpp"

#include "dodge/learning/experience.hpp"

#include <algorithm>
#include <cmath>

namespace dodge::learning {

LaplaceModel::LaplaceModel(const Experience& experience, double alpha)
    : S_(experience.stateCount()), A_(experience.actionCount()), alpha_(alpha) {
    // The experience is already grouped by row: sort each row's few successors on their own
    // instead of the whole list (O(nnz), no list of TransitionCount), and fill the weights in the
    // same pass. The arrays come out exactly as build() makes them.
    assert(alpha_ >= 0.0 && std::isfinite(alpha_));
    assert(S_ >= 1 && A_ >= 1 && S_ < (std::size_t{1} << 32));
    const std::size_t rows = S_ * A_;
    rowStart_.resize(rows + 1);
    visits_.resize(rows);
    base_.resize(rows);
    const std::size_t most = experience.distinctTransitions() + (alpha_ > 0.0 ? 0 : rows);
    cols_.resize(most);
    counts_.resize(most);
    weights_.resize(most);
    const double alphaS = alpha_ * static_cast<double>(S_);
    constexpr std::size_t kAhead = 16; // rows: each one's successors are a separate allocation
    struct Entry {
        std::uint32_t s1;
        double n;
    };
    std::vector<Entry> row;
    std::vector<Entry> ranked;
    std::uint32_t k = 0;
    for (std::size_t s = 0; s < S_; ++s) {
        for (std::size_t a = 0; a < A_; ++a) {
            const std::size_t r = s * A_ + a;
            if (r + kAhead < rows) {
                experience.prefetch((r + kAhead) / A_, (r + kAhead) % A_);
            }
            rowStart_[r] = k;
            row.clear();
            for (const Experience::Successor succ : experience.successors(s, a)) {
                if (succ.count > 0.0) {
                    row.push_back({static_cast<std::uint32_t>(succ.s1), succ.count});
                }
            }
            // By s1 (distinct within a row): each entry goes to its rank, the number of smaller
            // s1 in the row. Branch-free and O(n^2) on the usual handful of successors; long
            // rows take std::sort.
            if (row.size() > 32) {
                std::sort(row.begin(), row.end(), [](const Entry& x, const Entry& y) {
                    return x.s1 < y.s1;
                });
            } else if (row.size() > 1) {
                ranked.resize(row.size());
                for (std::size_t i = 0; i < row.size(); ++i) {
                    std::size_t rank = 0;
                    for (std::size_t j = 0; j < row.size(); ++j) {
                        rank += row[j].s1 < row[i].s1 ? 1 : 0;
                    }
                    ranked[rank] = row[i];
                }
                row.swap(ranked);
            }
            double n = 0.0;
            for (const Entry& e : row) {
                n += e.n; // in s1 order, as build() adds them up
            }
            visits_[r] = n;
            const double total = n + alphaS;
            if (total > 0.0) {
                base_[r] = alpha_ / total;
                for (const Entry& e : row) {
                    cols_[k] = e.s1;
                    counts_[k] = e.n;
                    weights_[k] = e.n / total;
                    ++k;
                }
            } else {
                base_[r] = 0.0;
                cols_[k] = static_cast<std::uint32_t>(s); // alpha = 0, never observed: self-loop
                counts_[k] = 0.0;
                weights_[k] = 1.0;
                ++k;
            }
        }
    }
    rowStart_[rows] = k;
    cols_.resize(k);
    counts_.resize(k);
    weights_.resize(k);
    buildSlices();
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
    finish();
}

void LaplaceModel::finish() {
    const std::size_t rows = S_ * A_;
    const double alphaS = alpha_ * static_cast<double>(S_);
    weights_.resize(cols_.size());
    for (std::size_t r = 0; r < rows; ++r) {
        const double total = visits_[r] + alphaS;
        for (std::uint32_t k = rowStart_[r]; k < rowStart_[r + 1]; ++k) {
            weights_[k] = total > 0.0 ? counts_[k] / total : 1.0;
        }
    }
    buildSlices();
}

void LaplaceModel::buildSlices() {
    const std::size_t count = S_ * A_ / 4;
    sliceStart_.assign(count + 1, 0);
    std::size_t groups = 0;
    for (std::size_t k = 0; k < count; ++k) {
        std::uint32_t longest = 0;
        for (std::size_t lane = 0; lane < 4; ++lane) {
            const std::size_t r = 4 * k + lane;
            longest = std::max(longest, rowStart_[r + 1] - rowStart_[r]);
        }
        groups += longest;
        sliceStart_[k + 1] = static_cast<std::uint32_t>(groups);
    }
    sliceCols_.assign(4 * groups, 0);
    sliceWeights_.assign(4 * groups, 0.0);
    for (std::size_t k = 0; k < count; ++k) {
        const std::size_t g0 = sliceStart_[k];
        for (std::size_t lane = 0; lane < 4; ++lane) {
            const std::size_t r = 4 * k + lane;
            for (std::uint32_t e = rowStart_[r]; e < rowStart_[r + 1]; ++e) {
                const std::size_t slot = 4 * (g0 + (e - rowStart_[r])) + lane;
                sliceCols_[slot] = cols_[e];
                sliceWeights_[slot] = weights_[e];
            }
        }
    }
}

std::size_t LaplaceModel::memoryBytes() const {
    return rowStart_.capacity() * sizeof(std::uint32_t) + cols_.capacity() * sizeof(std::uint32_t) +
           counts_.capacity() * sizeof(double) + weights_.capacity() * sizeof(double) +
           base_.capacity() * sizeof(double) + visits_.capacity() * sizeof(double) +
           sliceStart_.capacity() * sizeof(std::uint32_t) +
           sliceCols_.capacity() * sizeof(std::uint32_t) +
           sliceWeights_.capacity() * sizeof(double);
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
