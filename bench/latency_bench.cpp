/** @file Tick latency at 10 x 10 zones, with and without background re-solves running. */
#include "bench_support.hpp"
#include "dodge/agent/background_solver.hpp"
#include "dodge/agent/simulation.hpp"
#include "dodge/agent/tick_driver.hpp"
#include "dodge/control/demonstrators.hpp"

#include <algorithm>
#include <benchmark/benchmark.h>
#include <chrono>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace dodge::bench {

namespace {

/** Ticks per run: back to back, and paced at one tick per millisecond (100 x the game's 10 tps). */
constexpr std::int64_t kBackToBackTicks = 200'000;
constexpr std::int64_t kPacedTicks = 10'000;

double percentile(std::vector<double> v, double p) {
    std::sort(v.begin(), v.end());
    const auto i = static_cast<std::size_t>(p * static_cast<double>(v.size() - 1));
    return v[i];
}

/**
 * What app::Session does per tick in play (install a finished solve, then agent::TickDriver's
 * tick), with the sidestepper as the player and the NPC on its policy (mode mdp, paper state, G =
 * 10, 20 000 states, trained like the solve benchmarks). With `background`, a BackgroundSolver
 * re-solves as Session::online() asks it to, except that the trigger ignores D (still computed
 * every 10 ticks, as Session does) so that a solve is (nearly) always running: a new one is
 * requested every 20 ticks. `pace` > 0 starts a tick every `pace` (the time between ticks is not
 * measured); 0 runs them back to back, a stress test: a solve then spans ~1000 ticks, so D is
 * computed over ~50 x more changed pairs than at 10 tps.
 */
void latency(benchmark::State& state, bool background, std::chrono::microseconds pace) {
    core::World world = core::makeWorld(arenaFor(10));
    agent::AgentConfig cfg;
    cfg.state = agent::StateKind::Paper;
    cfg.zones = 10;
    agent::LearningNpc npc(cfg, world.arena, kSeed);
    control::Sidestepper player(core::deriveSeed(kSeed, 1));
    npc.setMode(agent::Mode::Fsm);
    agent::play(world, player, npc, &npc, kTrainTicks);
    npc.computePolicy(world.tick);
    npc.setMode(agent::Mode::Mdp);
    std::unique_ptr<agent::BackgroundSolver> solver;
    if (background) {
        solver = std::make_unique<agent::BackgroundSolver>(npc);
    }
    const std::int64_t ticks = pace.count() > 0 ? kPacedTicks : kBackToBackTicks;
    std::vector<double> us;
    us.reserve(static_cast<std::size_t>(ticks));
    std::int64_t lastSubmit = world.tick;
    double divergence = 0;
    double installUs = 0; // the slowest tick that installed a finished solve
    agent::TickDriver driver(world, player, npc, &npc);
    driver.setAutoRestart(true);
    for (auto _ : state) {
        auto next = std::chrono::steady_clock::now();
        for (std::int64_t t = 0; t < ticks; ++t) {
            if (pace.count() > 0) {
                next += pace;
                std::this_thread::sleep_until(next);
            }
            const auto t0 = std::chrono::steady_clock::now();
            const bool installed = solver && solver->install();
            driver.tick();
            if (solver && world.tick % 10 == 0) {
                divergence = npc.zoneLevel().divergence();
                if (world.tick - lastSubmit >= 20 && solver->submit(true, world.tick)) {
                    lastSubmit = world.tick;
                } else if (world.tick % 100 == 0) {
                    solver->submit(false, world.tick);
                }
            }
            const double tickUs =
                std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0)
                    .count();
            us.push_back(tickUs);
            installUs = installed ? std::max(installUs, tickUs) : installUs;
        }
    }
    benchmark::DoNotOptimize(divergence);
    state.counters["p50_us"] = percentile(us, 0.50);
    state.counters["p99_us"] = percentile(us, 0.99);
    state.counters["p999_us"] = percentile(us, 0.999);
    state.counters["max_us"] = *std::max_element(us.begin(), us.end());
    state.counters["install_max_us"] = installUs;
    state.counters["solves"] = solver ? static_cast<double>(solver->solves()) : 0.0;
    state.counters["solve_ms"] = solver ? solver->lastSolveMs() : 0.0;
}

} // namespace

void registerLatencyBenchmarks() {
    using std::chrono::microseconds;
    for (const auto& [tag, pace] :
         {std::pair{"paced-1ms", microseconds(1000)}, std::pair{"back-to-back", microseconds(0)}}) {
        for (const bool background : {false, true}) {
            const std::string name = std::string("latency/paper-G10/") + tag +
                                     (background ? "/background-solves" : "/no-solver");
            benchmark::RegisterBenchmark(
                name.c_str(),
                [background, pace = pace](benchmark::State& s) { latency(s, background, pace); })
                ->Iterations(1)
                ->Repetitions(1)
                ->Unit(benchmark::kMillisecond)
                ->UseRealTime();
        }
    }
}

} // namespace dodge::bench
