/** @file Ticks per second through the external player protocol (docs/PROTOCOL.md).
 *
 * The headless loop (the player's controller, the learning NPC deciding and watching both sides,
 * the engine) with the player a built-in demonstrator, the C++ example bot, or the Python one.
 * Each bot benchmark also runs the built-in demonstrator for as many ticks, and reports
 * `vs_builtin` = bot ticks/s / built-in ticks/s, measured in the same run.
 */
#include "dodge/agent/learning_npc.hpp"
#include "dodge/agent/simulation.hpp"
#include "dodge/control/demonstrators.hpp"
#include "dodge/control/external_controller.hpp"

#include <benchmark/benchmark.h>
#include <chrono>
#include <memory>
#include <string>

namespace {

using namespace dodge;

constexpr std::int64_t kChunk = 1000; // ticks per benchmark iteration

struct Game {
    core::World world;
    std::unique_ptr<agent::LearningNpc> npc;
    explicit Game(std::uint64_t seed) : world(core::makeWorld(config(seed))) {
        npc = std::make_unique<agent::LearningNpc>(agent::AgentConfig{}, world.arena, seed);
        npc->setMode(agent::Mode::Fsm);
    }
    static core::GameConfig config(std::uint64_t seed) {
        core::GameConfig g;
        g.seed = seed;
        return g;
    }
    void run(control::Controller& player, std::int64_t ticks) {
        agent::play(world, player, *npc, npc.get(), ticks);
    }
};

double builtinTicksPerSecond(std::int64_t ticks) {
    Game g(1);
    auto player = control::makeDemonstrator("sidestepper", 2);
    const auto t0 = std::chrono::steady_clock::now();
    g.run(*player, ticks);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return static_cast<double>(ticks) / s;
}

void BM_ProtocolBuiltin(benchmark::State& state) {
    Game g(1);
    auto player = control::makeDemonstrator("sidestepper", 2);
    for (auto _ : state) {
        g.run(*player, kChunk);
    }
    state.SetItemsProcessed(state.iterations() * kChunk);
}

void botBenchmark(benchmark::State& state, const std::string& command) {
    control::BotConfig cfg;
    cfg.command = command;
    cfg.name = "bench";
    cfg.logPath = "/dev/null";
    control::ExternalController bot(cfg, 2);
    Game g(1);
    g.run(bot, 1); // the hello and the process start, outside the timing
    std::int64_t ticks = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (auto _ : state) {
        g.run(bot, kChunk);
        ticks += kChunk;
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    state.SetItemsProcessed(ticks);
    // After the timed loop: the built-in demonstrator for as many ticks, in the same run.
    state.counters["vs_builtin"] = (static_cast<double>(ticks) / s) / builtinTicksPerSecond(ticks);
}

void BM_ProtocolCppBot(benchmark::State& state) {
    botBenchmark(state, DODGE_EXAMPLE_BOT);
}

void BM_ProtocolPythonBot(benchmark::State& state) {
    botBenchmark(state, std::string("python3 ") + DODGE_SOURCE_DIR + "/examples/bot.py");
}

} // namespace

BENCHMARK(BM_ProtocolBuiltin)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ProtocolCppBot)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ProtocolPythonBot)->Unit(benchmark::kMillisecond)->UseRealTime();
