/** @file solvePolicy (Gauss-Seidel, span rule) against exact policy evaluation. */
#include "dense_mdp.hpp"
#include "dodge/learning/laplace_model.hpp"
#include "dodge/learning/policy_solver.hpp"
#include "dodge/learning/value_iteration.hpp"

#include <algorithm>
#include <doctest/doctest.h>
#include <vector>

using namespace dodge::learning;
namespace t = dodge::learning::test;

TEST_CASE("solvePolicy's policy is as good as the full solve's, within its bound") {
    for (unsigned seed : {31u, 32u, 33u, 34u}) {
        for (double alpha : {0.0, 1.0 / 25.0, 1.0}) {
            CAPTURE(seed);
            CAPTURE(alpha);
            const t::RandomModel m = t::randomModel(25, 4, seed);
            const LaplaceModel model(m.S, m.A, m.counts, alpha);
            ValueIteration vi(model, m.R);
            REQUIRE(vi.solve());
            const PolicySolution gs = solvePolicy(model, m.R);
            REQUIRE(gs.converged);
            MESSAGE("gs " << gs.sweeps << " jacobi " << vi.sweeps());

            const auto T = t::denseTransitions(m.S, m.A, m.counts, alpha);
            const Eigen::VectorXd Vpi = t::evaluatePolicy(T, m.R, 0.95, gs.policy);
            CHECK((Vpi - vi.values()).cwiseAbs().maxCoeff() <= vi.bound());

            const StateActionMatrix& Q = vi.q();
            for (Eigen::Index s = 0; s < Q.rows(); ++s) {
                std::vector<double> row(Q.row(s).begin(), Q.row(s).end());
                std::sort(row.rbegin(), row.rend());
                if (row[0] - row[1] > 2.0 * vi.bound()) {
                    CHECK(gs.policy[std::size_t(s)] == vi.policy()[std::size_t(s)]);
                }
            }
        }
    }
}

TEST_CASE("solvePolicy warm-started from its own answer stops almost at once") {
    const t::RandomModel m = t::randomModel(30, 4, 41);
    const LaplaceModel model(m.S, m.A, m.counts, 1.0);
    const PolicySolution cold = solvePolicy(model, m.R);
    REQUIRE(cold.converged);
    const PolicySolution warm = solvePolicy(model, m.R, cold.values);
    CHECK(warm.converged);
    CHECK(warm.sweeps <= 2);
    CHECK(cold.sweeps > warm.sweeps);
    CHECK(warm.policy == cold.policy);
}

TEST_CASE("solvePolicy at gamma 1 runs to maxSweeps") {
    const t::RandomModel m = t::randomModel(5, 2, 42);
    const LaplaceModel model(m.S, m.A, m.counts, 0.0);
    const PolicySolution sol = solvePolicy(model, m.R, Eigen::VectorXd(), {1.0, 1e-6, 25});
    CHECK_FALSE(sol.converged);
    CHECK(sol.sweeps == 25);
    CHECK(sol.policy.size() == 5);
}
