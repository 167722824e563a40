/** @file solveActing and actingDistribution: a dense reference with per-(s, a) discounts, follow
 *  states, the soft policy's loss bound and frequencies, and the OptionStats discounting. */
#include "dense_mdp.hpp"
#include "dodge/learning/acting_solver.hpp"
#include "dodge/learning/option_stats.hpp"
#include "dodge/learning/value_iteration.hpp"

#include <array>
#include <cmath>
#include <doctest/doctest.h>
#include <random>
#include <vector>

using namespace dodge::learning;
namespace t = dodge::learning::test;

namespace {

std::array<double, 4> dist(std::array<double, 4> q,
                           std::array<double, 4> allowed,
                           std::array<double, 4> prior,
                           double loss) {
    std::array<double, 4> out{};
    actingDistribution(q, allowed, prior, loss, out);
    return out;
}

/** A spec where every state decides over every action with a uniform prior. */
ActingSpec everywhere(std::size_t S, std::size_t A, double loss) {
    ActingSpec spec;
    const auto Si = static_cast<Eigen::Index>(S);
    const auto Ai = static_cast<Eigen::Index>(A);
    spec.allowed = StateActionMatrix::Ones(Si, Ai);
    spec.prior = StateActionMatrix::Ones(Si, Ai);
    spec.follow = StateActionMatrix::Zero(Si, Ai);
    spec.decide.assign(S, 1);
    spec.valueLoss = loss;
    return spec;
}

} // namespace

TEST_CASE("actingDistribution: greedy breaks ties towards the prior, never picks a disallowed "
          "action") {
    // Equal Q: the lowest index would be N; the player's favourite (E) wins instead.
    auto p = dist({1, 1, 1, 0}, {1, 1, 1, 1}, {0.1, 0.6, 0.3, 0}, 0.0);
    CHECK(p[1] == 1.0);
    // The best Q is not allowed (a blocked move): the best allowed one.
    p = dist({5, 1, 2, 0}, {0, 1, 1, 1}, {1, 1, 1, 1}, 0.0);
    CHECK(p[2] == 1.0);
    CHECK(p[0] == 0.0);
    p = dist({5, 1, 2, 0}, {0, 0, 0, 0}, {1, 1, 1, 1}, 0.0);
    CHECK(p[0] + p[1] + p[2] + p[3] == 0.0);
}

TEST_CASE("actingDistribution: a 70/30 player gives 70/30 where it costs little, greedy where it "
          "costs much") {
    // Calm: Q gap 0.01, budget 0.1: the player's frequencies exactly.
    auto p = dist({1.00, 0.99, 0, 0}, {1, 1, 0, 0}, {0.7, 0.3, 0, 0}, 0.1);
    CHECK(p[0] == doctest::Approx(0.7));
    CHECK(p[1] == doctest::Approx(0.3));
    // Near a ball: a gap of 10 against the player's favourite: almost never taken.
    p = dist({0, 10, 0, 0}, {1, 1, 0, 0}, {0.7, 0.3, 0, 0}, 0.1);
    CHECK(p[0] < 0.011);
    CHECK(10.0 - (p[0] * 0 + p[1] * 10) <= 0.1 + 1e-9);
    // In between, the loss is spent exactly: max Q - E[Q] = budget.
    p = dist({1.0, 0.5, 0.2, 0}, {1, 1, 1, 0}, {0.2, 0.5, 0.3, 0}, 0.1);
    const double e = p[0] * 1.0 + p[1] * 0.5 + p[2] * 0.2;
    CHECK(1.0 - e == doctest::Approx(0.1).epsilon(1e-6));
    CHECK(p[0] > p[1]);
    CHECK(p[1] > 0.0);
}

TEST_CASE("solveActing: greedy with one gamma equals the paper's value iteration") {
    for (unsigned seed = 1; seed <= 5; ++seed) {
        CAPTURE(seed);
        const t::RandomModel m = t::randomModel(20, 4, seed);
        const LaplaceModel model(m.S, m.A, m.counts, 0.05);
        ValueIterationSettings vs;
        vs.epsilon = 1e-10;
        ValueIteration vi(model, m.R, vs);
        vi.solve();
        const StateActionMatrix g = StateActionMatrix::Constant(20, 4, vs.gamma);
        ActingSettings as;
        as.epsilon = 1e-10;
        const ActingSolution sol = solveActing(model, m.R, g, everywhere(20, 4, 0.0), {}, as);
        CHECK(sol.converged);
        CHECK((sol.values - vi.values()).cwiseAbs().maxCoeff() < 1e-8);
        CHECK(sol.policy == vi.policy());
    }
}

TEST_CASE("solveActing: per-(s, a) discounts and follow states against a dense reference") {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (unsigned seed = 1; seed <= 5; ++seed) {
        CAPTURE(seed);
        const std::size_t S = 15;
        const std::size_t A = 5;
        const t::RandomModel m = t::randomModel(S, A, seed);
        const double alpha = 0.1;
        const LaplaceModel model(S, A, m.counts, alpha);
        const std::vector<Eigen::MatrixXd> T = t::denseTransitions(S, A, m.counts, alpha);
        StateActionMatrix g(15, 5);
        for (Eigen::Index i = 0; i < g.size(); ++i) {
            g.data()[i] = 0.5 + 0.45 * u(rng); // E[gamma^k] of options of different lengths
        }
        ActingSpec spec = everywhere(S, A, 0.0);
        for (std::size_t s = 0; s < S; ++s) {
            if (s % 3 == 0) { // something else moves here: a fixed distribution
                spec.decide[s] = 0;
                spec.follow.row(static_cast<Eigen::Index>(s)) << 0.1, 0.2, 0.3, 0.4, 0.0;
            }
            if (s % 3 == 1) { // an action never tried: not in the acting set
                spec.allowed(static_cast<Eigen::Index>(s), 0) = 0;
            }
        }
        ActingSettings as;
        as.epsilon = 1e-11;
        const ActingSolution sol = solveActing(model, m.R, g, spec, {}, as);
        REQUIRE(sol.converged);
        // Dense: iterate the same operator to its fixed point, written out independently.
        Eigen::VectorXd V = Eigen::VectorXd::Zero(15);
        for (int it = 0; it < 5000; ++it) {
            Eigen::VectorXd next(15);
            for (std::size_t s = 0; s < S; ++s) {
                const auto si = static_cast<Eigen::Index>(s);
                double best = -1e300;
                double follow = 0;
                for (std::size_t a = 0; a < A; ++a) {
                    const auto ai = static_cast<Eigen::Index>(a);
                    const double q = m.R(si, ai) + g(si, ai) * T[a].row(si).dot(V);
                    follow += spec.follow(si, ai) * q;
                    if (spec.allowed(si, ai) > 0) {
                        best = std::max(best, q);
                    }
                }
                next[si] = spec.decide[s] ? best : follow;
            }
            V = next;
        }
        CHECK((sol.values - V).cwiseAbs().maxCoeff() < 1e-8);
        for (std::size_t s = 0; s < S; s += 3) {
            CHECK(sol.policy[s] == 3); // follow: its most probable action
        }
        for (std::size_t s = 1; s < S; s += 3) {
            CHECK(sol.policy[s] != 0); // never the action outside the acting set
        }
    }
}

TEST_CASE("solveActing: the soft backup is the expected Q of the policy it acts with") {
    const t::RandomModel m = t::randomModel(25, 4, 11);
    const LaplaceModel model(m.S, m.A, m.counts, 0.04);
    const StateActionMatrix g = StateActionMatrix::Constant(25, 4, 0.9);
    ActingSpec spec = everywhere(25, 4, 0.3);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0.1, 1.0);
    for (Eigen::Index i = 0; i < spec.prior.size(); ++i) {
        spec.prior.data()[i] = u(rng);
    }
    ActingSettings as;
    as.epsilon = 1e-10;
    const ActingSolution soft = solveActing(model, m.R, g, spec, {}, as);
    REQUIRE(soft.converged);
    spec.valueLoss = 0;
    const ActingSolution greedy = solveActing(model, m.R, g, spec, {}, as);
    for (Eigen::Index s = 0; s < 25; ++s) {
        std::array<double, 4> p{};
        actingDistribution({soft.q.data() + s * 4, 4},
                           {spec.allowed.data() + s * 4, 4},
                           {spec.prior.data() + s * 4, 4},
                           0.3,
                           p);
        double e = 0;
        for (int a = 0; a < 4; ++a) {
            e += p[static_cast<std::size_t>(a)] * soft.q(s, a);
        }
        CHECK(soft.values[s] == doctest::Approx(e).epsilon(1e-8));
        CHECK(soft.q.row(s).maxCoeff() - e <= 0.3 + 1e-9);
        // Each backup loses at most the budget: V_soft >= V* - budget / (1 - 0.9).
        CHECK(soft.values[s] >= greedy.values[s] - 0.3 / (1 - 0.9) - 1e-9);
        CHECK(soft.values[s] <= greedy.values[s] + 1e-9);
    }
}

TEST_CASE("OptionStats: E[gamma^k] and E[sum gamma^t r_t] from durations and per-tick sums") {
    OptionStats st(3, 5, 8);
    const std::vector<double> two{1.0, 2.0};
    const std::vector<double> four{0.5, 0.5, 0.5, -10.0};
    st.add(1, 2, two);
    st.add(1, 2, four);
    const double gamma = 0.9;
    CHECK(st.count(1, 2) == 2.0);
    CHECK(st.executions(1, 2, 2) == 1.0);
    CHECK(st.executions(1, 2, 4) == 1.0);
    CHECK(st.discount(1, 2, gamma, -1) == doctest::Approx((0.81 + 0.6561) / 2));
    const double r2 = 1.0 + 0.9 * 2.0;
    const double r4 = 0.5 + 0.9 * 0.5 + 0.81 * 0.5 - 0.729 * 10.0;
    CHECK(st.discountedReward(1, 2, gamma) == doctest::Approx((r2 + r4) / 2));
    CHECK(st.discount(0, 0, gamma, -1) == -1.0); // never executed: the caller's fallback
    CHECK(st.meanDiscount(2, gamma, -1) == doctest::Approx((0.81 + 0.6561) / 2));
    // Fading changes weights, not means; a fresh execution then counts more than the old ones.
    for (int i = 0; i < 40; ++i) {
        st.decay(1e-5); // 1e-200 in all: crosses the renormalisation threshold once
    }
    CHECK(st.discount(1, 2, gamma, -1) == doctest::Approx((0.81 + 0.6561) / 2));
    st.add(1, 2, two);
    CHECK(st.discount(1, 2, gamma, -1) == doctest::Approx(0.81));
    CHECK(st.touched(1, 2));
    st.clear();
    CHECK(!st.touched(1, 2));
}
