/** @file Test helpers: random count models and a dense reference MDP solver to check against. */
#pragma once

#include "dodge/learning/laplace_model.hpp"
#include "dodge/learning/policy.hpp"
#include "dodge/learning/rewards.hpp"
#include "dodge/learning/transition_count.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <random>
#include <string>
#include <vector>

namespace dodge::learning::test {

/** A random sparse count model: some (s, a) unobserved, fractional and repeated counts. */
struct RandomModel {
    std::size_t S = 0;
    std::size_t A = 0;
    std::vector<TransitionCount> counts;
    Rewards R;
};

inline RandomModel randomModel(std::size_t S, std::size_t A, unsigned seed, double unseen = 0.25) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    RandomModel m;
    m.S = S;
    m.A = A;
    m.R.resize(static_cast<Eigen::Index>(S), static_cast<Eigen::Index>(A));
    for (std::size_t s = 0; s < S; ++s) {
        for (std::size_t a = 0; a < A; ++a) {
            m.R(static_cast<Eigen::Index>(s), static_cast<Eigen::Index>(a)) = 2.0 * u(rng) - 1.0;
            if (u(rng) < unseen) {
                continue;
            }
            const int successors = 1 + static_cast<int>(u(rng) * 5);
            for (int k = 0; k < successors; ++k) {
                const auto s1 = static_cast<std::size_t>(u(rng) * static_cast<double>(S)) % S;
                const double n = k % 2 == 0 ? std::floor(1.0 + u(rng) * 20.0) : 0.5 + u(rng) * 3.0;
                m.counts.push_back({s, a, s1, n});
            }
        }
    }
    return m;
}

/** Dense T: one S x S matrix per action, straight from the formula (N + alpha) / (N + alpha S). */
inline std::vector<Eigen::MatrixXd> denseTransitions(std::size_t S,
                                                     std::size_t A,
                                                     const std::vector<TransitionCount>& counts,
                                                     double alpha) {
    const auto n = static_cast<Eigen::Index>(S);
    std::vector<Eigen::MatrixXd> N(A, Eigen::MatrixXd::Zero(n, n));
    for (const TransitionCount& c : counts) {
        N[c.a](static_cast<Eigen::Index>(c.s), static_cast<Eigen::Index>(c.s1)) += c.n;
    }
    std::vector<Eigen::MatrixXd> T(A, Eigen::MatrixXd::Zero(n, n));
    for (std::size_t a = 0; a < A; ++a) {
        for (Eigen::Index s = 0; s < n; ++s) {
            const double total = N[a].row(s).sum() + alpha * static_cast<double>(S);
            if (total == 0.0) {
                T[a](s, s) = 1.0;
            } else {
                T[a].row(s) = (N[a].row(s).array() + alpha) / total;
            }
        }
    }
    return T;
}

/** The dense reference of one Jacobi sweep: Q = R + gamma T_a V. */
inline StateActionMatrix denseQ(const std::vector<Eigen::MatrixXd>& T,
                                const Rewards& R,
                                double gamma,
                                const Eigen::VectorXd& V) {
    StateActionMatrix Q(R.rows(), R.cols());
    for (std::size_t a = 0; a < T.size(); ++a) {
        Q.col(static_cast<Eigen::Index>(a)) =
            R.col(static_cast<Eigen::Index>(a)) + gamma * (T[a] * V);
    }
    return Q;
}

/** Dense Figure 1 value iteration: returns V after k sweeps or at convergence. */
struct DenseResult {
    Eigen::VectorXd V;
    StateActionMatrix Q;
    std::size_t sweeps = 0;
};

inline DenseResult denseValueIteration(const std::vector<Eigen::MatrixXd>& T,
                                       const Rewards& R,
                                       double gamma,
                                       double epsilon,
                                       std::size_t maxSweeps) {
    DenseResult out;
    out.V = Eigen::VectorXd::Zero(R.rows());
    out.Q = StateActionMatrix::Zero(R.rows(), R.cols());
    while (out.sweeps < maxSweeps) {
        out.Q = denseQ(T, R, gamma, out.V);
        const Eigen::VectorXd next = out.Q.rowwise().maxCoeff();
        const double residual = (next - out.V).cwiseAbs().maxCoeff();
        out.V = next;
        ++out.sweeps;
        if (residual <= epsilon) {
            break;
        }
    }
    return out;
}

/** Exact value of a fixed policy: solve (I - gamma T_pi) V = R_pi densely. */
inline Eigen::VectorXd evaluatePolicy(const std::vector<Eigen::MatrixXd>& T,
                                      const Rewards& R,
                                      double gamma,
                                      const Policy& pi) {
    const Eigen::Index n = R.rows();
    Eigen::MatrixXd M = Eigen::MatrixXd::Identity(n, n);
    Eigen::VectorXd r(n);
    for (Eigen::Index s = 0; s < n; ++s) {
        const std::size_t a = pi[static_cast<std::size_t>(s)];
        M.row(s) -= gamma * T[a].row(s);
        r[s] = R(s, static_cast<Eigen::Index>(a));
    }
    return M.partialPivLu().solve(r);
}

/** Which array of two models differs ("" when every one is equal, bit for bit): the CSR,
 *  the per-row prior parts and visits, and the SIMD slices. */
inline std::string firstDifference(const LaplaceModel& a, const LaplaceModel& b) {
    auto same = [](auto x, auto y) { return std::equal(x.begin(), x.end(), y.begin(), y.end()); };
    if (!same(a.rowStart(), b.rowStart())) {
        return "rowStart";
    }
    if (!same(a.cols(), b.cols())) {
        return "cols";
    }
    if (!same(a.weights(), b.weights())) {
        return "weights";
    }
    if (!same(a.base(), b.base())) {
        return "base";
    }
    for (std::size_t s = 0; s < a.stateCount(); ++s) {
        for (std::size_t act = 0; act < a.actionCount(); ++act) {
            if (a.visits(s, act) != b.visits(s, act)) {
                return "visits";
            }
        }
    }
    const LaplaceModel::Slices sa = a.slices();
    const LaplaceModel::Slices sb = b.slices();
    if (sa.count != sb.count || !same(sa.start, sb.start)) {
        return "slice starts";
    }
    if (!same(sa.cols, sb.cols)) {
        return "slice cols";
    }
    if (!same(sa.weights, sb.weights)) {
        return "slice weights";
    }
    return "";
}

} // namespace dodge::learning::test
