/** @file The shared Bellman backups: scalar and AVX2 (run-time dispatch), bit-identical. */
#include "learning/csr_kernel.hpp"

#include <algorithm>
#include <atomic>
#include <cassert>
#include <limits>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define DODGE_X86 1
#endif

// The kernels must round every product and every sum on its own: a fused multiply-add in one
// kernel but not in the other would break their bit-for-bit agreement (and the compilers fuse by
// default wherever the target has FMA, e.g. under -march=native).
#if defined(__clang__)
#pragma clang fp contract(off)
#elif defined(__GNUC__)
#pragma GCC optimize("fp-contract=off")
#endif

namespace dodge::learning::detail {

namespace {

Simd best() {
    return avx512Available() ? Simd::Avx512 : avx2Available() ? Simd::Avx2 : Simd::Scalar;
}

std::atomic<Simd>& simdChoice() {
    static std::atomic<Simd> choice{best()};
    return choice;
}

/** Scalar slices: four lanes, each adding its row in slot order. */
void slicesScalar(const std::uint32_t* start,
                  const std::uint32_t* cols,
                  const double* w,
                  std::size_t count,
                  const double* r,
                  const double* base,
                  double gamma,
                  const double* v,
                  double sumV,
                  double* q) {
    for (std::size_t k = 0; k < count; ++k) {
        double acc[4] = {0.0, 0.0, 0.0, 0.0};
        for (std::uint32_t j = start[k]; j < start[k + 1]; ++j) {
            for (std::size_t l = 0; l < 4; ++l) {
                acc[l] += w[4 * j + l] * v[cols[4 * j + l]];
            }
        }
        for (std::size_t l = 0; l < 4; ++l) {
            const std::size_t row = 4 * k + l;
            q[row] = rowQ(r[row], gamma, acc[l], base[row], sumV);
        }
    }
}

template <std::size_t W>
void rowSlicesScalar(const std::uint32_t* start,
                     const std::uint32_t* cols,
                     const double* w,
                     std::size_t count,
                     const double* r,
                     const double* base,
                     const std::uint32_t* target,
                     double gamma,
                     const double* v,
                     double sumV,
                     double* out) {
    for (std::size_t k = 0; k < count; ++k) {
        double acc[W] = {};
        for (std::uint32_t j = start[k]; j < start[k + 1]; ++j) {
            for (std::size_t l = 0; l < W; ++l) {
                acc[l] += w[W * j + l] * v[cols[W * j + l]];
            }
        }
        for (std::size_t l = 0; l < W; ++l) {
            const std::size_t i = W * k + l;
            out[target[i]] = rowQ(r[i], gamma, acc[l], base[i], sumV);
        }
    }
}

#ifdef DODGE_X86
// Gathers of four doubles: one slice (four rows) per step, lane by lane the scalar order above.
// Q of slice k's four rows: r + gamma (sum w V + base sumV).
__attribute__((target("avx2"))) inline __m256d sliceQAvx2(const std::uint32_t* start,
                                                          const std::uint32_t* cols,
                                                          const double* w,
                                                          std::size_t k,
                                                          const double* r,
                                                          const double* base,
                                                          __m256d g,
                                                          const double* v,
                                                          __m256d sv) {
    const __m256d zero = _mm256_setzero_pd();
    const __m256d all = _mm256_castsi256_pd(_mm256_set1_epi64x(-1));
    __m256d acc = _mm256_setzero_pd();
    for (std::uint32_t j = start[k]; j < start[k + 1]; ++j) {
        const __m128i idx = _mm_loadu_si128(reinterpret_cast<const __m128i*>(cols + 4 * j));
        const __m256d vv = _mm256_mask_i32gather_pd(zero, v, idx, all, 8);
        acc = _mm256_add_pd(acc, _mm256_mul_pd(_mm256_loadu_pd(w + 4 * j), vv));
    }
    const __m256d t = _mm256_add_pd(acc, _mm256_mul_pd(_mm256_loadu_pd(base + 4 * k), sv));
    return _mm256_add_pd(_mm256_loadu_pd(r + 4 * k), _mm256_mul_pd(g, t));
}

/** Every row of the model: slice k's Q goes to q[4k .. 4k + 3]. */
__attribute__((target("avx2"))) void slicesAvx2(const std::uint32_t* start,
                                                const std::uint32_t* cols,
                                                const double* w,
                                                std::size_t count,
                                                const double* r,
                                                const double* base,
                                                double gamma,
                                                const double* v,
                                                double sumV,
                                                double* q) {
    const __m256d g = _mm256_set1_pd(gamma);
    const __m256d sv = _mm256_set1_pd(sumV);
    for (std::size_t k = 0; k < count; ++k) {
        _mm256_storeu_pd(q + 4 * k, sliceQAvx2(start, cols, w, k, r, base, g, v, sv));
    }
}

/** Chosen rows (the policy's): lane l of slice k goes to out[target[4k + l]]. */
__attribute__((target("avx2"))) void rowSlicesAvx2(const std::uint32_t* start,
                                                   const std::uint32_t* cols,
                                                   const double* w,
                                                   std::size_t count,
                                                   const double* r,
                                                   const double* base,
                                                   const std::uint32_t* target,
                                                   double gamma,
                                                   const double* v,
                                                   double sumV,
                                                   double* out) {
    const __m256d g = _mm256_set1_pd(gamma);
    const __m256d sv = _mm256_set1_pd(sumV);
    for (std::size_t k = 0; k < count; ++k) {
        const __m256d qv = sliceQAvx2(start, cols, w, k, r, base, g, v, sv);
        const __m128d lo = _mm256_castpd256_pd128(qv);
        const __m128d hi = _mm256_extractf128_pd(qv, 1);
        const std::uint32_t* tg = target + 4 * k;
        _mm_storel_pd(out + tg[0], lo);
        _mm_storeh_pd(out + tg[1], lo);
        _mm_storel_pd(out + tg[2], hi);
        _mm_storeh_pd(out + tg[3], hi);
    }
}

__attribute__((target("avx512f"))) void rowSlicesAvx512(const std::uint32_t* start,
                                                        const std::uint32_t* cols,
                                                        const double* w,
                                                        std::size_t count,
                                                        const double* r,
                                                        const double* base,
                                                        const std::uint32_t* target,
                                                        double gamma,
                                                        const double* v,
                                                        double sumV,
                                                        double* out) {
    const __m512d g = _mm512_set1_pd(gamma);
    const __m512d sv = _mm512_set1_pd(sumV);
    const __m512d zero = _mm512_setzero_pd();
    for (std::size_t k = 0; k < count; ++k) {
        __m512d acc = _mm512_setzero_pd();
        for (std::uint32_t j = start[k]; j < start[k + 1]; ++j) {
            const __m256i idx = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(cols + 8 * j));
            const __m512d vv = _mm512_mask_i32gather_pd(zero, 0xff, idx, v, 8);
            acc = _mm512_add_pd(acc, _mm512_mul_pd(_mm512_loadu_pd(w + 8 * j), vv));
        }
        const __m512d t = _mm512_add_pd(acc, _mm512_mul_pd(_mm512_loadu_pd(base + 8 * k), sv));
        const __m512d qv = _mm512_add_pd(_mm512_loadu_pd(r + 8 * k), _mm512_mul_pd(g, t));
        const __m256i tg = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(target + 8 * k));
        _mm512_i32scatter_pd(out, tg, qv, 8);
    }
}

__attribute__((target("avx2"))) CheckResult checkBoundsAvx2(const double* out,
                                                            const double* v,
                                                            const double* limit,
                                                            double C,
                                                            double margin,
                                                            std::size_t n,
                                                            std::vector<std::uint32_t>& failed) {
    const __m256d c = _mm256_set1_pd(C);
    const __m256d m = _mm256_set1_pd(margin);
    const __m256d one = _mm256_set1_pd(1.0);
    const __m256d absMask = _mm256_castsi256_pd(_mm256_set1_epi64x(0x7fffffffffffffff));
    const __m256d inf = _mm256_set1_pd(std::numeric_limits<double>::infinity());
    __m256d lo = inf;
    __m256d hi = _mm256_sub_pd(_mm256_setzero_pd(), inf);
    std::size_t s = 0;
    for (; s + 4 <= n; s += 4) {
        const __m256d o = _mm256_loadu_pd(out + s);
        const __m256d bound =
            _mm256_add_pd(_mm256_add_pd(_mm256_loadu_pd(limit + s), c),
                          _mm256_mul_pd(m, _mm256_add_pd(one, _mm256_and_pd(o, absMask))));
        const __m256d ok = _mm256_cmp_pd(bound, o, _CMP_LT_OQ);
        const __m256d d = _mm256_sub_pd(o, _mm256_loadu_pd(v + s));
        lo = _mm256_min_pd(lo, _mm256_blendv_pd(inf, d, ok));
        hi = _mm256_max_pd(hi, _mm256_blendv_pd(_mm256_sub_pd(_mm256_setzero_pd(), inf), d, ok));
        const int okBits = _mm256_movemask_pd(ok);
        if (okBits != 0xf) {
            for (int l = 0; l < 4; ++l) {
                if ((okBits >> l & 1) == 0) {
                    failed.push_back(static_cast<std::uint32_t>(s) + static_cast<std::uint32_t>(l));
                }
            }
        }
    }
    alignas(32) double l4[4];
    alignas(32) double h4[4];
    _mm256_store_pd(l4, lo);
    _mm256_store_pd(h4, hi);
    CheckResult r{std::min(std::min(l4[0], l4[1]), std::min(l4[2], l4[3])),
                  std::max(std::max(h4[0], h4[1]), std::max(h4[2], h4[3]))};
    for (; s < n; ++s) {
        const double o = out[s];
        if (limit[s] + C + margin * (1.0 + std::abs(o)) < o) {
            r.lo = std::min(r.lo, o - v[s]);
            r.hi = std::max(r.hi, o - v[s]);
        } else {
            failed.push_back(static_cast<std::uint32_t>(s));
        }
    }
    return r;
}
#endif

CheckResult checkBoundsScalar(const double* out,
                              const double* v,
                              const double* limit,
                              double C,
                              double margin,
                              std::size_t n,
                              std::vector<std::uint32_t>& failed) {
    CheckResult r{std::numeric_limits<double>::infinity(),
                  -std::numeric_limits<double>::infinity()};
    for (std::size_t s = 0; s < n; ++s) {
        const double o = out[s];
        if (limit[s] + C + margin * (1.0 + std::abs(o)) < o) {
            r.lo = std::min(r.lo, o - v[s]);
            r.hi = std::max(r.hi, o - v[s]);
        } else {
            failed.push_back(static_cast<std::uint32_t>(s));
        }
    }
    return r;
}

} // namespace

CheckResult checkBounds(const double* out,
                        const double* v,
                        const double* limit,
                        double C,
                        double margin,
                        std::size_t n,
                        std::vector<std::uint32_t>& failed) {
    failed.clear();
#ifdef DODGE_X86
    if (simd() != Simd::Scalar) {
        return checkBoundsAvx2(out, v, limit, C, margin, n, failed);
    }
#endif
    return checkBoundsScalar(out, v, limit, C, margin, n, failed);
}

double sumInOrder(const double* v, std::size_t n) {
    double acc[8] = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    std::size_t i = 0;
    for (; i + 8 <= n; i += 8) {
        for (std::size_t l = 0; l < 8; ++l) {
            acc[l] += v[i + l];
        }
    }
    for (std::size_t l = 0; i < n; ++i, ++l) {
        acc[l] += v[i];
    }
    return ((acc[0] + acc[4]) + (acc[1] + acc[5])) + ((acc[2] + acc[6]) + (acc[3] + acc[7]));
}

bool avx2Available() {
#ifdef DODGE_X86
    static const bool available = __builtin_cpu_supports("avx2");
    return available;
#else
    return false;
#endif
}

bool avx512Available() {
#ifdef DODGE_X86
    static const bool available = __builtin_cpu_supports("avx512f");
    return available;
#else
    return false;
#endif
}

Simd simd() {
    return simdChoice().load(std::memory_order_relaxed);
}

void setSimd(Simd s) {
    if (s == Simd::Avx512 && !avx512Available()) {
        s = Simd::Avx2;
    }
    if (s == Simd::Avx2 && !avx2Available()) {
        s = Simd::Scalar;
    }
    simdChoice().store(s, std::memory_order_relaxed);
}

const char* simdName(Simd s) {
    switch (s) {
    case Simd::Avx512:
        return "avx512";
    case Simd::Avx2:
        return "avx2";
    case Simd::Scalar:
        break;
    }
    return "scalar";
}

void backupAll(
    const LaplaceModel& model, const Rewards& R, double gamma, const double* v, double* q) {
    backupAll(model, R, gamma, v, sumInOrder(v, model.stateCount()), q);
}

void backupAll(const LaplaceModel& model,
               const Rewards& R,
               double gamma,
               const double* v,
               double sumV,
               double* q) {
    const std::size_t S = model.stateCount();
    const std::size_t rows = S * model.actionCount();
    assert(static_cast<std::size_t>(R.size()) == rows);
    const double* r = R.data();
    const double* base = model.base().data();
    const LaplaceModel::Slices sl = model.slices();
#ifdef DODGE_X86
    // Gather indices are signed 32-bit: beyond 2^31 states (never in practice) stay scalar.
    if (simd() != Simd::Scalar && S <= static_cast<std::size_t>(std::numeric_limits<int>::max())) {
        slicesAvx2(sl.start.data(),
                   sl.cols.data(),
                   sl.weights.data(),
                   sl.count,
                   r,
                   base,
                   gamma,
                   v,
                   sumV,
                   q);
    } else
#endif
    {
        slicesScalar(sl.start.data(),
                     sl.cols.data(),
                     sl.weights.data(),
                     sl.count,
                     r,
                     base,
                     gamma,
                     v,
                     sumV,
                     q);
    }
    const std::uint32_t* rowStart = model.rowStart().data();
    const std::uint32_t* cols = model.cols().data();
    const double* w = model.weights().data();
    for (std::size_t row = 4 * sl.count; row < rows; ++row) {
        const double dot = rowDotInOrder(cols, w, v, rowStart[row], rowStart[row + 1]);
        q[row] = rowQ(r[row], gamma, dot, base[row], sumV);
    }
}

std::size_t RowSlices::width() {
    return simd() == Simd::Avx512 ? 8 : 4;
}

void RowSlices::build(const LaplaceModel& model,
                      const Rewards& R,
                      std::span<const std::uint32_t> rows,
                      std::span<const std::uint32_t> target) {
    width_ = width();
    const std::size_t W = width_;
    assert(rows.size() == target.size() && rows.size() % W == 0);
    const std::uint32_t* rowStart = model.rowStart().data();
    const std::uint32_t* cols = model.cols().data();
    const double* w = model.weights().data();
    const std::size_t count = rows.size() / W;
    start_.assign(count + 1, 0);
    std::size_t groups = 0;
    for (std::size_t k = 0; k < count; ++k) {
        std::uint32_t longest = 0;
        for (std::size_t l = 0; l < W; ++l) {
            const std::uint32_t row = rows[W * k + l];
            longest = std::max(longest, rowStart[row + 1] - rowStart[row]);
        }
        groups += longest;
        start_[k + 1] = static_cast<std::uint32_t>(groups);
    }
    cols_.assign(W * groups, 0);
    w_.assign(W * groups, 0.0);
    target_.assign(target.begin(), target.end());
    gather_ = model.stateCount() <= static_cast<std::size_t>(std::numeric_limits<int>::max());
    r_.resize(rows.size());
    base_.resize(rows.size());
    for (std::size_t i = 0; i < rows.size(); ++i) {
        const std::uint32_t row = rows[i];
        r_[i] = R.data()[row];
        base_[i] = model.base()[row];
        const std::size_t g0 = start_[i / W];
        for (std::uint32_t e = rowStart[row]; e < rowStart[row + 1]; ++e) {
            const std::size_t slot = W * (g0 + (e - rowStart[row])) + i % W;
            cols_[slot] = cols[e];
            w_[slot] = w[e];
        }
    }
}

void RowSlices::compute(double gamma, const double* v, double sumV, double* out) const {
    const std::size_t count = start_.empty() ? 0 : start_.size() - 1;
    const Simd isa = gather_ ? simd() : Simd::Scalar;
    // Every kernel takes the same arguments: pick one by lane width and instruction set.
    using Kernel = void (*)(const std::uint32_t*,
                            const std::uint32_t*,
                            const double*,
                            std::size_t,
                            const double*,
                            const double*,
                            const std::uint32_t*,
                            double,
                            const double*,
                            double,
                            double*);
    Kernel kernel = width_ == 8 ? &rowSlicesScalar<8> : &rowSlicesScalar<4>;
#ifdef DODGE_X86
    if (width_ == 8 && isa == Simd::Avx512) {
        kernel = &rowSlicesAvx512;
    } else if (width_ == 4 && isa != Simd::Scalar) {
        kernel = &rowSlicesAvx2;
    }
#else
    (void)isa;
#endif
    kernel(start_.data(),
           cols_.data(),
           w_.data(),
           count,
           r_.data(),
           base_.data(),
           target_.data(),
           gamma,
           v,
           sumV,
           out);
}

} // namespace dodge::learning::detail
