/** @file solveActing and the acting distribution. */
#include "dodge/learning/acting_solver.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace dodge::learning {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kBisections = 40;

/** Expected q under pi ∝ p exp((q - m) / tau) over the allowed actions; writes pi to out. */
double softExpectation(std::span<const double> q,
                       std::span<const double> p,
                       std::span<const std::uint8_t> ok,
                       double m,
                       double tau,
                       std::span<double> out) {
    double z = 0;
    for (std::size_t a = 0; a < q.size(); ++a) {
        out[a] = ok[a] ? p[a] * std::exp((q[a] - m) / tau) : 0.0;
        z += out[a];
    }
    double e = 0;
    for (std::size_t a = 0; a < q.size(); ++a) {
        out[a] /= z;
        e += out[a] * q[a];
    }
    return e;
}

} // namespace

void actingDistribution(std::span<const double> q,
                        std::span<const double> allowed,
                        std::span<const double> prior,
                        double valueLoss,
                        std::span<double> out) {
    const std::size_t A = q.size();
    assert(allowed.size() == A && prior.size() == A && out.size() == A && A <= 8);
    std::uint8_t ok[8] = {};
    double p[8] = {};
    double m = -kInf;
    double psum = 0;
    std::size_t n = 0;
    for (std::size_t a = 0; a < A; ++a) {
        ok[a] = allowed[a] > 0 ? 1 : 0;
        if (ok[a]) {
            ++n;
            m = std::max(m, q[a]);
            p[a] = std::max(prior[a], 0.0);
            psum += p[a];
        }
    }
    std::fill(out.begin(), out.end(), 0.0);
    if (n == 0) {
        return;
    }
    for (std::size_t a = 0; a < A; ++a) {
        if (ok[a]) {
            p[a] = psum > 0 ? p[a] / psum : 1.0 / static_cast<double>(n);
        }
    }
    if (!(valueLoss > 0)) {
        // Greedy: the best action; ties (equal Q) go to the larger prior, then the lower index.
        std::size_t best = A;
        for (std::size_t a = 0; a < A; ++a) {
            if (ok[a] && (best == A || q[a] > q[best] || (q[a] == q[best] && p[a] > p[best]))) {
                best = a;
            }
        }
        out[best] = 1.0;
        return;
    }
    const std::span<const double> ps(p, A);
    const std::span<const std::uint8_t> oks(ok, A);
    double eInf = 0;
    for (std::size_t a = 0; a < A; ++a) {
        eInf += ok[a] ? p[a] * q[a] : 0.0;
    }
    if (m - eInf <= valueLoss) {
        for (std::size_t a = 0; a < A; ++a) {
            out[a] = ok[a] ? p[a] : 0.0;
        }
        return;
    }
    // m - E_tau[q] grows with tau (its derivative is Var/tau^2): bisect on log tau, keeping
    // the low end, whose loss is <= valueLoss.
    double lo = std::log(1e-9 * std::max(1.0, std::abs(m)));
    double hi = std::log(1e9);
    for (int i = 0; i < kBisections; ++i) {
        const double mid = 0.5 * (lo + hi);
        const double e = softExpectation(q, ps, oks, m, std::exp(mid), out);
        (m - e <= valueLoss ? lo : hi) = mid;
    }
    softExpectation(q, ps, oks, m, std::exp(lo), out);
}

ActingSolution solveActing(const LaplaceModel& model,
                           const Rewards& R,
                           const StateActionMatrix& discount,
                           const ActingSpec& spec,
                           const Eigen::VectorXd& warm,
                           ActingSettings settings) {
    const std::size_t S = model.stateCount();
    const std::size_t A = model.actionCount();
    const auto Si = static_cast<Eigen::Index>(S);
    const auto Ai = static_cast<Eigen::Index>(A);
    assert(R.rows() == Si && R.cols() == Ai && discount.rows() == Si && discount.cols() == Ai);
    assert(spec.allowed.rows() == Si && spec.prior.rows() == Si && spec.follow.rows() == Si);
    assert(spec.decide.size() == S);
    const std::uint32_t* rowStart = model.rowStart().data();
    const std::uint32_t* cols = model.cols().data();
    const double* w = model.weights().data();
    const double* base = model.base().data();

    ActingSolution sol;
    sol.values = warm.size() == Si ? warm : Eigen::VectorXd::Zero(Si);
    sol.q = StateActionMatrix::Zero(Si, Ai);
    sol.residual = kInf;
    Eigen::VectorXd next(Si);
    std::vector<double> pi(A);
    const auto backup = [&](const Eigen::VectorXd& V) {
        const double sumV = V.sum();
        for (std::size_t r = 0; r < S * A; ++r) {
            double acc = 0;
            for (std::uint32_t k = rowStart[r]; k < rowStart[r + 1]; ++k) {
                acc += w[k] * V[cols[k]];
            }
            sol.q.data()[r] = R.data()[r] + discount.data()[r] * (acc + base[r] * sumV);
        }
    };
    // What s acts by: the acting distribution of its Q (decide) or its follow row.
    const auto distribution = [&](std::size_t s) -> std::span<const double> {
        if (!spec.decide[s]) {
            return {spec.follow.data() + s * A, A};
        }
        actingDistribution({sol.q.data() + s * A, A},
                           {spec.allowed.data() + s * A, A},
                           {spec.prior.data() + s * A, A},
                           spec.valueLoss,
                           pi);
        return pi;
    };
    const auto stateValue = [&](std::size_t s) {
        const std::span<const double> qs(sol.q.data() + s * A, A);
        const std::span<const double> dist = distribution(s);
        double v = 0;
        for (std::size_t a = 0; a < A; ++a) {
            v += dist[a] * qs[a];
        }
        return v;
    };
    while (sol.sweeps < settings.maxSweeps) {
        backup(sol.values);
        double res = 0;
        for (std::size_t s = 0; s < S; ++s) {
            next[static_cast<Eigen::Index>(s)] = stateValue(s);
            res = std::max(res,
                           std::abs(next[static_cast<Eigen::Index>(s)] -
                                    sol.values[static_cast<Eigen::Index>(s)]));
        }
        sol.values.swap(next);
        ++sol.sweeps;
        sol.residual = res;
        if (!sol.values.allFinite()) {
            sol.diverged = true;
            break;
        }
        if (res <= settings.epsilon) {
            sol.converged = true;
            break;
        }
    }
    // Q of the final V (the policy acts on it), and the most probable action per state.
    backup(sol.values);
    sol.policy.assign(S, 0);
    for (std::size_t s = 0; s < S; ++s) {
        const std::span<const double> dist = distribution(s);
        std::size_t best = 0;
        for (std::size_t a = 1; a < A; ++a) {
            if (dist[a] > dist[best]) {
                best = a;
            }
        }
        sol.policy[s] = best;
    }
    return sol;
}

} // namespace dodge::learning
