/** @file Solves: the paper's full Jacobi solve, the play-time policy solver, warm re-solves,
 *  the dense reference beside them, model construction and memory. */
#include "bench_support.hpp"
#include "dodge/learning/policy_solver.hpp"
#include "dodge/learning/value_iteration.hpp"
#include "learning/csr_kernel.hpp"
#include "learning/jacobi_engine.hpp"

#include <algorithm>
#include <benchmark/benchmark.h>
#include <chrono>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace dodge::bench {

namespace {

using Clock = std::chrono::steady_clock;

double minOf(const std::vector<double>& v) {
    return *std::min_element(v.begin(), v.end());
}

std::string alphaName(bool one) {
    return one ? "alpha=1" : "alpha=1/S";
}

/** Every key the solves run on: the paper's state at each G, then the default ego state. */
std::vector<ModelKey> solveKeys() {
    return {{false, 5}, {false, 6}, {false, 7}, {false, 10}, {false, 12}, {true, 5}};
}

void modelCounters(benchmark::State& state, const learning::LaplaceModel& m) {
    state.counters["S"] = static_cast<double>(m.stateCount());
    state.counters["nnz"] = static_cast<double>(m.nonZeros());
}

/** The paper's solve: ValueIteration from V = 0 to the max-norm stop (the engine inside). */
void fullSolve(benchmark::State& state, ModelKey key, bool alphaOne) {
    const Generated& g = generated(key);
    learning::ValueIteration vi(g.model(alphaOne), g.rewards());
    for (auto _ : state) {
        vi.reset();
        vi.solve();
        benchmark::DoNotOptimize(vi.values().data());
    }
    modelCounters(state, vi.model());
    state.counters["sweeps"] = static_cast<double>(vi.sweeps());
    // How the engine split them: full sweeps, restricted ones (the policy's rows only).
    learning::detail::JacobiEngine engine(vi.model(), vi.rewards(), vi.settings().gamma);
    Eigen::VectorXd v = Eigen::VectorXd::Zero(vi.values().size());
    Eigen::VectorXd next(v.size());
    for (std::size_t t = 0; t < vi.sweeps(); ++t) {
        engine.sweep(v.data(), next.data());
        v.swap(next);
    }
    state.counters["full_sweeps"] = static_cast<double>(engine.fullSweeps());
    state.counters["identical"] = v == vi.values() ? 1 : 0;
}

/** The same sweeps one step() at a time: every row every sweep (no skipped actions). */
void plainSolve(benchmark::State& state, ModelKey key, bool alphaOne, learning::detail::Simd simd) {
    const Generated& g = generated(key);
    learning::ValueIteration vi(g.model(alphaOne), g.rewards());
    const learning::detail::Simd before = learning::detail::simd();
    learning::detail::setSimd(simd);
    for (auto _ : state) {
        vi.reset();
        while (!vi.converged()) {
            vi.step();
        }
        benchmark::DoNotOptimize(vi.values().data());
    }
    learning::detail::setSimd(before);
    modelCounters(state, vi.model());
    state.counters["sweeps"] = static_cast<double>(vi.sweeps());
}

/** The play-time solver from V = 0 (span rule, Jacobi). */
void policySolve(benchmark::State& state, ModelKey key, bool alphaOne) {
    const Generated& g = generated(key);
    const learning::LaplaceModel model = g.model(alphaOne);
    const learning::Rewards R = g.rewards();
    learning::PolicySolution sol;
    for (auto _ : state) {
        sol = learning::solvePolicy(model, R);
        benchmark::DoNotOptimize(sol.values.data());
    }
    modelCounters(state, model);
    state.counters["sweeps"] = static_cast<double>(sol.sweeps);
}

/**
 * A re-solve as the background worker does it, after k = 100 new observations: the previous
 * solve's V as the warm start. `endToEnd` times agent::solveExperience (model build, rewards,
 * span-rule solve, Q, visits); otherwise solvePolicy alone on the prebuilt model.
 */
struct Warm {
    std::unique_ptr<learning::Experience> experience;
    learning::StateActionMatrix humanActions;
    /** Rows (s * A + a) whose counts differ from the frozen experience's: what the background
     *  solver's journal marks dirty. */
    std::vector<std::uint32_t> changed;
};

const Warm& afterNewObservations(ModelKey key) {
    static std::map<std::pair<bool, int>, Warm> cache;
    Warm& w = cache[{key.ego, key.G}];
    if (!w.experience) {
        Generated& g = generated(key);
        g.observeMore(100);
        w.experience = std::make_unique<learning::Experience>(g.level().experience());
        w.humanActions = g.level().humanActions();
        for (std::size_t st = 0; st < w.experience->stateCount(); ++st) {
            for (std::size_t a = 0; a < w.experience->actionCount(); ++a) {
                if (w.experience->visits(st, a) != g.experience->visits(st, a)) {
                    w.changed.push_back(
                        static_cast<std::uint32_t>(st * w.experience->actionCount() + a));
                }
            }
        }
    }
    return w;
}

enum class WarmPath {
    Solve,   ///< solvePolicy alone, on the up-to-date model
    Worker,  ///< the background solver: update its model's changed rows, then solveExperience
    Rebuild, ///< the same with the model built from scratch from the counts
};

void warmSolve(benchmark::State& state, ModelKey key, bool alphaOne, WarmPath path) {
    const Generated& g = generated(key);
    agent::AgentConfig config = g.npc->config();
    config.alpha = g.alpha(alphaOne);
    const agent::SolvedPolicy before =
        agent::solveExperience(*g.experience, g.humanActions, config, true, nullptr, 0);
    const Warm& now = afterNewObservations(key);
    const learning::LaplaceModel model(*now.experience, g.alpha(alphaOne));
    const learning::LaplaceModel modelBefore = g.model(alphaOne);
    const learning::Rewards R = learning::meanRewards(*now.experience);
    std::size_t sweeps = 0;
    bool same = true;
    learning::LaplaceModel live = modelBefore; // see updateModel: capacity as in the worker
    live.update(*now.experience, now.changed);
    for (auto _ : state) {
        if (path == WarmPath::Worker) {
            state.PauseTiming();
            live = modelBefore; // the worker's model as of the last solve
            state.ResumeTiming();
            live.update(*now.experience, now.changed);
            const agent::SolvedPolicy p = agent::solveExperience(
                *now.experience, now.humanActions, config, true, &before.values, 1, &live);
            sweeps = p.sweeps;
            benchmark::DoNotOptimize(p.values.data());
            state.PauseTiming();
            same = same && std::equal(live.weights().begin(),
                                      live.weights().end(),
                                      model.weights().begin(),
                                      model.weights().end());
            state.ResumeTiming();
        } else if (path == WarmPath::Rebuild) {
            const agent::SolvedPolicy p = agent::solveExperience(
                *now.experience, now.humanActions, config, true, &before.values, 1);
            sweeps = p.sweeps;
            benchmark::DoNotOptimize(p.values.data());
        } else {
            const learning::PolicySolution sol = learning::solvePolicy(model, R, before.values);
            sweeps = sol.sweeps;
            benchmark::DoNotOptimize(sol.values.data());
        }
    }
    modelCounters(state, model);
    state.counters["sweeps"] = static_cast<double>(sweeps);
    state.counters["new_obs"] =
        static_cast<double>(now.experience->recordCount() - g.experience->recordCount());
    state.counters["changed_rows"] = static_cast<double>(now.changed.size());
    state.counters["new_nnz"] = static_cast<double>(model.nonZeros() - modelBefore.nonZeros());
    if (path == WarmPath::Worker) {
        state.counters["identical"] = same ? 1 : 0; // the updated model is the rebuilt one
    }
}

/** LaplaceModel::update alone: the worker's model brought up to date after 100 observations. */
void updateModel(benchmark::State& state, ModelKey key) {
    const Generated& g = generated(key);
    const Warm& now = afterNewObservations(key);
    const learning::LaplaceModel modelBefore = g.model(false);
    double best = 1e300;
    // As in the worker, whose model lives on: its arrays have room to grow (a copy-assignment
    // keeps the capacity that a first update made).
    learning::LaplaceModel live = modelBefore;
    live.update(*now.experience, now.changed);
    for (auto _ : state) {
        state.PauseTiming();
        live = modelBefore;
        state.ResumeTiming();
        const auto t0 = Clock::now();
        live.update(*now.experience, now.changed);
        best = std::min(best, std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
        benchmark::DoNotOptimize(live.weights().data());
    }
    state.counters["changed_rows"] = static_cast<double>(now.changed.size());
    state.counters["min_us_wallclock"] = best;
}

/**
 * The dense reference, one run (it takes seconds), with our full solve timed in the same
 * process right after it (best of 10): ratio = dense / ours. Also checks the two agree.
 */
void denseReference(benchmark::State& state, ModelKey key, bool alphaOne) {
    const Generated& g = generated(key);
    const learning::LaplaceModel model = g.model(alphaOne);
    const learning::Rewards R = g.rewards();
    const DenseModel dense = denseModel(model);
    DenseSolution ref;
    double denseMs = 0;
    for (auto _ : state) {
        const auto t0 = Clock::now();
        ref = denseSolve(dense, R, 0.95, 1e-6);
        denseMs = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    }
    learning::ValueIteration vi(model, R);
    std::vector<double> ours;
    for (int i = 0; i < 10; ++i) {
        vi.reset();
        const auto t0 = Clock::now();
        vi.solve();
        ours.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    }
    modelCounters(state, model);
    state.counters["dense_ms"] = denseMs;
    state.counters["ours_ms"] = minOf(ours);
    state.counters["ratio"] = denseMs / minOf(ours);
    state.counters["dense_MB"] = static_cast<double>(dense.bytes()) / 1e6;
    state.counters["max_dV"] = (vi.values() - ref.V).cwiseAbs().maxCoeff();
    state.counters["same_sweeps"] = vi.sweeps() == ref.sweeps ? 1 : 0;
    state.counters["same_policy"] = vi.policy() == learning::greedyPolicy(ref.Q) ? 1 : 0;
}

void buildModel(benchmark::State& state, ModelKey key) {
    const Generated& g = generated(key);
    for (auto _ : state) {
        const learning::LaplaceModel m(*g.experience, g.alpha(false));
        benchmark::DoNotOptimize(m.nonZeros());
    }
    state.counters["nnz"] = static_cast<double>(g.model(false).nonZeros());
}

/** Bytes of the model and of the S x A arrays a solve keeps (R, Q, visits) plus V. */
void memory(benchmark::State& state, ModelKey key) {
    const Generated& g = generated(key);
    const learning::LaplaceModel m = g.model(false);
    for (auto _ : state) {
        benchmark::DoNotOptimize(m.memoryBytes());
    }
    // A solve also holds S x A doubles for R, Q, the visits of SolvedPolicy and the engine's
    // Q scratch, and per state V, the next V, two bounds (doubles), a row (4 B) and a kind (1 B).
    const double SA = static_cast<double>(m.stateCount() * m.actionCount());
    const double S = static_cast<double>(m.stateCount());
    const double arrays = 4 * SA * 8 + S * (4 * 8 + 4 + 1);
    state.counters["model_MB"] = static_cast<double>(m.memoryBytes()) / 1e6;
    state.counters["solve_arrays_MB"] = arrays / 1e6;
    state.counters["total_MB"] = (static_cast<double>(m.memoryBytes()) + arrays) / 1e6;
    state.counters["nnz"] = static_cast<double>(m.nonZeros());
}

benchmark::internal::Benchmark* add(const std::string& name,
                                    std::function<void(benchmark::State&)> fn) {
    return benchmark::RegisterBenchmark(name.c_str(), [fn](benchmark::State& s) { fn(s); })
        ->Unit(benchmark::kMillisecond)
        ->ComputeStatistics("min", minOf);
}

} // namespace

void registerSolveBenchmarks() {
    for (const ModelKey key : solveKeys()) {
        for (const bool one : {true, false}) {
            const std::string tag = generatedName(key) + "/" + alphaName(one);
            add("solve/full/" + tag, [=](benchmark::State& s) { fullSolve(s, key, one); });
        }
    }
    for (const ModelKey key : solveKeys()) {
        for (const bool one : {true, false}) {
            const std::string tag = generatedName(key) + "/" + alphaName(one);
            add("solve/policy/" + tag, [=](benchmark::State& s) { policySolve(s, key, one); });
        }
    }
    for (const ModelKey key : solveKeys()) {
        if (!key.ego && key.G > 10) {
            continue;
        }
        for (const bool one : {true, false}) {
            const std::string tag = generatedName(key) + "/" + alphaName(one);
            add("solve/full-every-row-simd/" + tag, [=](benchmark::State& s) {
                plainSolve(s, key, one, learning::detail::Simd::Avx512);
            });
            add("solve/full-every-row-scalar/" + tag, [=](benchmark::State& s) {
                plainSolve(s, key, one, learning::detail::Simd::Scalar);
            });
        }
    }
    for (const ModelKey key : {ModelKey{false, 5}, ModelKey{false, 6}, ModelKey{false, 7}}) {
        for (const bool one : {true, false}) {
            const std::string tag = generatedName(key) + "/" + alphaName(one);
            add("solve/dense-reference/" + tag,
                [=](benchmark::State& s) { denseReference(s, key, one); })
                ->Iterations(1)
                ->Repetitions(1);
        }
    }
    for (const ModelKey key : solveKeys()) {
        for (const bool one : {true, false}) {
            const std::string tag = generatedName(key) + "/" + alphaName(one);
            add("solve/warm100-policy/" + tag,
                [=](benchmark::State& s) { warmSolve(s, key, one, WarmPath::Solve); });
            add("solve/warm100-end-to-end/" + tag,
                [=](benchmark::State& s) { warmSolve(s, key, one, WarmPath::Worker); });
            add("solve/warm100-rebuild/" + tag,
                [=](benchmark::State& s) { warmSolve(s, key, one, WarmPath::Rebuild); });
        }
    }
    for (const ModelKey key : solveKeys()) {
        add("model/build/" + generatedName(key) + "/alpha=1/S",
            [=](benchmark::State& s) { buildModel(s, key); });
        add("model/update-after-100/" + generatedName(key) + "/alpha=1/S",
            [=](benchmark::State& s) { updateModel(s, key); });
    }
    add("model/memory/paper-G10/alpha=1/S", [](benchmark::State& s) {
        memory(s, ModelKey{false, 10});
    });
    add("model/memory/paper-G12/alpha=1/S", [](benchmark::State& s) {
        memory(s, ModelKey{false, 12});
    });
}

} // namespace dodge::bench
