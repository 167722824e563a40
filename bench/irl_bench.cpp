/** @file IRL at the game's sizes (issue 16): one log-posterior evaluation, a cold fit, and the
 *  warm update a background solver would run, on the ego design's two learned levels (the
 *  option zone level, 5 x 5 zones, 1250 states x 5 options; the egocentric level, 800 x 4). */
#include "bench_support.hpp"
#include "dodge/agent/ego_encoder.hpp"
#include "dodge/agent/paper_encoder.hpp"
#include "dodge/agent/simulation.hpp"
#include "dodge/learning/irl.hpp"

#include <benchmark/benchmark.h>
#include <chrono>
#include <map>
#include <memory>
#include <string>

namespace dodge::bench {

namespace {

using learning::FeatureMatrix;
using learning::StateActionMatrix;
using Index = Eigen::Index;

/**
 * One level frozen after training: its Laplace model, the soft spec built from its shape
 * (feasible actions, who decides) and option discounts, prototype features read off the
 * encoder's state (docs/IRL.md; the game would record measured feature sums instead), the
 * player's role-swapped action counts, and hand-set weights with the hit bound.
 */
struct IrlCase {
    std::string name;
    std::unique_ptr<learning::LaplaceModel> model;
    learning::SoftSpec spec;
    FeatureMatrix phi;
    StateActionMatrix counts;
    learning::IrlPrior prior;
};

constexpr double kGamma = 0.95;
constexpr double kTau = 1.0;

/** Zone level: distance bands 0..4+ zones to the opponent, threatened, hold, moves blocked. */
void zoneFeatures(const agent::PaperEncoder& enc, const agent::LevelShape& sh, IrlCase& c) {
    const auto S = static_cast<std::size_t>(sh.states);
    const auto A = static_cast<std::size_t>(sh.actions);
    c.phi = FeatureMatrix::Zero(static_cast<Index>(S * A), 8);
    for (std::size_t s = 0; s < S; ++s) {
        const agent::PaperEncoder::Features f = enc.decode(static_cast<int>(s));
        const int d = std::min(enc.zones().zoneDistance(f.selfZone, f.opponentZone), 4);
        int blocked = 0;
        for (std::size_t a = 0; a < agent::kActions; ++a) {
            blocked +=
                enc.zones().neighbour(f.selfZone, core::dirFromIndex(static_cast<int>(a))) < 0;
        }
        for (std::size_t a = 0; a < A; ++a) {
            const auto r = static_cast<Index>(s * A + a);
            c.phi(r, d) = 1.0;
            c.phi(r, 5) = f.threat ? 1.0 : 0.0;
            c.phi(r, 6) = a == agent::kHold ? 1.0 : 0.0;
            c.phi(r, 7) = blocked / 4.0;
        }
    }
    Eigen::VectorXd w0(8);
    w0 << -1.0, -0.5, 0.5, 0.25, 0.0, -1.0, 0.0, 0.0;
    c.prior = learning::gaussianPrior(w0, 1.0);
}

/** Ego level: hit, on the ball's line, next to it, ball one tick away, moves blocked, and the
 *  move along the ball's flight (it keeps self on the line). */
void egoFeatures(const agent::EgoEncoder& enc, const agent::LevelShape& sh, IrlCase& c) {
    const auto S = static_cast<std::size_t>(sh.states);
    const auto A = static_cast<std::size_t>(sh.actions);
    c.phi = FeatureMatrix::Zero(static_cast<Index>(S * A), 6);
    for (std::size_t s = 0; s < S; ++s) {
        const agent::EgoEncoder::Features f = enc.decode(static_cast<int>(s));
        const bool incoming = f.ball >= 2;
        for (std::size_t a = 0; a < A; ++a) {
            const auto r = static_cast<Index>(s * A + a);
            const core::Dir d = core::dirFromIndex(static_cast<int>(a));
            c.phi(r, 0) = f.ball == 1 ? 1.0 : 0.0;
            c.phi(r, 1) = incoming && f.offset == 0 ? 1.0 : 0.0;
            c.phi(r, 2) = incoming && f.offset != 0 ? 1.0 : 0.0;
            c.phi(r, 3) = incoming && f.eta == 1 ? 1.0 : 0.0;
            c.phi(r, 4) = __builtin_popcount(static_cast<unsigned>(f.walls)) / 4.0;
            c.phi(r, 5) =
                incoming && f.offset == 0 && (d == f.ballDir || d == core::opposite(f.ballDir))
                    ? 1.0
                    : 0.0;
        }
    }
    Eigen::VectorXd w0(6);
    w0 << -10.0, -1.0, -0.5, -0.5, 0.0, -1.0;
    c.prior = learning::gaussianPrior(w0, 2.0);
    c.prior.upper = Eigen::VectorXd::Constant(6, std::numeric_limits<double>::infinity());
    c.prior.upper[0] = -1.0; // never learn to want to be hit
}

/** Ticks of play between the previous fit and the warm update: 2 000 s at 10 ticks/s, far
 *  more than the "few seconds" between updates in the game, so an upper bound on the drift. */
constexpr std::int64_t kMoreTicks = 20'000;

/** The level right after training (`after` false), or kMoreTicks of play later. */
const IrlCase& irlCase(bool ego, bool after = false) {
    static std::map<std::pair<bool, bool>, IrlCase> cache;
    auto it = cache.find({ego, after});
    if (it != cache.end()) {
        return it->second;
    }
    Generated& g = generated({true, 5});
    if (after) {
        static bool played = false;
        irlCase(false, false);
        irlCase(true, false);
        if (!played) {
            agent::play(g.world, *g.player, *g.npc, g.npc.get(), kMoreTicks);
            played = true;
        }
    }
    agent::MdpLevel& level = ego ? *g.npc->egoLevel() : g.npc->zoneLevel();
    const agent::LevelShape& sh = level.shape();
    const learning::Experience& exp = level.experience();
    const auto S = static_cast<std::size_t>(sh.states);
    const auto A = static_cast<std::size_t>(sh.actions);
    IrlCase c;
    c.name = ego ? "ego" : "zone-options-G5";
    c.model = std::make_unique<learning::LaplaceModel>(exp, 1.0 / static_cast<double>(S));
    c.spec.discount.resize(static_cast<Index>(S), static_cast<Index>(A));
    c.spec.allowed.resize(static_cast<Index>(S), static_cast<Index>(A));
    c.spec.follow = StateActionMatrix::Zero(static_cast<Index>(S), static_cast<Index>(A));
    c.spec.decide.assign(S, 1);
    c.spec.tau = Eigen::VectorXd::Constant(1, kTau);
    const learning::OptionStats& opts = level.optionStats();
    const bool options = opts.stateCount() == S;
    for (std::size_t s = 0; s < S; ++s) {
        const auto i = static_cast<Index>(s);
        double feasible = 0;
        for (std::size_t a = 0; a < A; ++a) {
            const auto j = static_cast<Index>(a);
            c.spec.allowed(i, j) = sh.feasible[s * A + a];
            c.spec.discount(i, j) =
                options ? opts.discount(s, a, kGamma, std::pow(kGamma, 4.0)) : kGamma;
            feasible += sh.feasible[s * A + a];
        }
        if (sh.role[s] == agent::LevelShape::Follow) {
            // The NPC's own moves back this state up in the game; uniform here.
            c.spec.decide[s] = 0;
            c.spec.follow.row(i) = c.spec.allowed.row(i) / std::max(feasible, 1.0);
        }
    }
    c.counts = level.humanCounts().values();
    if (ego) {
        egoFeatures(dynamic_cast<const agent::EgoEncoder&>(level.encoder()), sh, c);
    } else {
        zoneFeatures(dynamic_cast<const agent::PaperEncoder&>(level.encoder()), sh, c);
    }
    return cache.emplace(std::make_pair(ego, after), std::move(c)).first->second;
}

void caseCounters(benchmark::State& state, const IrlCase& c) {
    state.counters["S"] = static_cast<double>(c.model->stateCount());
    state.counters["A"] = static_cast<double>(c.model->actionCount());
    state.counters["nnz"] = static_cast<double>(c.model->nonZeros());
    state.counters["K"] = static_cast<double>(c.phi.cols());
    state.counters["obs"] = c.counts.sum();
}

/** One log-posterior and gradient at the hand-set weights from V = 0. */
void irlEvaluate(benchmark::State& state, bool ego) {
    const IrlCase& c = irlCase(ego);
    learning::IrlEvaluation ev;
    for (auto _ : state) {
        ev = learning::evaluateIrl(*c.model, c.phi, c.spec, c.counts, c.prior, c.prior.mean);
        benchmark::DoNotOptimize(ev.gradient.data());
    }
    caseCounters(state, c);
    state.counters["sweeps"] = static_cast<double>(ev.solution.sweeps);
    state.counters["adjoint_sweeps"] = static_cast<double>(ev.adjointSweeps);
}

/** A fit from the hand-set weights and V = 0 to convergence. */
void irlFitCold(benchmark::State& state, bool ego) {
    const IrlCase& c = irlCase(ego);
    learning::IrlResult fit;
    for (auto _ : state) {
        fit = learning::fitIrl(*c.model, c.phi, c.spec, c.counts, c.prior);
        benchmark::DoNotOptimize(fit.weights.data());
    }
    caseCounters(state, c);
    state.counters["iterations"] = fit.iterations;
    state.counters["evaluations"] = fit.evaluations;
    state.counters["converged"] = fit.converged ? 1.0 : 0.0;
}

/** What the background solver repeats: the previous fit (on the level right after training),
 *  then kMoreTicks of play, then a refit on the new model and counts from the previous
 *  weights and values. */
const learning::IrlResult& previous(bool ego) {
    static std::map<bool, learning::IrlResult> cache;
    auto it = cache.find(ego);
    if (it == cache.end()) {
        const IrlCase& c = irlCase(ego);
        it = cache.emplace(ego, learning::fitIrl(*c.model, c.phi, c.spec, c.counts, c.prior)).first;
    }
    return it->second;
}

/** The refit; `budget` > 0 caps its L-BFGS iterations (an anytime update: the next one goes
 *  on from where this one stopped). */
learning::IrlResult update(bool ego, int budget) {
    const IrlCase& c = irlCase(ego, true);
    const learning::IrlResult& p = previous(ego);
    learning::IrlSettings settings;
    settings.maxIterations = budget;
    return learning::fitIrl(
        *c.model, c.phi, c.spec, c.counts, c.prior, settings, p.weights, p.warm);
}

void irlUpdateWarm(benchmark::State& state, bool ego, int budget) {
    previous(ego);
    const IrlCase& c = irlCase(ego, true);
    learning::IrlResult fit;
    for (auto _ : state) {
        fit = update(ego, budget);
        benchmark::DoNotOptimize(fit.weights.data());
    }
    caseCounters(state, c);
    state.counters["iterations"] = fit.iterations;
    state.counters["evaluations"] = fit.evaluations;
    state.counters["converged"] = fit.converged ? 1.0 : 0.0;
    state.counters["moved"] = (fit.weights - previous(ego).weights).cwiseAbs().maxCoeff();
    state.counters["sweeps"] = static_cast<double>(fit.solution.sweeps);
}

/** The target: one update of both levels (zone options at G = 5, then ego). */
void irlUpdateBoth(benchmark::State& state, int budget) {
    previous(false);
    previous(true);
    irlCase(false, true);
    irlCase(true, true);
    for (auto _ : state) {
        const learning::IrlResult zone = update(false, budget);
        const learning::IrlResult ego = update(true, budget);
        benchmark::DoNotOptimize(zone.weights.data());
        benchmark::DoNotOptimize(ego.weights.data());
    }
}

} // namespace

void registerIrlBenchmarks() {
    for (const bool ego : {false, true}) {
        const std::string n = ego ? "ego" : "zone-options-G5";
        benchmark::RegisterBenchmark(("irl/evaluate/" + n).c_str(), irlEvaluate, ego)
            ->Unit(benchmark::kMillisecond);
        benchmark::RegisterBenchmark(("irl/fit_cold/" + n).c_str(), irlFitCold, ego)
            ->Unit(benchmark::kMillisecond);
        for (const int budget : {0, 3}) {
            const std::string b = budget ? "budget3/" : "";
            benchmark::RegisterBenchmark(
                ("irl/update_warm/" + b + n).c_str(), irlUpdateWarm, ego, budget)
                ->Unit(benchmark::kMillisecond);
        }
    }
    benchmark::RegisterBenchmark("irl/update_warm/zone-options-G5+ego", irlUpdateBoth, 0)
        ->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("irl/update_warm/budget3/zone-options-G5+ego", irlUpdateBoth, 3)
        ->Unit(benchmark::kMillisecond);
}

} // namespace dodge::bench
