/** @file solvePolicy (span rule, Jacobi and Gauss-Seidel) against exact policy evaluation. */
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
    for (const PolicySweep sweep : {PolicySweep::Jacobi, PolicySweep::GaussSeidel}) {
        for (unsigned seed : {31u, 32u, 33u, 34u}) {
            for (double alpha : {0.0, 1.0 / 25.0, 1.0}) {
                CAPTURE(sweep == PolicySweep::Jacobi);
                CAPTURE(seed);
                CAPTURE(alpha);
                const t::RandomModel m = t::randomModel(25, 4, seed);
                const LaplaceModel model(m.S, m.A, m.counts, alpha);
                ValueIteration vi(model, m.R);
                REQUIRE(vi.solve());
                PolicySolverSettings settings;
                settings.sweep = sweep;
                const PolicySolution fast = solvePolicy(model, m.R, Eigen::VectorXd(), settings);
                REQUIRE(fast.converged);
                CHECK(fast.span < 1e-6 * 0.05 / 0.95);
                if (alpha > 0.0) {
                    CHECK(fast.sweeps < vi.sweeps()); // the point of the span rule
                }

                const auto T = t::denseTransitions(m.S, m.A, m.counts, alpha);
                const Eigen::VectorXd Vpi = t::evaluatePolicy(T, m.R, 0.95, fast.policy);
                CHECK((Vpi - vi.values()).cwiseAbs().maxCoeff() <= vi.bound());

                const StateActionMatrix& Q = vi.q();
                for (Eigen::Index s = 0; s < Q.rows(); ++s) {
                    std::vector<double> row(Q.row(s).begin(), Q.row(s).end());
                    std::sort(row.rbegin(), row.rend());
                    if (row[0] - row[1] > 2.0 * vi.bound()) {
                        CHECK(fast.policy[std::size_t(s)] == vi.policy()[std::size_t(s)]);
                    }
                }
            }
        }
    }
}

TEST_CASE("solvePolicy with Jacobi sweeps on a well-mixed model stops in a few sweeps") {
    const t::RandomModel m = t::randomModel(40, 4, 51);
    const LaplaceModel model(m.S, m.A, m.counts, 1.0);
    const PolicySolution sol = solvePolicy(model, m.R);
    CHECK(sol.converged);
    CHECK(sol.sweeps < 40);
}

TEST_CASE("solvePolicy warm-started from its own answer stops almost at once") {
    for (const PolicySweep sweep : {PolicySweep::Jacobi, PolicySweep::GaussSeidel}) {
        CAPTURE(sweep == PolicySweep::Jacobi);
        const t::RandomModel m = t::randomModel(30, 4, 41);
        const LaplaceModel model(m.S, m.A, m.counts, 0.1);
        PolicySolverSettings settings;
        settings.sweep = sweep;
        const PolicySolution cold = solvePolicy(model, m.R, Eigen::VectorXd(), settings);
        REQUIRE(cold.converged);
        const PolicySolution warm = solvePolicy(model, m.R, cold.values, settings);
        CHECK(warm.converged);
        CHECK(warm.sweeps <= 2);
        CHECK(cold.sweeps > warm.sweeps);
        CHECK(warm.policy == cold.policy);
    }
}

TEST_CASE("solvePolicy at gamma 1 runs to maxSweeps") {
    const t::RandomModel m = t::randomModel(5, 2, 42);
    const LaplaceModel model(m.S, m.A, m.counts, 0.0);
    const PolicySolution sol = solvePolicy(model, m.R, Eigen::VectorXd(), {1.0, 1e-6, 25});
    CHECK_FALSE(sol.converged);
    CHECK(sol.sweeps == 25);
    CHECK(sol.policy.size() == 5);
}
