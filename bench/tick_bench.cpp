/** @file Headless simulation speed: engine + FSM NPC + sidestepper, with and without learning. */
#include "bench_support.hpp"
#include "dodge/agent/simulation.hpp"
#include "dodge/control/demonstrators.hpp"

#include <algorithm>
#include <benchmark/benchmark.h>
#include <vector>

namespace dodge::bench {

namespace {

constexpr std::int64_t kTicksPerIteration = 100'000;

enum class Learner { None, Recording, Policy };

/**
 * One core, no terminal: the sidestepper plays the learning NPC. None: the NPC plays its FSM and
 * nothing observes (engine + FSM). Recording: the same, and the learner observes every tick
 * (every level of the state design records). Policy: the NPC plays the policy solved from
 * kTrainTicks of training (mode mdp) and keeps recording.
 */
void ticks(benchmark::State& state, agent::StateKind kind, int G, Learner learner) {
    core::World world = core::makeWorld(arenaFor(kind == agent::StateKind::Ego ? 5 : G));
    agent::AgentConfig cfg;
    cfg.state = kind;
    cfg.zones = G;
    agent::LearningNpc npc(cfg, world.arena, kSeed);
    control::Sidestepper player(core::deriveSeed(kSeed, 1));
    npc.setMode(agent::Mode::Fsm);
    if (learner == Learner::Policy) {
        agent::play(world, player, npc, &npc, kTrainTicks);
        npc.computePolicy(world.tick);
        npc.setMode(agent::Mode::Mdp);
    }
    for (auto _ : state) {
        agent::play(
            world, player, npc, learner == Learner::None ? nullptr : &npc, kTicksPerIteration);
    }
    state.SetItemsProcessed(state.iterations() * kTicksPerIteration);
    state.counters["S_zone"] = npc.zoneLevel().numStates();
    state.counters["obs_per_tick"] =
        static_cast<double>(npc.observations()) /
        static_cast<double>(std::max<std::int64_t>(1, npc.ticksObserved()));
}

double minOf(const std::vector<double>& v) {
    return *std::min_element(v.begin(), v.end());
}

void add(const std::string& name, agent::StateKind kind, int G, Learner learner) {
    benchmark::RegisterBenchmark(name.c_str(),
                                 [=](benchmark::State& s) { ticks(s, kind, G, learner); })
        ->Unit(benchmark::kMillisecond)
        ->ComputeStatistics("min", minOf);
}

} // namespace

void registerTickBenchmarks() {
    using agent::StateKind;
    add("ticks/engine+fsm", StateKind::Ego, 5, Learner::None);
    add("ticks/engine+fsm+recording/ego", StateKind::Ego, 5, Learner::Recording);
    add("ticks/engine+fsm+recording/paper-G5", StateKind::Paper, 5, Learner::Recording);
    add("ticks/engine+fsm+recording/paper-G12", StateKind::Paper, 12, Learner::Recording);
    add("ticks/engine+policy+recording/ego", StateKind::Ego, 5, Learner::Policy);
    add("ticks/engine+policy+recording/paper-G12", StateKind::Paper, 12, Learner::Policy);
}

} // namespace dodge::bench
