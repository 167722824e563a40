/** @file LaplaceModel: probabilities, row sums, fast expectation against a dense reference. */
#include "dense_mdp.hpp"
#include "dodge/learning/experience.hpp"
#include "dodge/learning/laplace_model.hpp"

#include <algorithm>
#include <cstdint>
#include <doctest/doctest.h>
#include <random>
#include <vector>

using dodge::learning::Experience;
using dodge::learning::LaplaceModel;
using dodge::learning::TransitionCount;
namespace t = dodge::learning::test;

TEST_CASE("LaplaceModel matches the dense formula on random models") {
    for (unsigned seed : {1u, 2u, 3u}) {
        const t::RandomModel m = t::randomModel(13, 3, seed);
        for (double alpha : {0.0, 1.0 / 13.0, 1.0}) {
            CAPTURE(seed);
            CAPTURE(alpha);
            const LaplaceModel model(m.S, m.A, m.counts, alpha);
            const auto T = t::denseTransitions(m.S, m.A, m.counts, alpha);
            Eigen::VectorXd V = Eigen::VectorXd::LinSpaced(13, -3.0, 5.0);
            V[4] = 11.0;
            for (std::size_t s = 0; s < m.S; ++s) {
                for (std::size_t a = 0; a < m.A; ++a) {
                    double rowSum = 0.0;
                    for (std::size_t s1 = 0; s1 < m.S; ++s1) {
                        const double p = model.prob(s, a, s1);
                        CHECK(p == doctest::Approx(T[a](Eigen::Index(s), Eigen::Index(s1)))
                                       .epsilon(1e-13));
                        if (alpha > 0.0) {
                            CHECK(p > 0.0);
                        }
                        rowSum += p;
                    }
                    CHECK(std::abs(rowSum - 1.0) <= 1e-12);
                    const double dense = T[a].row(Eigen::Index(s)).dot(V);
                    CHECK(std::abs(model.expectation(s, a, V) - dense) <= 1e-12);
                    CHECK(std::abs(model.expectation(s, a, V, V.sum()) - dense) <= 1e-12);
                }
            }
        }
    }
}

TEST_CASE("LaplaceModel with alpha 0 makes an unobserved pair a self-loop") {
    const std::vector<TransitionCount> counts{{0, 0, 1, 3.0}};
    const LaplaceModel model(3, 2, counts, 0.0);
    CHECK(model.prob(0, 0, 1) == 1.0);
    CHECK(model.prob(2, 1, 2) == 1.0);
    CHECK(model.prob(2, 1, 0) == 0.0);
    CHECK(model.prob(2, 1, 1) == 0.0);
    const auto succ = model.successors(2, 1);
    REQUIRE(succ.size() == 1);
    CHECK((*succ.begin()).s1 == 2);
    CHECK((*succ.begin()).count == 0.0);
    CHECK((*succ.begin()).prob == 1.0);
    Eigen::VectorXd V(3);
    V << 1.0, 2.0, 7.0;
    CHECK(model.expectation(2, 1, V) == 7.0);
}

TEST_CASE("LaplaceModel with alpha > 0 makes an unobserved pair uniform") {
    const LaplaceModel model(4, 1, std::vector<TransitionCount>{}, 0.5);
    for (std::size_t s1 = 0; s1 < 4; ++s1) {
        CHECK(model.prob(1, 0, s1) == 0.25);
    }
    CHECK(model.successors(1, 0).empty());
    CHECK(model.nonZeros() == 0);
}

TEST_CASE("LaplaceModel adds up repeats and drops zero counts") {
    const std::vector<TransitionCount> counts{
        {1, 0, 2, 2.0}, {0, 1, 0, 1.0}, {1, 0, 2, 3.0}, {1, 0, 0, 0.0}, {1, 1, 0, 4.0}};
    const LaplaceModel model(3, 2, counts, 1.0);
    CHECK(model.count(1, 0, 2) == 5.0);
    CHECK(model.count(1, 0, 0) == 0.0);
    CHECK(model.visits(1, 0) == 5.0);
    CHECK(model.totalVisits(1) == 9.0);
    CHECK(model.prob(1, 0, 2) == doctest::Approx(6.0 / 8.0));
    CHECK(model.prob(1, 0, 1) == doctest::Approx(1.0 / 8.0));
    CHECK(model.nonZeros() == 3);
    CHECK(model.successors(1, 0).size() == 1);
}

TEST_CASE("LaplaceModel from an Experience equals the one from its transitions") {
    Experience e(5, 2);
    e.record(0, 1, 4, 0.0);
    e.record(0, 1, 4, 0.0);
    e.record(0, 1, 2, 0.0, 0.5);
    e.record(3, 0, 3, 0.0);
    e.decay(0.5);
    const LaplaceModel fromExperience(e, 0.2);
    const std::vector<TransitionCount> list = e.transitions();
    const LaplaceModel fromList(5, 2, list, 0.2);
    for (std::size_t s = 0; s < 5; ++s) {
        for (std::size_t a = 0; a < 2; ++a) {
            for (std::size_t s1 = 0; s1 < 5; ++s1) {
                CHECK(fromExperience.prob(s, a, s1) == fromList.prob(s, a, s1));
            }
        }
    }
    CHECK(fromExperience.count(0, 1, 4) == 1.0);
    CHECK(fromExperience.prob(0, 1, 4) == doctest::Approx(1.2 / 2.25));
}

TEST_CASE("LaplaceModel::update gives exactly the arrays of a fresh build") {
    // Batches of new records on a live model: some only add to known successors (in place), some
    // add successors (CSR splice) and some lengthen a slice's longest row (slices rebuilt). After
    // each batch every array must equal a model built from scratch, bit for bit.
    for (const std::size_t A : {std::size_t{4}, std::size_t{3}}) { // 3: 87 rows, 3 outside slices
        const std::size_t S = 29;
        for (const double alpha : {0.0, 1.0 / 29.0, 1.0}) {
            CAPTURE(A);
            CAPTURE(alpha);
            std::mt19937 rng(11);
            Experience e(S, A);
            for (int i = 0; i < 400; ++i) {
                const auto s = std::size_t(rng() % 20); // states 20.. stay unobserved for a while
                e.record(s, rng() % A, (s + rng() % 5) % S, 0.0);
            }
            LaplaceModel live(e, alpha);
            int inPlace = 0;
            int spliced = 0;
            for (int batch = 0; batch < 60; ++batch) {
                std::vector<std::uint32_t> changed;
                const int n = 1 + static_cast<int>(rng() % 12);
                for (int i = 0; i < n; ++i) {
                    const auto s = std::size_t(rng() % S);
                    const auto a = std::size_t(rng() % A);
                    // Even batches: only successors the row already has (the in-place path).
                    // Odd ones: mostly s .. s+4, sometimes a new far one.
                    std::size_t s1 = rng() % 4 == 0 ? rng() % S : (s + rng() % 5) % S;
                    if (batch % 2 == 0) {
                        if (e.successors(s, a).empty()) {
                            continue;
                        }
                        s1 = (*e.successors(s, a).begin()).s1;
                    }
                    e.record(s, a, s1, 0.0, rng() % 3 == 0 ? 0.5 : 1.0);
                    changed.push_back(static_cast<std::uint32_t>(s * A + a));
                }
                const std::size_t nnzBefore = live.nonZeros();
                live.update(e, changed);
                (live.nonZeros() == nnzBefore ? inPlace : spliced) += 1;
                const LaplaceModel fresh(e, alpha);
                REQUIRE(t::firstDifference(live, fresh) == "");
                for (std::size_t s = 0; s < S; ++s) {
                    for (std::size_t act = 0; act < A; ++act) {
                        for (std::size_t s1 = 0; s1 < S; ++s1) {
                            REQUIRE(live.count(s, act, s1) == fresh.count(s, act, s1));
                        }
                    }
                }
            }
            CHECK(inPlace > 5); // both paths ran
            CHECK(spliced > 5);
        }
    }
}
