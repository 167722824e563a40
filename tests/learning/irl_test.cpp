/** @file Maximum causal entropy IRL: the soft backup against a dense reference, the gradient
 *  against central finite differences, the prior and the bound, and recovery of known weights
 *  on random 50-state MDPs from 10 000 sampled transitions. */
#include "dense_mdp.hpp"
#include "dodge/learning/experience.hpp"
#include "dodge/learning/irl.hpp"
#include "dodge/learning/option_stats.hpp"

#include <array>
#include <cmath>
#include <doctest/doctest.h>
#include <limits>
#include <random>
#include <vector>

using namespace dodge::learning;
namespace t = dodge::learning::test;

namespace {

using Index = Eigen::Index;

FeatureMatrix randomFeatures(std::size_t S, std::size_t A, Index K, std::mt19937& rng) {
    std::normal_distribution<double> g(0.0, 1.0);
    FeatureMatrix phi(static_cast<Index>(S * A), K);
    for (Index i = 0; i < phi.size(); ++i) {
        phi.data()[i] = g(rng);
    }
    return phi;
}

/** A small MDP exercising every part of the spec: per-(s, a) discounts, forbidden actions,
 *  a log-prior, per-state temperatures, follow states; counts also on ignored entries. */
struct Small {
    std::size_t S = 7;
    std::size_t A = 3;
    Index K = 4;
    t::RandomModel rm;
    LaplaceModel model;
    SoftSpec spec;
    FeatureMatrix phi;
    StateActionMatrix counts;
    IrlPrior prior;
    Eigen::VectorXd w;

    explicit Small(unsigned seed) : rm(t::randomModel(S, A, seed)), model(S, A, rm.counts, 0.3) {
        std::mt19937 rng(seed * 7919u + 1u);
        std::uniform_real_distribution<double> u(0.0, 1.0);
        const auto Si = static_cast<Index>(S);
        const auto Ai = static_cast<Index>(A);
        spec.discount.resize(Si, Ai);
        spec.allowed = StateActionMatrix::Ones(Si, Ai);
        spec.logPrior.resize(Si, Ai);
        spec.follow.resize(Si, Ai);
        spec.tau.resize(Si);
        spec.decide.assign(S, 1);
        counts.resize(Si, Ai);
        for (Index s = 0; s < Si; ++s) {
            spec.tau[s] = 0.5 + 1.5 * u(rng);
            spec.decide[static_cast<std::size_t>(s)] = s % 4 == 3 ? 0 : 1;
            double fsum = 0;
            for (Index a = 0; a < Ai; ++a) {
                spec.discount(s, a) = 0.5 + 0.4 * u(rng);
                spec.logPrior(s, a) = 0.8 * std::log(0.1 + u(rng));
                spec.follow(s, a) = u(rng);
                fsum += spec.follow(s, a);
                counts(s, a) = u(rng) < 0.2 ? 0.0 : std::floor(u(rng) * 8.0);
            }
            spec.follow.row(s) /= fsum;
            if (s % 3 == 1) {
                spec.allowed(s, s % Ai) = 0; // forbidden; its count must be ignored
            }
        }
        phi = randomFeatures(S, A, K, rng);
        w.resize(K);
        prior.mean.resize(K);
        prior.sigma.resize(K);
        for (Index k = 0; k < K; ++k) {
            w[k] = 2.0 * u(rng) - 1.0;
            prior.mean[k] = 2.0 * u(rng) - 1.0;
            prior.sigma[k] = 0.5 + u(rng);
        }
    }
};

/** Dense Q = R + D T V and the soft V of it, as a reference for solveSoft. */
Eigen::VectorXd denseSoftBackup(const std::vector<Eigen::MatrixXd>& T,
                                const Rewards& R,
                                const SoftSpec& spec,
                                const Eigen::VectorXd& V) {
    const Index S = R.rows();
    const Index A = R.cols();
    Eigen::VectorXd out(S);
    for (Index s = 0; s < S; ++s) {
        Eigen::VectorXd q(A);
        for (Index a = 0; a < A; ++a) {
            q[a] = R(s, a) + spec.discount(s, a) * T[static_cast<std::size_t>(a)].row(s).dot(V);
        }
        if (!spec.decide[static_cast<std::size_t>(s)]) {
            out[s] = spec.follow.row(s).dot(q);
            continue;
        }
        const double tau = spec.tau[s];
        double z = 0;
        for (Index a = 0; a < A; ++a) {
            if (spec.allowed(s, a) > 0) {
                z += std::exp(q[a] / tau + spec.logPrior(s, a));
            }
        }
        out[s] = tau * std::log(z);
    }
    return out;
}

double objectiveAt(const Small& m, const Eigen::VectorXd& w, SoftSettings st) {
    return evaluateIrl(m.model, m.phi, m.spec, m.counts, m.prior, w, {}, st).objective();
}

/** The rest of the recovery setup: a sparse true kernel, features, weights and samples. */
struct Recovery {
    std::size_t S = 50;
    std::size_t A = 4;
    Index K = 6;
    double gamma = 0.9;
    double tau = 1.0;
    LaplaceModel truth;
    FeatureMatrix phi;
    Eigen::VectorXd wTrue;
    SoftSpec spec;
    SoftSolution trueSolution;
    StateActionMatrix counts;
    std::vector<TransitionCount> seen;

    static std::vector<TransitionCount> kernel(std::size_t S, std::size_t A, std::mt19937& rng) {
        std::uniform_int_distribution<std::size_t> state(0, S - 1);
        std::uniform_int_distribution<int> n(1, 10);
        std::vector<TransitionCount> out;
        for (std::size_t s = 0; s < S; ++s) {
            for (std::size_t a = 0; a < A; ++a) {
                for (int k = 0; k < 3; ++k) {
                    out.push_back({s, a, state(rng), static_cast<double>(n(rng))});
                }
            }
        }
        return out;
    }

    /** hitWeight, when finite, replaces the true weight of feature 0 before sampling. */
    Recovery(unsigned seed,
             std::size_t transitions,
             double hitWeight = std::numeric_limits<double>::quiet_NaN())
        : truth([&] {
              std::mt19937 rng(seed);
              return LaplaceModel(50, 4, kernel(50, 4, rng), 0.0);
          }()) {
        std::mt19937 rng(seed + 1000u);
        phi = randomFeatures(S, A, K, rng);
        std::normal_distribution<double> g(0.0, 1.0);
        wTrue.resize(K);
        for (Index k = 0; k < K; ++k) {
            wTrue[k] = g(rng);
        }
        if (!std::isnan(hitWeight)) {
            wTrue[0] = hitWeight;
        }
        spec = uniformSoftSpec(S, A, gamma, tau);
        trueSolution = solveSoft(truth, linearRewards(phi, A, wTrue), spec);
        REQUIRE(trueSolution.converged);
        // Episodes of 20 steps from uniform starts, acting by the true soft policy.
        counts = StateActionMatrix::Zero(static_cast<Index>(S), static_cast<Index>(A));
        std::uniform_int_distribution<std::size_t> start(0, S - 1);
        std::uniform_real_distribution<double> u(0.0, 1.0);
        std::size_t s = start(rng);
        for (std::size_t i = 0; i < transitions; ++i) {
            if (i % 20 == 0) {
                s = start(rng);
            }
            double x = u(rng);
            std::size_t a = 0;
            while (a + 1 < A &&
                   x >= trueSolution.policy(static_cast<Index>(s), static_cast<Index>(a))) {
                x -= trueSolution.policy(static_cast<Index>(s), static_cast<Index>(a));
                ++a;
            }
            double y = u(rng);
            std::size_t s1 = s;
            for (const LaplaceModel::Successor& succ : truth.successors(s, a)) {
                s1 = succ.s1;
                if (y < succ.prob) {
                    break;
                }
                y -= succ.prob;
            }
            counts(static_cast<Index>(s), static_cast<Index>(a)) += 1.0;
            seen.push_back({s, a, s1, 1.0});
            s = s1;
        }
    }

    /** Mean over states of the total-variation distance between two policies. */
    static double meanTv(const StateActionMatrix& p, const StateActionMatrix& q) {
        return 0.5 * (p - q).cwiseAbs().rowwise().sum().mean();
    }
    /** Mean over uniform starts of the true reward's expected discounted return. */
    double value(const StateActionMatrix& pi) const {
        return dodge::learning::evaluatePolicy(
                   truth, linearRewards(phi, A, wTrue), spec.discount, pi)
            .mean();
    }
};

} // namespace

TEST_CASE("solveSoft is the fixed point of the dense soft backup, and tau -> 0 is greedy") {
    for (unsigned seed : {1u, 2u, 3u}) {
        Small m(seed);
        const Rewards R = linearRewards(m.phi, m.A, m.w);
        const SoftSolution sol = solveSoft(m.model, R, m.spec, Eigen::VectorXd(), {1e-12, 100000});
        REQUIRE(sol.converged);
        const std::vector<Eigen::MatrixXd> T = t::denseTransitions(m.S, m.A, m.rm.counts, 0.3);
        CHECK((denseSoftBackup(T, R, m.spec, sol.values) - sol.values).cwiseAbs().maxCoeff() <
              1e-9);
        for (Index s = 0; s < static_cast<Index>(m.S); ++s) {
            CHECK(sol.policy.row(s).sum() == doctest::Approx(1.0).epsilon(1e-12));
            for (Index a = 0; a < static_cast<Index>(m.A); ++a) {
                if (m.spec.allowed(s, a) == 0 && m.spec.decide[static_cast<std::size_t>(s)]) {
                    CHECK(sol.policy(s, a) == 0.0);
                }
            }
        }
    }
    // A tiny temperature, no prior, one discount: the paper's greedy value iteration.
    const t::RandomModel rm = t::randomModel(9, 4, 11);
    const LaplaceModel model(9, 4, rm.counts, 0.5);
    const SoftSolution soft = solveSoft(
        model, rm.R, uniformSoftSpec(9, 4, 0.9, 1e-4), Eigen::VectorXd(), {1e-12, 100000});
    const t::DenseResult greedy =
        t::denseValueIteration(t::denseTransitions(9, 4, rm.counts, 0.5), rm.R, 0.9, 1e-12, 100000);
    // tau log(number of ties) <= 1e-4 log 4 per step, summed over the discounted future.
    CHECK((soft.values - greedy.V).cwiseAbs().maxCoeff() < 1e-4 * std::log(4.0) / (1 - 0.9) + 1e-9);
    CHECK((soft.values - greedy.V).minCoeff() >= -1e-9);
}

TEST_CASE("evaluateIrl's gradient matches central finite differences, a wrong one would not") {
    const SoftSettings tight{1e-13, 1000000};
    for (unsigned seed : {1u, 2u, 3u, 4u, 5u}) {
        CAPTURE(seed);
        Small m(seed);
        const IrlEvaluation ev =
            evaluateIrl(m.model, m.phi, m.spec, m.counts, m.prior, m.w, {}, tight);
        REQUIRE(ev.solution.converged);
        REQUIRE(ev.adjointConverged);
        // The same pieces with the successor features' future term dropped (x = c): what a
        // gradient that forgets the dynamics would give.
        Eigen::VectorXd naive = Eigen::VectorXd::Zero(m.K);
        for (Index s = 0; s < static_cast<Index>(m.S); ++s) {
            if (!m.spec.decide[static_cast<std::size_t>(s)]) {
                continue;
            }
            double ns = 0;
            for (Index a = 0; a < static_cast<Index>(m.A); ++a) {
                ns += m.spec.allowed(s, a) > 0 ? m.counts(s, a) : 0.0;
            }
            for (Index a = 0; a < static_cast<Index>(m.A); ++a) {
                if (m.spec.allowed(s, a) > 0) {
                    const double c =
                        (m.counts(s, a) - ns * ev.solution.policy(s, a)) / m.spec.tau[s];
                    naive += c * m.phi.row(s * static_cast<Index>(m.A) + a).transpose();
                }
            }
        }
        naive -= (m.w - m.prior.mean).cwiseQuotient(m.prior.sigma.cwiseAbs2());
        const double h = 1e-5;
        double worst = 0;
        double naiveWorst = 0;
        for (Index k = 0; k < m.K; ++k) {
            Eigen::VectorXd up = m.w;
            Eigen::VectorXd down = m.w;
            up[k] += h;
            down[k] -= h;
            const double fd = (objectiveAt(m, up, tight) - objectiveAt(m, down, tight)) / (2 * h);
            const double scale = std::max(1.0, std::abs(fd));
            worst = std::max(worst, std::abs(ev.gradient[k] - fd) / scale);
            naiveWorst = std::max(naiveWorst, std::abs(naive[k] - fd) / scale);
        }
        CHECK(worst < 1e-6);
        CHECK(naiveWorst > 1e-2);
    }
}

TEST_CASE("fitIrl: with no data the prior mean is returned, little data moves little") {
    Recovery r(3, 10000);
    const LaplaceModel learned(r.S, r.A, r.seen, 1.0 / static_cast<double>(r.S));
    Eigen::VectorXd w0 = Eigen::VectorXd::Zero(r.K);
    w0[0] = 0.5;
    const IrlPrior prior = gaussianPrior(w0, 0.5);
    const StateActionMatrix none = StateActionMatrix::Zero(r.counts.rows(), r.counts.cols());
    const IrlResult empty = fitIrl(learned, r.phi, r.spec, none, prior);
    CHECK(empty.weights == w0);
    CHECK(empty.evaluations == 1);

    // The first 5 and 50 of the sampled transitions against all 10 000, under the same prior:
    // the more data, the further from the prior mean.
    const auto firstOf = [&](std::size_t n) {
        StateActionMatrix c = none;
        for (std::size_t i = 0; i < n; ++i) {
            c(static_cast<Index>(r.seen[i].s), static_cast<Index>(r.seen[i].a)) += 1.0;
        }
        return c;
    };
    const IrlResult five = fitIrl(learned, r.phi, r.spec, firstOf(5), prior);
    const IrlResult fifty = fitIrl(learned, r.phi, r.spec, firstOf(50), prior);
    const IrlResult much = fitIrl(learned, r.phi, r.spec, r.counts, prior);
    const double d5 = (five.weights - w0).norm();
    const double d50 = (fifty.weights - w0).norm();
    const double dAll = (much.weights - w0).norm();
    MESSAGE("moved from the prior mean: ", d5, " (5), ", d50, " (50), ", dAll, " (10000)");
    CHECK(d5 > 0);
    CHECK(d5 < d50);
    CHECK(d50 < dAll);
    CHECK(d5 < 0.5 * dAll);
    // Much data pulls the weights towards the truth, away from the prior.
    CHECK((much.weights - r.wTrue).norm() < (w0 - r.wTrue).norm());
}

TEST_CASE("fitIrl keeps a weight below its upper bound when the data want it above") {
    // Feature 0 is "hit"; the demonstrator's true weight on it is +1.5 (it seems to like being
    // hit). The bound -1 must hold, and bind: without it the fit goes above.
    Recovery r(5, 10000, 1.5);
    const LaplaceModel learned(r.S, r.A, r.seen, 1.0 / static_cast<double>(r.S));
    IrlPrior prior = gaussianPrior(Eigen::VectorXd::Constant(r.K, -2.0), 10.0);
    const IrlResult free = fitIrl(learned, r.phi, r.spec, r.counts, prior);
    prior.upper = Eigen::VectorXd::Constant(r.K, std::numeric_limits<double>::infinity());
    prior.upper[0] = -1.0;
    const IrlResult bounded = fitIrl(learned, r.phi, r.spec, r.counts, prior);
    CHECK(free.weights[0] > -1.0);
    CHECK(bounded.weights[0] <= -1.0);
    CHECK(bounded.weights[0] == doctest::Approx(-1.0));
    CHECK(bounded.objective <= free.objective + 1e-9);
}

TEST_CASE("IRL recovers known weights' policy on 50-state MDPs from 10 000 transitions") {
    // Ten seeds, about 20 ms in all (RelWithDebInfo): fast enough for every run.
    for (unsigned seed = 1; seed <= 10; ++seed) {
        CAPTURE(seed);
        Recovery r(seed, 10000);
        const LaplaceModel learned(r.S, r.A, r.seen, 1.0 / static_cast<double>(r.S));
        const IrlResult fit = fitIrl(
            learned, r.phi, r.spec, r.counts, gaussianPrior(Eigen::VectorXd::Zero(r.K), 10.0));
        // The learned weights' soft policy on the true model, against the true policy.
        const SoftSolution got = solveSoft(r.truth, linearRewards(r.phi, r.A, fit.weights), r.spec);
        const StateActionMatrix uniform =
            StateActionMatrix::Constant(r.counts.rows(), r.counts.cols(), 0.25);
        const double tv = Recovery::meanTv(got.policy, r.trueSolution.policy);
        const double vTrue = r.value(r.trueSolution.policy);
        const double vGot = r.value(got.policy);
        const double vUniform = r.value(uniform);
        MESSAGE("seed ",
                seed,
                ": mean TV ",
                tv,
                ", value ",
                vGot,
                " of ",
                vTrue,
                " (uniform ",
                vUniform,
                "), ",
                fit.iterations,
                " iterations, ",
                fit.evaluations,
                " evaluations, projected gradient ",
                fit.projectedGradient,
                " ",
                fit.stopReason);
        CHECK(fit.converged);
        REQUIRE(vTrue > 0);
        CHECK(tv <= 0.05);
        CHECK(vGot >= 0.95 * vTrue);
        // Stricter: 95% of the true policy's gain over acting uniformly at random.
        CHECK(vGot - vUniform >= 0.95 * (vTrue - vUniform));
    }
}

TEST_CASE("feature sums stored at record time give back the reward sums and decay with them") {
    // Features (reward, 1, a made-up second feature): w = (1, 0, 0) is the stored reward.
    Experience exp(6, 3);
    CHECK(exp.featureCount() == 0);
    exp.setFeatureCount(3);
    OptionStats opts(6, 3, 4);
    opts.setFeatureCount(3);
    std::mt19937 rng(17);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int i = 0; i < 400; ++i) {
        const auto s = static_cast<std::size_t>(i / 3 % 6);
        const auto a = static_cast<std::size_t>(i % 3);
        const double r = u(rng);
        const double w = 0.5 + (u(rng) + 1.0);
        const std::array<double, 3> phi{r, 1.0, r * r};
        exp.record(s, a, (s + 1) % 6, r, w);
        exp.recordFeatures(s, a, phi, w);
        const std::size_t ticks = 1 + static_cast<std::size_t>(i % 4);
        std::vector<double> rewards(ticks);
        std::vector<double> feats;
        for (std::size_t t = 0; t < ticks; ++t) {
            rewards[t] = u(rng);
            feats.insert(feats.end(), {rewards[t], 1.0, 0.0});
        }
        opts.add(s, a, rewards, w);
        opts.addFeatures(s, a, feats, w);
        if (i % 50 == 49) {
            exp.decay(1e-30); // the fifth call renormalises (scale below 1e-150)
            opts.decay(1e-30);
        }
    }
    const Rewards stored = meanRewards(exp);
    const Eigen::Vector3d pick(1.0, 0.0, 0.0);
    const Rewards fromFeatures = linearRewards(meanFeatures(exp), 3, pick);
    CHECK((stored - fromFeatures).cwiseAbs().maxCoeff() < 1e-12);
    const FeatureMatrix opt = optionFeatures(opts, 0.9);
    double worst = 0;
    for (std::size_t s = 0; s < 6; ++s) {
        for (std::size_t a = 0; a < 3; ++a) {
            const auto r = static_cast<Index>(s * 3 + a);
            worst = std::max(worst, std::abs(opt(r, 0) - opts.discountedReward(s, a, 0.9)));
            // Feature 1 is 1 per tick: its discounted sum is E[(1 - gamma^k) / (1 - gamma)].
            REQUIRE(opts.count(s, a) > 0);
            const double ticks = (1.0 - opts.discount(s, a, 0.9, 0.0)) / (1.0 - 0.9);
            worst = std::max(worst, std::abs(opt(r, 1) - ticks));
            CHECK(exp.featureSum(s, a, 1) == doctest::Approx(exp.visits(s, a)).epsilon(1e-12));
        }
    }
    CHECK(worst < 1e-12);
    CHECK(exp.featureSum(0, 0, 1) > 0);
    exp.clear();
    opts.clear();
    CHECK(exp.featureSum(0, 0, 1) == 0.0);
    CHECK(opts.featureAt(0, 0, 0, 1) == 0.0);
}
