/** @file The fast kernels: solve() is step() bit for bit, every SIMD level agrees, the model
 *  from an Experience equals the one from its list, the slices mirror the CSR rows. */
#include "dense_mdp.hpp"
#include "dodge/learning/experience.hpp"
#include "dodge/learning/laplace_model.hpp"
#include "dodge/learning/policy_solver.hpp"
#include "dodge/learning/value_iteration.hpp"
#include "learning/csr_kernel.hpp"
#include "learning/jacobi_engine.hpp"

#include <cstdlib>
#include <doctest/doctest.h>
#include <random>
#include <string>
#include <vector>

using namespace dodge::learning;
namespace t = dodge::learning::test;

namespace {

/** The kernel levels this CPU runs, asked of the CPU directly (not of the dispatcher). */
bool cpuHas(detail::Simd s) {
#if defined(__x86_64__) || defined(__i386__)
    return s == detail::Simd::Scalar ||
           (s == detail::Simd::Avx2 ? __builtin_cpu_supports("avx2")
                                    : __builtin_cpu_supports("avx512f"));
#else
    return s == detail::Simd::Scalar;
#endif
}

/**
 * Runs the body once per SIMD level the CPU has, then restores the default. A level the CPU
 * lacks is reported (MESSAGE), never skipped silently; with DODGE_REQUIRE_SIMD=avx2 or avx512 in
 * the environment (a CI runner known to have it) a missing level fails the test.
 */
template <typename F>
void forEachSimd(F&& body) {
    const detail::Simd before = detail::simd();
    const char* required = std::getenv("DODGE_REQUIRE_SIMD");
    const std::string need = required == nullptr ? "" : required;
    int ran = 0;
    for (const detail::Simd s : {detail::Simd::Scalar, detail::Simd::Avx2, detail::Simd::Avx512}) {
        detail::setSimd(s);
        CAPTURE(detail::simdName(s));
        // The dispatcher takes a level exactly when the CPU has it.
        CHECK((detail::simd() == s) == cpuHas(s));
        if (detail::simd() != s) {
            MESSAGE("kernel " << detail::simdName(s) << " not run: this CPU lacks it");
            CHECK_FALSE((need == "avx512" || (need == "avx2" && s == detail::Simd::Avx2)));
            continue;
        }
        body(s);
        ++ran;
    }
    detail::setSimd(before);
    CHECK(ran >= 1); // scalar at least
}

/** A random model with many exact ties: pairs of states share rows and rewards. */
t::RandomModel tiedModel(std::size_t S, std::size_t A, unsigned seed) {
    t::RandomModel m = t::randomModel(S, A, seed);
    std::vector<TransitionCount> extra;
    for (const TransitionCount& c : m.counts) {
        if (c.s % 3 == 0 && c.a == 0) {
            extra.push_back({c.s, 1, c.s1, c.n}); // action 1 of every third state copies action 0
        }
    }
    for (std::size_t s = 0; s < S; s += 3) {
        std::erase_if(m.counts, [&](const TransitionCount& c) { return c.s == s && c.a == 1; });
        m.R(Eigen::Index(s), 1) = m.R(Eigen::Index(s), 0);
    }
    m.counts.insert(m.counts.end(), extra.begin(), extra.end());
    return m;
}

} // namespace

TEST_CASE("ValueIteration::solve() gives exactly the plain Jacobi sweeps of step()") {
    forEachSimd([](detail::Simd) {
        for (unsigned seed : {1u, 2u, 3u}) {
            for (std::size_t A : {std::size_t{4}, std::size_t{3}}) { // A = 3: rows past the slices
                for (double alpha : {0.0, 1.0 / 200.0, 1.0}) {
                    for (bool ties : {false, true}) {
                        CAPTURE(seed);
                        CAPTURE(A);
                        CAPTURE(alpha);
                        CAPTURE(ties);
                        const t::RandomModel m =
                            ties ? tiedModel(201, A, seed) : t::randomModel(201, A, seed, 0.4);
                        const LaplaceModel model(m.S, m.A, m.counts, alpha);
                        ValueIteration plain(model, m.R);
                        while (!plain.converged()) {
                            plain.step();
                        }
                        ValueIteration fast(model, m.R);
                        REQUIRE(fast.solve());
                        CHECK(fast.sweeps() == plain.sweeps());
                        CHECK(fast.values() == plain.values()); // bit for bit
                        CHECK(fast.q() == plain.q());
                        CHECK(fast.policy() == plain.policy());
                        CHECK(fast.residualHistory() == plain.residualHistory());

                        // The engine did skip rows (restricted sweeps), yet matched every V_t.
                        detail::JacobiEngine engine(model, m.R, 0.95);
                        Eigen::VectorXd v = Eigen::VectorXd::Zero(Eigen::Index(m.S));
                        Eigen::VectorXd next(v.size());
                        ValueIteration step(model, m.R);
                        for (std::size_t k = 0; k < plain.sweeps(); ++k) {
                            engine.sweep(v.data(), next.data());
                            v.swap(next);
                            step.step();
                            REQUIRE(v == step.values());
                        }
                        CHECK(engine.restrictedSweeps() > 0);
                    }
                }
            }
        }
    });
}

TEST_CASE("Every SIMD level computes the same bits") {
    const t::RandomModel m = t::randomModel(301, 4, 9, 0.3);
    for (double alpha : {0.0, 1.0 / 301.0, 1.0}) {
        CAPTURE(alpha);
        const LaplaceModel model(m.S, m.A, m.counts, alpha);
        std::vector<Eigen::VectorXd> full;
        std::vector<Eigen::VectorXd> policy;
        std::vector<StateActionMatrix> q;
        forEachSimd([&](detail::Simd) {
            ValueIteration vi(model, m.R);
            vi.solve();
            full.push_back(vi.values());
            q.push_back(vi.q());
            policy.push_back(solvePolicy(model, m.R).values);
        });
        for (std::size_t i = 1; i < full.size(); ++i) {
            CHECK(full[i] == full[0]);
            CHECK(q[i] == q[0]);
            CHECK(policy[i] == policy[0]);
        }
    }
}

TEST_CASE("solvePolicy's Jacobi sweeps are plain Jacobi sweeps with the span rule") {
    for (double alpha : {1.0 / 150.0, 1.0}) {
        CAPTURE(alpha);
        const t::RandomModel m = t::randomModel(150, 4, 17);
        const LaplaceModel model(m.S, m.A, m.counts, alpha);
        const PolicySolution sol = solvePolicy(model, m.R);
        ValueIteration plain(model, m.R);
        double span = 0.0;
        Eigen::VectorXd before = plain.values();
        for (std::size_t k = 0; k < sol.sweeps; ++k) {
            plain.step();
            const Eigen::VectorXd d = plain.values() - before;
            span = d.maxCoeff() - d.minCoeff();
            before = plain.values();
        }
        CHECK(sol.values == plain.values());
        CHECK(sol.span == span);
        CHECK(sol.policy == greedyPolicy(bellmanQ(model, m.R, 0.95, sol.values)));
    }
}

TEST_CASE("LaplaceModel from an Experience has exactly the arrays of the one from its list") {
    std::mt19937 rng(5);
    Experience e(37, 4);
    for (int i = 0; i < 3000; ++i) {
        const auto s = std::size_t(rng() % 37);
        const auto a = std::size_t(rng() % 4);
        const auto s1 = (s + std::size_t(rng() % 23)) % 37; // up to 23 successors per row
        e.record(s, a, s1, 0.0, (rng() % 4 == 0) ? 0.25 : 1.0);
        if (i == 1500) {
            e.decay(0.7);
        }
    }
    for (double alpha : {0.0, 1.0 / 37.0, 1.0}) {
        CAPTURE(alpha);
        const LaplaceModel a(e, alpha);
        const std::vector<TransitionCount> list = e.transitions();
        const LaplaceModel b(37, 4, list, alpha);
        CHECK(t::firstDifference(a, b) == "");
    }
}

TEST_CASE("The slices hold each CSR row in order, padded with weight 0") {
    const t::RandomModel m = t::randomModel(29, 3, 4); // 87 rows: 21 slices, 3 rows left over
    const LaplaceModel model(m.S, m.A, m.counts, 0.1);
    const LaplaceModel::Slices sl = model.slices();
    REQUIRE(sl.count == 87 / 4);
    const auto rowStart = model.rowStart();
    for (std::size_t k = 0; k < sl.count; ++k) {
        for (std::size_t lane = 0; lane < 4; ++lane) {
            const std::size_t r = 4 * k + lane;
            const std::uint32_t n = rowStart[r + 1] - rowStart[r];
            for (std::uint32_t j = sl.start[k]; j < sl.start[k + 1]; ++j) {
                const std::size_t slot = 4 * j + lane;
                const std::uint32_t e = j - sl.start[k];
                if (e < n) {
                    CHECK(sl.cols[slot] == model.cols()[rowStart[r] + e]);
                    CHECK(sl.weights[slot] == model.weights()[rowStart[r] + e]);
                } else {
                    CHECK(sl.weights[slot] == 0.0);
                }
            }
        }
    }
    CHECK(model.memoryBytes() > 0);
}
