/** @file The inner loops every solver shares: rows of the model dotted with V. */
#pragma once

#include "dodge/learning/laplace_model.hpp"
#include "dodge/learning/rewards.hpp"

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace dodge::learning::detail {

/**
 * sum over k in [j, end) of w[k] * v[cols[k]]. Unrolled by four into two accumulators: rows are
 * short (a handful of successors), so one serial chain of adds would make the loop
 * latency-bound; this keeps it bound by the three loads per entry instead, under -O2 and -O3.
 * Gauss-Seidel sweeps use it; the Jacobi kernels use rowDotInOrder().
 */
inline double rowDot(const std::uint32_t* cols,
                     const double* w,
                     const double* v,
                     std::uint32_t j,
                     std::uint32_t end) {
    double a0 = 0.0;
    double a1 = 0.0;
    for (; j + 3 < end; j += 4) {
        a0 += w[j] * v[cols[j]] + w[j + 2] * v[cols[j + 2]];
        a1 += w[j + 1] * v[cols[j + 1]] + w[j + 3] * v[cols[j + 3]];
    }
    for (; j < end; ++j) {
        a0 += w[j] * v[cols[j]];
    }
    return a0 + a1;
}

/**
 * The same sum added strictly in entry order, the order in which every SIMD lane adds its row
 * (LaplaceModel::slices()). Every Jacobi kernel (scalar, AVX2, sliced or per row) therefore
 * rounds each row identically, so a solver may mix them and stay bit-identical to a plain sweep.
 */
inline double rowDotInOrder(const std::uint32_t* cols,
                            const double* w,
                            const double* v,
                            std::uint32_t j,
                            std::uint32_t end) {
    double acc = 0.0;
    for (; j < end; ++j) {
        acc += w[j] * v[cols[j]];
    }
    return acc;
}

/** Q of one row from its dot product: the one expression (and rounding) every kernel uses. */
inline double rowQ(double r, double gamma, double dot, double base, double sumV) {
    return r + gamma * (dot + base * sumV);
}

/** sum of v[0..n) in a fixed order (eight interleaved partial sums), the same in every kernel. */
double sumInOrder(const double* v, std::size_t n);

/** Which instruction set the Jacobi kernels use. The results are bit-identical either way. */
enum class Simd { Scalar, Avx2, Avx512 };
/** True when the CPU runs AVX2 (checked once, at run time: builds need no -march flag). */
bool avx2Available();
/** True when the CPU runs AVX-512F. */
bool avx512Available();
/** The kernels in use: the widest available, unless setSimd() chose otherwise. */
Simd simd();
/** For tests and benchmarks: force a kernel (falls back to the widest available below it). */
void setSimd(Simd s);
/** "scalar", "avx2" or "avx512". */
const char* simdName(Simd s);

/**
 * q[s*A + a] = R(s, a) + gamma * sum_s1 T(s, a, s1) v[s1] for every row, O(nnz + S*A): the
 * model's slices through the SIMD kernel, the last S*A mod 4 rows from CSR.
 */
void backupAll(
    const LaplaceModel& model, const Rewards& R, double gamma, const double* v, double* q);
/** The same with sumV = sumInOrder(v, S) already computed. */
void backupAll(const LaplaceModel& model,
               const Rewards& R,
               double gamma,
               const double* v,
               double sumV,
               double* q);

/** lo and hi of out - v over the states whose bound held (see checkBounds()). */
struct CheckResult {
    double lo;
    double hi;
};

/**
 * The Jacobi engine's bound test for every state s < n: it holds when
 * limit[s] + C + margin (1 + |out[s]|) < out[s] (limit -inf: always). Returns min and max of
 * out[s] - v[s] over the states where it holds, and lists (in `failed`, cleared first) the
 * states where it does not. One place decides, so the caller never re-tests a state.
 */
CheckResult checkBounds(const double* out,
                        const double* v,
                        const double* limit,
                        double C,
                        double margin,
                        std::size_t n,
                        std::vector<std::uint32_t>& failed);

/**
 * A chosen list of rows in SELL-W slices (lane i holds row rows[i]; W = 8 under AVX-512, else 4,
 * fixed when built); compute() writes Q(rows[i]) to out[target[i]]. The Jacobi engine keeps one
 * for the policy's rows. Each lane adds its row in entry order, so the values equal
 * backupAll()'s bit for bit.
 */
class RowSlices {
public:
    /** The lane count build() wants: a multiple of width(). */
    static std::size_t width();
    /** rows and target have the same size, a multiple of width(). */
    void build(const LaplaceModel& model,
               const Rewards& R,
               std::span<const std::uint32_t> rows,
               std::span<const std::uint32_t> target);
    void compute(double gamma, const double* v, double sumV, double* out) const;
    std::size_t lanes() const { return target_.size(); }
    std::size_t slots() const { return cols_.size(); }

private:
    std::size_t width_ = 4;
    std::vector<std::uint32_t> start_; ///< per slice, in groups of width_ slots
    std::vector<std::uint32_t> cols_;
    std::vector<double> w_;
    std::vector<std::uint32_t> target_; ///< per lane
    std::vector<double> r_;             ///< per lane: R of its row
    std::vector<double> base_;          ///< per lane: base of its row
    bool gather_ = true;                ///< columns fit the AVX2 gathers' signed 32-bit index
};

} // namespace dodge::learning::detail
