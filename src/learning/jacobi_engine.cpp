/** @file JacobiEngine: full sweeps until the policy settles, then certified max rows only. */
#include "learning/jacobi_engine.hpp"

#include <cassert>
#include <cmath>
#include <limits>

// As in csr_kernel.cpp: evaluate() must round each row exactly as the SIMD kernels do.
#if defined(__clang__)
#pragma clang fp contract(off)
#elif defined(__GNUC__)
#pragma GCC optimize("fp-contract=off")
#endif

namespace dodge::learning::detail {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
/** Relative room left for rounding when a bound proves a row below the max. */
constexpr double kMargin = 1e-12;
} // namespace

JacobiEngine::JacobiEngine(const LaplaceModel& model,
                           const Rewards& R,
                           double gamma,
                           std::size_t settle)
    : model_(model), R_(R), gamma_(gamma), S_(model.stateCount()), A_(model.actionCount()),
      q_(S_ * A_), argmax_(S_, 0), settle_(settle) {
    assert(static_cast<std::size_t>(R.rows()) == S_ && static_cast<std::size_t>(R.cols()) == A_);
}

JacobiEngine::Sweep JacobiEngine::sweep(const double* v, double* out) {
    const double sumV = sumInOrder(v, S_);
    Sweep r;
    if (restricted_) {
        r = restrictedSweep(v, sumV, out);
        ++restrictedSweeps_;
    } else {
        r = fullSweep(v, sumV, out);
        ++fullSweeps_;
        if (stable_ >= settle_ && A_ > 1) {
            enterRestricted();
        }
    }
    C_ += gamma_ * r.hi;
    return r;
}

JacobiEngine::Sweep JacobiEngine::fullSweep(const double* v, double sumV, double* out) {
    backupAll(model_, R_, gamma_, v, sumV, q_.data());
    double lo = kInf;
    double hi = -kInf;
    std::size_t changed = 0;
    for (std::size_t s = 0; s < S_; ++s) {
        const double* qs = q_.data() + s * A_;
        double best = qs[0];
        std::uint32_t bestA = 0;
        for (std::size_t a = 1; a < A_; ++a) {
            const bool better = qs[a] > best; // strict: ties keep the lowest index
            best = better ? qs[a] : best;
            bestA = better ? static_cast<std::uint32_t>(a) : bestA;
        }
        changed += bestA != argmax_[s] ? 1 : 0;
        argmax_[s] = bestA;
        out[s] = best;
        const double d = best - v[s];
        lo = std::min(lo, d);
        hi = std::max(hi, d);
    }
    stable_ = fullSweeps_ > 0 && changed == 0 ? stable_ + 1 : 0;
    return {lo, hi};
}

bool JacobiEngine::sameRow(std::size_t r1, std::size_t r2) const {
    const double* r = R_.data();
    const auto base = model_.base();
    const auto rowStart = model_.rowStart();
    const auto cols = model_.cols();
    const auto w = model_.weights();
    const std::uint32_t n = rowStart[r1 + 1] - rowStart[r1];
    if (r[r1] != r[r2] || base[r1] != base[r2] || n != rowStart[r2 + 1] - rowStart[r2]) {
        return false;
    }
    for (std::uint32_t k = 0; k < n; ++k) {
        if (cols[rowStart[r1] + k] != cols[rowStart[r2] + k] ||
            w[rowStart[r1] + k] != w[rowStart[r2] + k]) {
            return false;
        }
    }
    return true;
}

double JacobiEngine::checkpoint(std::size_t s, const double* qs, bool& multi) {
    double best = qs[0];
    std::size_t bestA = 0;
    for (std::size_t a = 1; a < A_; ++a) {
        if (qs[a] > best) {
            best = qs[a];
            bestA = a;
        }
    }
    double others = -kInf;
    multi = false;
    for (std::size_t a = 0; a < A_; ++a) {
        if (a == bestA) {
            continue;
        }
        if (qs[a] < best) {
            others = std::max(others, qs[a]);
        } else if (!sameRow(s * A_ + a, s * A_ + bestA)) {
            multi = true; // a genuine tie (or NaN): keep evaluating every row of s
        }
    }
    pol_[s] = static_cast<std::uint32_t>(s * A_ + bestA);
    held_[s] = others - C_;
    return best;
}

double JacobiEngine::evaluate(std::size_t s, const double* v, double sumV) {
    const std::uint32_t* rowStart = model_.rowStart().data();
    const std::uint32_t* cols = model_.cols().data();
    const double* w = model_.weights().data();
    const double* base = model_.base().data();
    const double* r = R_.data();
    double* qs = q_.data() + s * A_;
    for (std::size_t a = 0; a < A_; ++a) {
        const std::size_t row = s * A_ + a;
        const double dot = rowDotInOrder(cols, w, v, rowStart[row], rowStart[row + 1]);
        qs[a] = rowQ(r[row], gamma_, dot, base[row], sumV);
    }
    bool multi = false;
    const double best = checkpoint(s, qs, multi);
    kind_[s] = multi ? kMulti : kDirty;
    limit_[s] = -kInf; // evaluated in full every sweep until the next rebuild: never checked
    ++evaluations_;
    return best;
}

void JacobiEngine::enterRestricted() {
    pol_.resize(S_);
    limit_.resize(S_);
    held_.resize(S_);
    kind_.assign(S_, kRestricted);
    for (std::size_t s = 0; s < S_; ++s) {
        bool multi = false;
        checkpoint(s, q_.data() + s * A_, multi);
        kind_[s] = multi ? kMulti : kDirty;
    }
    rebuild();
    restricted_ = true;
}

void JacobiEngine::rebuild() {
    // Lanes sorted by the length of their row (counting sort, stable): little padding, and the
    // many empty rows (an untried action as the max) fill slices that cost no gathers at all.
    const std::uint32_t* rowStart = model_.rowStart().data();
    std::uint32_t longest = 0;
    std::size_t n = 0;
    for (std::size_t s = 0; s < S_; ++s) {
        if (kind_[s] != kMulti) {
            longest = std::max(longest, rowStart[pol_[s] + 1] - rowStart[pol_[s]]);
            ++n;
        }
    }
    std::vector<std::size_t> first(static_cast<std::size_t>(longest) + 2, 0);
    for (std::size_t s = 0; s < S_; ++s) {
        if (kind_[s] != kMulti) {
            ++first[rowStart[pol_[s] + 1] - rowStart[pol_[s]] + 1];
        }
    }
    for (std::size_t L = 1; L < first.size(); ++L) {
        first[L] += first[L - 1];
    }
    const std::size_t W = RowSlices::width();
    const std::size_t padded = (n + W - 1) / W * W;
    lanes_.resize(padded);
    laneRows_.resize(padded);
    pending_.clear();
    for (std::size_t s = 0; s < S_; ++s) {
        if (kind_[s] == kMulti) {
            pending_.push_back(static_cast<std::uint32_t>(s));
            limit_[s] = -kInf;
            continue;
        }
        kind_[s] = kRestricted;
        limit_[s] = held_[s];
        const std::size_t i = first[rowStart[pol_[s] + 1] - rowStart[pol_[s]]]++;
        lanes_[i] = static_cast<std::uint32_t>(s);
        laneRows_[i] = pol_[s];
    }
    // Pad with copies of the last lane: it writes the same value to the same place twice.
    for (std::size_t i = n; i < padded; ++i) {
        lanes_[i] = lanes_[n - 1];
        laneRows_[i] = laneRows_[n - 1];
    }
    if (n == 0) {
        lanes_.clear();
        laneRows_.clear();
    }
    slices_.build(model_, R_, laneRows_, lanes_);
}

JacobiEngine::Sweep JacobiEngine::restrictedSweep(const double* v, double sumV, double* out) {
    slices_.compute(gamma_, v, sumV, out);
    for (const std::uint32_t s : pending_) {
        out[s] = evaluate(s, v, sumV);
    }
    const std::size_t before = pending_.size();
    CheckResult check = checkBounds(out, v, limit_.data(), C_, kMargin, S_, failed_);
    for (const std::uint32_t s : failed_) {
        out[s] = evaluate(s, v, sumV);
        pending_.push_back(s);
        const double d = out[s] - v[s];
        check.lo = std::min(check.lo, d);
        check.hi = std::max(check.hi, d);
    }
    const std::size_t failed = pending_.size() - before;
    if (failed > S_ / 8) {
        restricted_ = false; // the policy is moving again: full sweeps until it settles
        stable_ = 0;
    } else if (pending_.size() > 16 + S_ / 64) {
        std::size_t dirty = 0;
        for (const std::uint32_t s : pending_) {
            dirty += kind_[s] == kDirty ? 1 : 0;
        }
        if (dirty > 16 + S_ / 128) {
            rebuild();
        }
    }
    return {check.lo, check.hi};
}

} // namespace dodge::learning::detail
