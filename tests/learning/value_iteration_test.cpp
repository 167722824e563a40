/** @file ValueIteration: hand-solved MDPs, a dense reference, stepping, ties, gamma = 1. */
#include "dense_mdp.hpp"
#include "dodge/learning/laplace_model.hpp"
#include "dodge/learning/policy_solver.hpp"
#include "dodge/learning/value_iteration.hpp"

#include <cmath>
#include <doctest/doctest.h>
#include <limits>
#include <string>
#include <vector>

using namespace dodge::learning;
namespace t = dodge::learning::test;

namespace {

/**
 * A one-dimensional corridor drawn as ASCII: '.' floor, 'G' goal. Actions 0 = left, 1 = right;
 * moving into an end wall stays put; the goal is absorbing and pays 1 per step spent in it.
 */
struct Corridor {
    std::vector<TransitionCount> counts;
    Rewards R;
};

Corridor corridor(const std::string& map) {
    Corridor c;
    const std::size_t S = map.size();
    c.R = Rewards::Zero(Eigen::Index(S), 2);
    for (std::size_t s = 0; s < S; ++s) {
        if (map[s] == 'G') {
            c.counts.push_back({s, 0, s, 1.0});
            c.counts.push_back({s, 1, s, 1.0});
            c.R(Eigen::Index(s), 0) = 1.0;
            c.R(Eigen::Index(s), 1) = 1.0;
            continue;
        }
        c.counts.push_back({s, 0, s == 0 ? 0 : s - 1, 5.0});
        c.counts.push_back({s, 1, s + 1 == S ? s : s + 1, 5.0});
    }
    return c;
}

std::string arrows(const Policy& pi) {
    std::string out;
    for (std::size_t a : pi) {
        out += a == 0 ? '<' : '>';
    }
    return out;
}

} // namespace

TEST_CASE("ValueIteration solves a two-state chain in closed form") {
    // State 1 pays 1 and moves to 0; state 0 pays 2 and stays. V0 = 2/(1-g), V1 = 1 + g V0.
    const double g = 0.9;
    const std::vector<TransitionCount> counts{{0, 0, 0, 3.0}, {1, 0, 0, 2.0}};
    Rewards R(2, 1);
    R << 2.0, 1.0;
    ValueIteration vi(LaplaceModel(2, 1, counts, 0.0), R, {g, 1e-9, 100000});
    REQUIRE(vi.solve());
    const double V0 = 2.0 / (1.0 - g);
    CHECK(std::abs(vi.values()[0] - V0) <= vi.bound());
    CHECK(std::abs(vi.values()[1] - (1.0 + g * V0)) <= vi.bound());
    CHECK(std::abs(vi.values()[0] - V0) <= 1e-7);
    CHECK(vi.bound() == doctest::Approx(2.0 * 1e-9 * g / (1.0 - g)));
    // Each sweep closes the gap by a factor g: V0_t = 2 (1 - g^t) / (1 - g).
    const auto sweeps = static_cast<double>(vi.sweeps());
    CHECK(vi.values()[0] == doctest::Approx(2.0 * (1.0 - std::pow(g, sweeps)) / (1.0 - g)));
}

TEST_CASE("ValueIteration points every corridor cell at the goal") {
    //                               0123456
    const Corridor c = corridor("..G....");
    ValueIteration vi(LaplaceModel(7, 2, c.counts, 0.0), c.R);
    REQUIRE(vi.solve());
    // The goal's two actions tie (both stay): the lowest index, '<', wins.
    CHECK(arrows(vi.policy()) == ">><<<<<");
    // Values fall by gamma per step of distance from the goal.
    CHECK(std::abs(vi.values()[1] - 0.95 * vi.values()[2]) <= 2.0 * vi.bound());
    CHECK(std::abs(vi.values()[2] - 20.0) <= vi.bound());
    CHECK(vi.values()[6] < vi.values()[5]);
}

TEST_CASE("ValueIteration with a prior still heads for the goal") {
    const Corridor c = corridor(".....G");
    ValueIteration vi(LaplaceModel(6, 2, c.counts, 0.1), c.R);
    REQUIRE(vi.solve());
    CHECK(arrows(vi.policy()).substr(0, 5) == ">>>>>");
}

TEST_CASE("ValueIteration equals the dense reference on random models") {
    for (unsigned seed : {11u, 12u, 13u}) {
        for (std::size_t S : {std::size_t{7}, std::size_t{23}}) {
            const t::RandomModel m = t::randomModel(S, 3, seed);
            for (double alpha : {0.0, 1.0 / static_cast<double>(S), 1.0}) {
                CAPTURE(seed);
                CAPTURE(S);
                CAPTURE(alpha);
                const auto T = t::denseTransitions(m.S, m.A, m.counts, alpha);
                const t::DenseResult ref = t::denseValueIteration(T, m.R, 0.9, 1e-6, 100000);
                ValueIteration vi(
                    LaplaceModel(m.S, m.A, m.counts, alpha), m.R, {0.9, 1e-6, 100000});
                REQUIRE(vi.solve());
                CHECK(vi.sweeps() == ref.sweeps);
                CHECK((vi.values() - ref.V).cwiseAbs().maxCoeff() <= 1e-9);
                CHECK((vi.q() - ref.Q).cwiseAbs().maxCoeff() <= 1e-9);
                CHECK(vi.policy() == greedyPolicy(ref.Q));
                CHECK(vi.residualHistory().size() == vi.sweeps());
                CHECK(vi.residualHistory().back() == vi.residual());
                CHECK(vi.residual() <= 1e-6);
            }
        }
    }
}

TEST_CASE("ValueIteration steps one Jacobi sweep at a time") {
    const t::RandomModel m = t::randomModel(9, 2, 5);
    const double alpha = 0.5;
    const auto T = t::denseTransitions(m.S, m.A, m.counts, alpha);
    ValueIteration vi(LaplaceModel(m.S, m.A, m.counts, alpha), m.R);
    CHECK(vi.sweeps() == 0);
    CHECK(vi.residual() == std::numeric_limits<double>::infinity());
    CHECK_FALSE(vi.converged());
    CHECK(vi.values().isZero());
    for (std::size_t k = 1; k <= 6; ++k) {
        CAPTURE(k);
        vi.step();
        const t::DenseResult ref = t::denseValueIteration(T, m.R, 0.95, 0.0, k);
        CHECK(vi.sweeps() == k);
        CHECK((vi.values() - ref.V).cwiseAbs().maxCoeff() <= 1e-12);
        CHECK((vi.q() - ref.Q).cwiseAbs().maxCoeff() <= 1e-12);
    }
    vi.reset();
    CHECK(vi.sweeps() == 0);
    CHECK(vi.values().isZero());
    CHECK(vi.residualHistory().empty());
    CHECK(vi.residual() == std::numeric_limits<double>::infinity());
}

TEST_CASE("ValueIteration warm-started from its fixed point converges in one sweep") {
    const t::RandomModel m = t::randomModel(10, 3, 8);
    ValueIteration vi(LaplaceModel(m.S, m.A, m.counts, 1.0), m.R, {0.95, 1e-8, 100000});
    REQUIRE(vi.solve());
    const std::size_t cold = vi.sweeps();
    const Eigen::VectorXd V = vi.values();
    vi.setValues(V);
    CHECK(vi.sweeps() == 0);
    CHECK(vi.solve());
    CHECK(vi.sweeps() <= 2);
    CHECK(cold > 50);
}

TEST_CASE("ValueIteration breaks ties towards the lowest action") {
    // Zero rewards: every Q is exactly 0, so every action ties.
    const t::RandomModel m = t::randomModel(6, 4, 3);
    ValueIteration vi(LaplaceModel(m.S, m.A, m.counts, 1.0), Rewards::Zero(6, 4));
    REQUIRE(vi.solve());
    CHECK(vi.policy() == Policy(6, 0));
    CHECK(greedyPolicy(StateActionMatrix::Constant(3, 4, 2.5)) == Policy(3, 0));
}

TEST_CASE("ValueIteration at gamma 1 stops at maxSweeps without converging") {
    // A single self-loop paying 1: V_t = t, so every residual is 1.
    const std::vector<TransitionCount> counts{{0, 0, 0, 1.0}};
    Rewards R(1, 1);
    R << 1.0;
    ValueIteration vi(LaplaceModel(1, 1, counts, 0.0), R, {1.0, 1e-6, 40});
    CHECK_FALSE(vi.solve());
    CHECK_FALSE(vi.converged());
    CHECK(vi.sweeps() == 40);
    CHECK(vi.residual() == 1.0);
    CHECK(vi.values()[0] == 40.0);
    CHECK(std::isinf(vi.bound()));
}

TEST_CASE("ValueIteration owns its model and rewards") {
    ValueIteration vi(LaplaceModel(1, 1, std::vector<TransitionCount>{}, 0.0), Rewards::Zero(1, 1));
    {
        const t::RandomModel m = t::randomModel(8, 2, 21);
        LaplaceModel model(m.S, m.A, m.counts, 0.25);
        Rewards R = m.R;
        vi = ValueIteration(model, R);
        R.setZero(); // must not reach the solver's copy
    }
    REQUIRE(vi.solve());
    CHECK(vi.values().size() == 8);
    CHECK_FALSE(vi.values().isZero());
}

TEST_CASE("ValueIteration reports values that overflow as diverged, never converged") {
    // State 0 loops on itself with reward 1e308: V_2 = 1e308 + 0.95e308 = inf, then inf - inf.
    const std::vector<TransitionCount> counts{{0, 0, 0, 1.0}, {1, 0, 1, 1.0}};
    Rewards R = Rewards::Zero(2, 1);
    R(0, 0) = 1e308;
    for (const double alpha : {0.0, 0.5}) {
        CAPTURE(alpha);
        ValueIteration solved(LaplaceModel(2, 1, counts, alpha), R);
        CHECK_FALSE(solved.solve());
        CHECK(solved.diverged());
        CHECK_FALSE(solved.converged());
        CHECK(solved.sweeps() < 10); // stops once V is not finite
        ValueIteration stepped(LaplaceModel(2, 1, counts, alpha), R);
        for (int i = 0; i < 5; ++i) {
            stepped.step();
        }
        CHECK(stepped.diverged());
        CHECK_FALSE(stepped.converged());
        stepped.reset();
        CHECK_FALSE(stepped.diverged());
        const PolicySolution fast = solvePolicy(LaplaceModel(2, 1, counts, alpha), R);
        CHECK_FALSE(fast.converged);
    }
    // A finite solve of the same shape is not flagged.
    R(0, 0) = 1.0;
    ValueIteration fine(LaplaceModel(2, 1, counts, 0.0), R);
    CHECK(fine.solve());
    CHECK_FALSE(fine.diverged());
}

TEST_CASE("valueBound: the one bound formula, +inf at gamma 1, growing with gamma and epsilon") {
    CHECK(std::isinf(dodge::learning::valueBound(1e-6, 1.0)));
    CHECK(dodge::learning::valueBound(1e-6, 0.0) == 0.0);
    CHECK(dodge::learning::valueBound(1e-6, 0.5) < dodge::learning::valueBound(1e-6, 0.9));
    CHECK(dodge::learning::valueBound(1e-6, 0.9) < dodge::learning::valueBound(1e-3, 0.9));
    // gamma 0.5: 2 eps gamma / (1 - gamma) = 2 eps.
    CHECK(dodge::learning::valueBound(0.25, 0.5) == doctest::Approx(0.5));
}

TEST_CASE("alphaOr: the given prior, else the one default 1 / |S|") {
    CHECK(dodge::learning::alphaOr(std::nullopt, 4) == 0.25);
    CHECK(dodge::learning::alphaOr(0.0, 4) == 0.0);
    CHECK(dodge::learning::alphaOr(2.5, 4) == 2.5);
    CHECK(dodge::learning::defaultAlpha(1184) * 1184 == doctest::Approx(1.0));
}
