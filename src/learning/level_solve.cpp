// Solving one level from its experience: the paper's, the fast and the acting solver, the
// learned reward's fit, and what they are built from (game-free).
#include "dodge/learning/level_solve.hpp"

#include "dodge/learning/laplace_model.hpp"
#include "dodge/learning/policy_solver.hpp"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <optional>

namespace dodge::learning {

namespace {

/** Pseudo-count of each back-off level: a state's own counts outweigh it after a few visits. */
constexpr double kBackoff = 2.0;

/**
 * Smoothed frequencies of `counts` per state, backing off to the state's situation, then to
 * all states, then to uniform: (n(s,a) + k b(a|c)) / (n(s) + k), b(a|c) = (n_c(a) + k g(a)) /
 * (n_c + k), g(a) = (n(a) + 1) / (n + A). Never zero.
 */
StateActionMatrix backedOff(const StateActionMatrix& counts, const LevelShape& shape) {
    const Eigen::Index S = counts.rows();
    const Eigen::Index A = counts.cols();
    Eigen::MatrixXd bySituation = Eigen::MatrixXd::Zero(shape.situations, A);
    for (Eigen::Index s = 0; s < S; ++s) {
        bySituation.row(shape.situation[static_cast<std::size_t>(s)]) += counts.row(s);
    }
    const Eigen::RowVectorXd overall = bySituation.colwise().sum();
    const Eigen::RowVectorXd g = (overall.array() + 1.0) / (overall.sum() + static_cast<double>(A));
    Eigen::MatrixXd b(shape.situations, A);
    for (int c = 0; c < shape.situations; ++c) {
        b.row(c) = (bySituation.row(c) + kBackoff * g) / (bySituation.row(c).sum() + kBackoff);
    }
    StateActionMatrix out(S, A);
    for (Eigen::Index s = 0; s < S; ++s) {
        const auto c = shape.situation[static_cast<std::size_t>(s)];
        out.row(s) = (counts.row(s) + kBackoff * b.row(c)) / (counts.row(s).sum() + kBackoff);
    }
    return out;
}

} // namespace

ActingSpec actingSpec(const Experience& experience,
                      const StateActionMatrix& humanActions,
                      const LevelSolveSettings& config,
                      const LevelShape& shape,
                      const OptionStats* options) {
    const auto S = static_cast<Eigen::Index>(shape.states);
    const auto A = static_cast<Eigen::Index>(shape.actions);
    StateActionMatrix own(S, A);
    for (Eigen::Index s = 0; s < S; ++s) {
        for (Eigen::Index a = 0; a < A; ++a) {
            own(s, a) = std::max(
                0.0,
                experience.visits(static_cast<std::size_t>(s), static_cast<std::size_t>(a)) -
                    humanActions(s, a));
        }
    }
    const StateActionMatrix player = backedOff(humanActions, shape);
    const StateActionMatrix fsm = backedOff(own, shape);
    const double beta = config.soft ? config.imitationWeight : 0.0;
    ActingSpec spec;
    spec.allowed = StateActionMatrix::Zero(S, A);
    spec.prior = StateActionMatrix::Zero(S, A);
    spec.follow = StateActionMatrix::Zero(S, A);
    spec.decide.assign(static_cast<std::size_t>(S), 0);
    // The budget is per tick of play: a one-tick level spends it per decision, the option
    // level per option, i.e. times the options' mean duration (ticks).
    double ticksPerDecision = 1.0;
    if (options != nullptr) {
        double n = 0;
        double k = 0;
        for (std::size_t st = 0; st < options->stateCount(); ++st) {
            for (std::size_t o = 0; o < options->optionCount(); ++o) {
                for (std::size_t d = 1; d <= options->maxTicks(); ++d) {
                    const double e = options->executions(st, o, d);
                    n += e;
                    k += e * static_cast<double>(d);
                }
            }
        }
        ticksPerDecision = n > 0 ? k / n : 0.5 * static_cast<double>(options->maxTicks());
    }
    spec.valueLoss = config.soft ? config.valueLoss * ticksPerDecision : 0.0;
    for (Eigen::Index s = 0; s < S; ++s) {
        const auto su = static_cast<std::size_t>(s);
        const std::uint8_t* feasible = shape.feasible.data() + su * static_cast<std::size_t>(A);
        double visits = 0;
        for (Eigen::Index a = 0; a < A; ++a) {
            visits += experience.visits(su, static_cast<std::size_t>(a));
        }
        bool decide = shape.role[su] == LevelShape::Decide &&
                      (!config.fallback || visits >= config.confidence);
        if (decide) {
            for (Eigen::Index a = 0; a < A; ++a) {
                const bool tried = experience.visits(su, static_cast<std::size_t>(a)) > 0;
                if (feasible[a] && (!config.fallback || tried)) {
                    spec.allowed(s, a) = 1.0;
                    spec.prior(s, a) = beta == 0.0 ? 1.0 : std::pow(player(s, a), beta);
                }
            }
            decide = spec.allowed.row(s).sum() > 0;
        }
        spec.decide[su] = decide ? 1 : 0;
        if (decide) {
            continue;
        }
        // Follow: what moves the NPC here (its own observed moves), over the feasible actions.
        double z = 0;
        for (Eigen::Index a = 0; a < A; ++a) {
            spec.follow(s, a) = feasible[a] ? fsm(s, a) : 0.0;
            z += spec.follow(s, a);
        }
        if (z > 0) {
            spec.follow.row(s) /= z;
        }
    }
    return spec;
}

StateActionMatrix levelDiscounts(const Experience& experience,
                                 const OptionStats* options,
                                 double gamma,
                                 double alpha) {
    const auto S = experience.stateCount();
    const auto A = experience.actionCount();
    StateActionMatrix g(static_cast<Eigen::Index>(S), static_cast<Eigen::Index>(A));
    if (options == nullptr) {
        g.setConstant(gamma);
        return g;
    }
    // E[gamma^k] with the Laplace prior's mass given the option's mean duration seen anywhere:
    // otherwise an untried option would be discounted by gamma^1 against gamma^k of tried ones.
    const double aS = alpha * static_cast<double>(S);
    const double unseen = std::pow(gamma, 0.5 * static_cast<double>(options->maxTicks()));
    for (std::size_t o = 0; o < A; ++o) {
        const double prior = options->meanDiscount(o, gamma, unseen);
        for (std::size_t s = 0; s < S; ++s) {
            const double n = options->count(s, o);
            const double sum = n > 0 ? n * options->discount(s, o, gamma, 0.0) : 0.0;
            const double den = n + aS;
            g(static_cast<Eigen::Index>(s), static_cast<Eigen::Index>(o)) =
                den > 0 ? (sum + aS * prior) / den : prior;
        }
    }
    return g;
}

Experience withSymmetryPrior(const Experience& e, const LevelShape& shape, double weight) {
    // Each (s, a) gets up to `weight` pseudo-observations: what followed the same situation
    // turned a quarter, a half and three quarters (the images' successors turned back), in
    // proportion to how often each image was seen. A pair seen often keeps its own counts; one
    // never seen borrows the turned experience. Turns keep handedness: a side preference
    // relative to the ball's flight survives, a compass one is only a prior.
    Experience out = e;
    if (weight <= 0 || shape.turned.empty()) {
        return out;
    }
    const std::size_t S = e.stateCount();
    const std::size_t A = e.actionCount();
    const auto image = [&](std::size_t s, int g) {
        return static_cast<std::size_t>(shape.turned[s * 3 + static_cast<std::size_t>(g - 1)]);
    };
    for (std::size_t s = 0; s < S; ++s) {
        for (std::size_t a = 0; a < A; ++a) {
            double pooled = 0;
            for (int g = 1; g <= 3; ++g) {
                pooled += e.visits(image(s, g), (a + static_cast<std::size_t>(g)) % A);
            }
            if (pooled <= 0) {
                continue;
            }
            const double c = std::min(1.0, weight / pooled);
            for (int g = 1; g <= 3; ++g) {
                const std::size_t sg = image(s, g);
                const std::size_t ag = (a + static_cast<std::size_t>(g)) % A;
                if (e.visits(sg, ag) <= 0) {
                    continue;
                }
                for (const Experience::Successor& x : e.successors(sg, ag)) {
                    out.addCount(s, a, image(x.s1, 4 - g), c * x.count);
                }
                out.addRewardSum(s, a, c * e.rewardSum(sg, ag));
            }
        }
    }
    return out;
}

SolvedPolicy solveExperience(const Experience& experience,
                             const StateActionMatrix& humanActions,
                             const LevelSolveSettings& config,
                             bool fast,
                             const Eigen::VectorXd* warm,
                             std::int64_t tick,
                             const LaplaceModel* prebuilt,
                             const LevelShape* shape,
                             const OptionStats* options,
                             const LearnedReward* previousReward,
                             int rewardIterations) {
    // The ego level's rotation prior (withSymmetryPrior) replaces the counts it is solved from;
    // a model prebuilt from the raw counts does not fit them.
    std::optional<Experience> pooled;
    if (config.symmetryPrior > 0 && shape != nullptr && !shape->turned.empty()) {
        pooled.emplace(withSymmetryPrior(experience, *shape, config.symmetryPrior));
        prebuilt = nullptr;
    }
    const Experience& ex = pooled ? *pooled : experience;
    const auto S = static_cast<int>(ex.stateCount());
    const double alpha = alphaOr(config.alpha, ex.stateCount());
    const auto t0 = std::chrono::steady_clock::now();
    assert(prebuilt == nullptr ||
           (prebuilt->alpha() == alpha && prebuilt->stateCount() == ex.stateCount()));
    std::optional<LaplaceModel> built;
    if (prebuilt == nullptr) {
        built.emplace(ex, alpha);
    }
    const LaplaceModel& model = prebuilt != nullptr ? *prebuilt : *built;
    const double lambda = config.rewardImitation;
    Rewards R = buildRewards(ex, lambda, lambda != 0.0 ? humanActions : StateActionMatrix());
    SolvedPolicy p;
    if (config.acting && shape != nullptr) {
        // Back up what is acted on: the acting set, the fallback's moves, the soft policy,
        // the options' folded discounts (solveActing, max-norm stopping).
        Rewards RA(R.rows(), R.cols());
        const StateActionMatrix g = levelDiscounts(ex, options, config.gamma, alpha);
        if (options != nullptr && config.rewardLearned &&
            options->featureCount() == static_cast<std::size_t>(config.handSet.size())) {
            const FeatureMatrix phi = optionFeatures(*options, config.gamma);
            p.reward = fitLevelReward(
                model, humanActions, config, *shape, phi, g, previousReward, rewardIterations);
            RA = linearRewards(phi, static_cast<std::size_t>(R.cols()), p.reward->weights);
        } else if (options != nullptr) {
            for (Eigen::Index s = 0; s < R.rows(); ++s) {
                for (Eigen::Index a = 0; a < R.cols(); ++a) {
                    RA(s, a) = options->discountedReward(
                        static_cast<std::size_t>(s), static_cast<std::size_t>(a), config.gamma);
                }
            }
        } else {
            RA = meanRewards(ex);
        }
        if (lambda != 0.0) {
            RA += lambda * imitationLogPolicy(humanActions);
        }
        p.spec = actingSpec(ex, humanActions, config, *shape, options);
        ActingSettings settings;
        settings.epsilon = config.epsilon;
        ActingSolution sol =
            solveActing(model,
                        RA,
                        g,
                        p.spec,
                        warm != nullptr && warm->size() == S ? *warm : Eigen::VectorXd(),
                        settings);
        p.values = std::move(sol.values);
        p.q = std::move(sol.q);
        p.policy = std::move(sol.policy);
        p.sweeps = sol.sweeps;
        p.stopRule = StopRule::MaxNorm;
        p.residual = sol.residual;
        p.bound = stopBound(p.stopRule, config.epsilon, config.gamma);
        p.converged = sol.converged;
    } else if (fast) {
        PolicySolverSettings settings;
        settings.gamma = config.gamma;
        settings.epsilon = config.epsilon;
        PolicySolution sol = solvePolicy(
            model, R, warm != nullptr && warm->size() == S ? *warm : Eigen::VectorXd(), settings);
        p.q = std::move(sol.q); // bellmanQ(model, R, gamma, sol.values), computed once
        p.values = std::move(sol.values);
        p.policy = std::move(sol.policy);
        p.sweeps = sol.sweeps;
        p.stopRule = StopRule::Span;
        p.residual = sol.span;
        p.bound = stopBound(p.stopRule, config.epsilon, config.gamma);
        p.converged = sol.converged;
    } else {
        ValueIterationSettings settings;
        settings.gamma = config.gamma;
        settings.epsilon = config.epsilon;
        ValueIteration vi(built ? std::move(*built) : model, std::move(R), settings);
        vi.solve();
        p.values = vi.values();
        p.q = vi.q();
        p.policy = vi.policy();
        p.sweeps = vi.sweeps();
        p.stopRule = StopRule::MaxNorm;
        p.residual = vi.residual();
        p.bound = vi.bound();
        p.converged = vi.converged();
    }
    const auto A = static_cast<int>(ex.actionCount());
    p.visits = StateActionMatrix::Zero(S, A);
    for (int st = 0; st < S; ++st) {
        for (int a = 0; a < A; ++a) {
            p.visits(st, a) = ex.visits(static_cast<std::size_t>(st), static_cast<std::size_t>(a));
        }
    }
    p.solveMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    p.observationsAtSolve = ex.recordCount();
    p.tickAtSolve = tick;
    return p;
}

LearnedReward fitLevelReward(const LaplaceModel& model,
                             const StateActionMatrix& humanActions,
                             const LevelSolveSettings& config,
                             const LevelShape& shape,
                             const FeatureMatrix& phi,
                             const StateActionMatrix& discounts,
                             const LearnedReward* previous,
                             int maxIterations) {
    const auto S = static_cast<Eigen::Index>(shape.states);
    const auto A = static_cast<Eigen::Index>(shape.actions);
    SoftSpec spec;
    spec.discount = discounts;
    spec.allowed = StateActionMatrix::Zero(S, A);
    for (Eigen::Index s = 0; s < S; ++s) {
        for (Eigen::Index a = 0; a < A; ++a) {
            spec.allowed(s, a) = shape.feasible[static_cast<std::size_t>(s * A + a)];
        }
    }
    spec.tau = Eigen::VectorXd::Constant(S, config.rewardTemperature);
    LearnedReward out;
    out.handSet = config.handSet;
    IrlPrior prior = gaussianPrior(out.handSet, config.rewardPrior);
    prior.upper = config.rewardUpper; // no lower bounds; empty: no upper bounds either
    IrlSettings settings;
    const bool warm = previous != nullptr && previous->weights.size() == out.handSet.size() &&
                      previous->handSet == out.handSet;
    // A cold fit runs to convergence (about 30 evaluations at 5 x 5 zones, docs/IRL.md); an
    // update continues from the last fit with a budget, an anytime refinement.
    settings.maxIterations = maxIterations >= 0 ? maxIterations
                             : warm             ? kWarmIrlIterations
                                                : kColdIrlIterations;
    const IrlResult fit = fitIrl(model,
                                 phi,
                                 spec,
                                 humanActions,
                                 prior,
                                 settings,
                                 warm ? previous->weights : Eigen::VectorXd(),
                                 warm ? previous->warm : IrlWarmStart{});
    out.weights = fit.weights;
    out.logLikelihood = fit.logLikelihood;
    out.iterations = fit.iterations;
    out.evaluations = fit.evaluations;
    out.converged = fit.converged;
    out.warm = fit.warm;
    for (Eigen::Index s = 0; s < S; ++s) {
        for (Eigen::Index a = 0; a < A; ++a) {
            if (spec.allowed(s, a) > 0) {
                out.observations += humanActions(s, a);
            }
        }
    }
    return out;
}

} // namespace dodge::learning
