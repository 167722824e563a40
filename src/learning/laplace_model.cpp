/** @file LaplaceModel: CSR construction and point queries. */
#include "dodge/learning/laplace_model.hpp"

#include "dodge/learning/experience.hpp"

#include <algorithm>
#include <cmath>

namespace dodge::learning {

void LaplaceModel::gatherRow(const Experience& experience,
                             std::size_t s,
                             std::size_t a,
                             std::vector<RowEntry>& row,
                             std::vector<RowEntry>& scratch) {
    row.clear();
    for (const Experience::Successor succ : experience.successors(s, a)) {
        if (succ.count > 0.0) {
            row.push_back({static_cast<std::uint32_t>(succ.s1), succ.count});
        }
    }
    // By s1 (distinct within a row): each entry goes to its rank, the number of smaller s1 in the
    // row. Branch-free and O(n^2) on the usual handful of successors; long rows take std::sort.
    if (row.size() > 32) {
        std::sort(row.begin(), row.end(), [](const RowEntry& x, const RowEntry& y) {
            return x.s1 < y.s1;
        });
    } else if (row.size() > 1) {
        scratch.resize(row.size());
        for (std::size_t i = 0; i < row.size(); ++i) {
            std::size_t rank = 0;
            for (std::size_t j = 0; j < row.size(); ++j) {
                rank += row[j].s1 < row[i].s1 ? 1 : 0;
            }
            scratch[rank] = row[i];
        }
        row.swap(scratch);
    }
}

std::uint32_t LaplaceModel::writeRow(std::size_t r,
                                     std::span<const RowEntry> row,
                                     std::uint32_t k,
                                     double alphaS) {
    double n = 0.0;
    for (const RowEntry& e : row) {
        n += e.n; // in s1 order, as build() adds them up
    }
    visits_[r] = n;
    const double total = n + alphaS;
    if (total > 0.0) {
        base_[r] = alpha_ / total;
        for (const RowEntry& e : row) {
            cols_[k] = e.s1;
            counts_[k] = e.n;
            weights_[k] = e.n / total;
            ++k;
        }
    } else {
        base_[r] = 0.0;
        cols_[k] = static_cast<std::uint32_t>(r / A_); // alpha = 0, never observed: self-loop
        counts_[k] = 0.0;
        weights_[k] = 1.0;
        ++k;
    }
    return k;
}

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
    std::vector<RowEntry> row;
    std::vector<RowEntry> scratch;
    std::uint32_t k = 0;
    for (std::size_t s = 0; s < S_; ++s) {
        for (std::size_t a = 0; a < A_; ++a) {
            const std::size_t r = s * A_ + a;
            if (r + kAhead < rows) {
                experience.prefetch((r + kAhead) / A_, (r + kAhead) % A_);
            }
            rowStart_[r] = k;
            gatherRow(experience, s, a, row, scratch);
            k = writeRow(r, row, k, alphaS);
        }
    }
    rowStart_[rows] = k;
    cols_.resize(k);
    counts_.resize(k);
    weights_.resize(k);
    buildSlices();
}

namespace {
/** A segment of an array that grows in place: [at, at + from) becomes [at', at' + to). */
struct Growth {
    std::size_t at;
    std::size_t from;
    std::size_t to; ///< >= from
};

/**
 * Grow the segments (ascending, disjoint) of v in place: everything after a segment moves back by
 * the growth of it and of every segment before it (from the last segment down, so nothing is
 * overwritten before it moved). The grown segments' contents are for the caller to rewrite.
 * O(elements after the first segment), one memmove per segment, no reallocation while the
 * capacity suffices.
 */
template <class T>
void growInPlace(std::vector<T>& v, std::span<const Growth> segments) {
    const std::size_t oldSize = v.size();
    std::size_t shift = 0;
    for (const Growth& g : segments) {
        shift += g.to - g.from;
    }
    if (v.capacity() < oldSize + shift) {
        v.reserve(oldSize + shift + (oldSize + shift) / 8); // slack for the next new successors
    }
    v.resize(oldSize + shift);
    std::size_t end = oldSize;
    for (std::size_t i = segments.size(); i-- > 0;) {
        const Growth& g = segments[i];
        const std::size_t tail = g.at + g.from;
        std::move_backward(v.begin() + static_cast<std::ptrdiff_t>(tail),
                           v.begin() + static_cast<std::ptrdiff_t>(end),
                           v.begin() + static_cast<std::ptrdiff_t>(end + shift));
        shift -= g.to - g.from;
        end = g.at;
    }
}
} // namespace

void LaplaceModel::update(const Experience& experience, std::span<const std::uint32_t> changed) {
    assert(experience.stateCount() == S_ && experience.actionCount() == A_);
    const std::size_t rows = S_ * A_;
    const double alphaS = alpha_ * static_cast<double>(S_);
    std::vector<std::uint32_t> dirty(changed.begin(), changed.end());
    std::sort(dirty.begin(), dirty.end());
    dirty.erase(std::unique(dirty.begin(), dirty.end()), dirty.end());
    if (dirty.empty()) {
        return;
    }
    assert(dirty.back() < rows);
    // The fresh entries of every dirty row, back to back, and how each row's length changes.
    std::vector<RowEntry> fresh;
    std::vector<std::uint32_t> freshStart{0};
    std::vector<Growth> rowGrowth;
    std::vector<std::uint32_t> growth(dirty.size(), 0); // entries gained, per dirty row
    std::vector<RowEntry> row;
    std::vector<RowEntry> scratch;
    for (const std::uint32_t r : dirty) {
        gatherRow(experience, r / A_, r % A_, row, scratch);
        fresh.insert(fresh.end(), row.begin(), row.end());
        freshStart.push_back(static_cast<std::uint32_t>(fresh.size()));
        const std::size_t stored = row.empty() && !(alphaS > 0.0) ? 1 : row.size();
        const std::size_t before = rowStart_[r + 1] - rowStart_[r];
        if (stored < before) {
            *this = LaplaceModel(experience, alpha_); // a row lost a successor: not a new record
            return;
        }
        if (stored > before) {
            rowGrowth.push_back({rowStart_[r], before, stored});
            growth[freshStart.size() - 2] = static_cast<std::uint32_t>(stored - before);
        }
    }
    if (!rowGrowth.empty()) {
        // New successors: move the CSR entries behind each grown row back, in place.
        growInPlace(cols_, rowGrowth);
        growInPlace(counts_, rowGrowth);
        growInPlace(weights_, rowGrowth);
        std::uint32_t shift = 0;
        for (std::size_t i = 0; i < dirty.size(); ++i) {
            shift += growth[i];
            const std::size_t until = i + 1 < dirty.size() ? dirty[i + 1] : rows;
            for (std::size_t q = dirty[i] + 1; q <= until; ++q) {
                rowStart_[q] += shift;
            }
        }
    }
    for (std::size_t i = 0; i < dirty.size(); ++i) {
        writeRow(dirty[i],
                 std::span<const RowEntry>(fresh.data() + freshStart[i],
                                           freshStart[i + 1] - freshStart[i]),
                 rowStart_[dirty[i]],
                 alphaS);
    }
    // The slices of the dirty rows: a slice whose longest row grew gets more groups (in place,
    // as above), and every lane of a dirty slice is rewritten from the CSR.
    const std::size_t sliceCount = sliceStart_.size() - 1;
    std::vector<std::size_t> dirtySlices;
    std::vector<Growth> sliceGrowth;
    std::vector<std::uint32_t> groupGrowth; // groups gained, per dirty slice
    for (const std::uint32_t r : dirty) {
        const std::size_t k = r / 4;
        if (k >= sliceCount || (!dirtySlices.empty() && dirtySlices.back() == k)) {
            continue;
        }
        dirtySlices.push_back(k);
        std::uint32_t longest = 0;
        for (std::size_t lane = 0; lane < 4; ++lane) {
            longest = std::max(longest, rowStart_[4 * k + lane + 1] - rowStart_[4 * k + lane]);
        }
        const std::uint32_t groups = sliceStart_[k + 1] - sliceStart_[k];
        assert(longest >= groups);
        groupGrowth.push_back(longest - groups);
        if (longest > groups) {
            sliceGrowth.push_back({4 * std::size_t{sliceStart_[k]},
                                   4 * std::size_t{groups},
                                   4 * std::size_t{longest}});
        }
    }
    if (!sliceGrowth.empty()) {
        growInPlace(sliceCols_, sliceGrowth);
        growInPlace(sliceWeights_, sliceGrowth);
        std::uint32_t shift = 0;
        for (std::size_t i = 0; i < dirtySlices.size(); ++i) {
            const std::size_t k = dirtySlices[i];
            shift += groupGrowth[i];
            const std::size_t until = i + 1 < dirtySlices.size() ? dirtySlices[i + 1] : sliceCount;
            for (std::size_t q = k + 1; q <= until; ++q) {
                sliceStart_[q] += shift;
            }
        }
    }
    for (const std::size_t k : dirtySlices) {
        for (std::size_t lane = 0; lane < 4; ++lane) {
            writeSliceRow(4 * k + lane);
        }
    }
}

void LaplaceModel::writeSliceRow(std::size_t r) {
    const std::size_t slice = r / 4;
    if (slice + 1 >= sliceStart_.size()) {
        return; // one of the last (S*A mod 4) rows: CSR only
    }
    const std::size_t lane = r % 4;
    const std::uint32_t n = rowStart_[r + 1] - rowStart_[r];
    for (std::uint32_t j = 0; j < sliceStart_[slice + 1] - sliceStart_[slice]; ++j) {
        const std::size_t slot = 4 * (sliceStart_[slice] + j) + lane;
        sliceCols_[slot] = j < n ? cols_[rowStart_[r] + j] : 0;
        sliceWeights_[slot] = j < n ? weights_[rowStart_[r] + j] : 0.0;
    }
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
