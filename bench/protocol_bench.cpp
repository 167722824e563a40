/** @file Ticks per second through the external player protocol (docs/PROTOCOL.md).
 *
 * The headless loop (the player's controller, the learning NPC deciding and watching both sides,
 * the engine) with the player a built-in demonstrator, the C++ example bot (compact ticks, with
 * and without the spin; object ticks), or the Python one (object ticks).
 * Each bot benchmark also runs the built-in demonstrator for as many ticks, and reports
 * `vs_builtin` = bot ticks/s / built-in ticks/s, measured in the same run.
 *
 * `ProtocolPipeFloor` is the machine's floor for any bot: no game and no JSON, only the
 * round trip the protocol makes per tick (a 330-byte line out, a 24-byte line back, through two
 * pipes, with the game side's write, spin, poll and read), against a forked child that answers
 * every line at once. A bot cannot exceed it; how close the bots come to it says how much of a
 * tick is the transport. `spin:1` spins on both sides (50 us, SpinPolicy) as the game with
 * BotConfig::spinMicros and the C++ example with `--spin 50` do; `spin:0` sleeps in poll() at
 * once, as both do by default.
 */
#include "dodge/agent/learning_npc.hpp"
#include "dodge/agent/simulation.hpp"
#include "dodge/control/demonstrators.hpp"
#include "dodge/control/external_controller.hpp"

#include <benchmark/benchmark.h>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <fcntl.h>
#include <memory>
#include <poll.h>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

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

/** `spin`: the game's spin (BotConfig::spinMicros; 0, the default: none). */
void botBenchmark(benchmark::State& state, const std::string& command, int spin = 0) {
    control::BotConfig cfg;
    cfg.command = command;
    cfg.name = "bench";
    cfg.logPath = "/dev/null";
    cfg.spinMicros = spin;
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
    // How often the game's spin found the answer (0 when it did not spin).
    if (const control::BotProcess* p = bot.process(); p != nullptr) {
        const long spun = p->spinHits() + p->spinMisses();
        state.counters["spin_hits"] =
            spun > 0 ? static_cast<double>(p->spinHits()) / static_cast<double>(spun) : 0.0;
    }
}

/** A read of what is there, after a spin of up to `spinMicros` of non-blocking reads (the fd is
 *  non-blocking) while `policy` says so, then poll(): what BotProcess::readLine and the C++
 *  example bot do. */
ssize_t spinRead(int fd, char* to, std::size_t room, int spinMicros, control::SpinPolicy& policy) {
    if (spinMicros > 0 && policy.shouldSpin()) {
        auto last = std::chrono::steady_clock::now();
        const auto until = last + std::chrono::microseconds(spinMicros);
        bool descheduled = false;
        for (;;) {
            const ssize_t n = read(fd, to, room);
            if (n >= 0 || errno != EAGAIN) {
                policy.record(!descheduled);
                return n;
            }
            const auto now = std::chrono::steady_clock::now();
            descheduled = descheduled ||
                          now - last > std::chrono::microseconds(control::BotProcess::kSpinGap);
            last = now;
            if (now >= until) {
                break;
            }
        }
        policy.record(false);
    }
    pollfd pfd{fd, POLLIN, 0};
    if (poll(&pfd, 1, 1000) != 1) {
        return -1;
    }
    return read(fd, to, room);
}

/** The round trip alone: see the file comment. Arg: the spin of both sides (0: none; 1: 50 us
 *  with more than one CPU). */
void BM_ProtocolPipeFloor(benchmark::State& state) {
    const int spin = state.range(0) != 0
                         ? control::BotProcess::spinOnThisMachine(control::BotProcess::kSpinMicros)
                         : 0;
    int toChild[2];
    int fromChild[2];
    if (pipe2(toChild, O_NONBLOCK) != 0 || pipe2(fromChild, O_NONBLOCK) != 0) {
        state.SkipWithError("pipe failed");
        return;
    }
    const pid_t pid = fork();
    if (pid < 0) {
        state.SkipWithError("fork failed");
        return;
    }
    if (pid == 0) { // the child: read a line's worth, answer (writes block little: 24 bytes)
        close(toChild[1]);
        close(fromChild[0]);
        static const char answer[] = "{\"move\":\"n\",\"throw\":null}\n";
        char in[4096];
        control::SpinPolicy policy;
        while (spinRead(toChild[0], in, sizeof in, spin, policy) > 0) {
            if (write(fromChild[1], answer, sizeof answer - 1) < 0) {
                break;
            }
        }
        _exit(0);
    }
    close(toChild[0]);
    close(fromChild[1]);
    std::string message(329, 'x');
    message.push_back('\n');
    char in[4096];
    control::SpinPolicy policy;
    std::int64_t trips = 0;
    for (auto _ : state) {
        for (std::int64_t i = 0; i < kChunk; ++i) {
            if (write(toChild[1], message.data(), message.size()) < 0) {
                state.SkipWithError("write failed");
                break;
            }
            if (spinRead(fromChild[0], in, sizeof in, spin, policy) <= 0) {
                state.SkipWithError("no answer");
                break;
            }
        }
        trips += kChunk;
    }
    close(toChild[1]);
    close(fromChild[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    state.SetItemsProcessed(trips);
}

/** Args: whether the game spins (50 us with more than one CPU; off by default), whether the
 *  bot does (`--spin 50`; off by default). */
void BM_ProtocolCppBot(benchmark::State& state) {
    const int spin = control::BotProcess::kSpinMicros;
    const bool game = state.range(0) != 0;
    const bool bot = state.range(1) != 0;
    botBenchmark(state,
                 std::string(DODGE_EXAMPLE_BOT) + (bot ? " --spin " + std::to_string(spin) : ""),
                 game ? spin : 0);
}

/** The C++ example with object ticks (`--object`), no spin: what compact ticks save. */
void BM_ProtocolCppBotObjectTicks(benchmark::State& state) {
    botBenchmark(state, std::string(DODGE_EXAMPLE_BOT) + " --object");
}

void BM_ProtocolPythonBot(benchmark::State& state) {
    botBenchmark(state, std::string("python3 ") + DODGE_SOURCE_DIR + "/examples/bot.py");
}

} // namespace

BENCHMARK(BM_ProtocolBuiltin)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ProtocolPipeFloor)
    ->ArgName("spin")
    ->Arg(1)
    ->Arg(0)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_ProtocolCppBot)
    ->ArgNames({"game_spin", "bot_spin"})
    ->Args({0, 0})
    ->Args({1, 1})
    ->Args({1, 0})
    ->Args({0, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_ProtocolCppBotObjectTicks)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ProtocolPythonBot)->Unit(benchmark::kMillisecond)->UseRealTime();
