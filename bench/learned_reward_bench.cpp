/** @file The game's learned-reward update (issue 16) at the default sizes: the option zone
 *  level (5 x 5 zones, 1250 states x 5 options) with its recorded features, after 20 000 ticks
 *  of FSM training against the sidestepper, then 300 more ticks (30 s of play): one warm
 *  update (learning::fitLevelReward at the background solver's budget, on features built once
 *  outside the loop, as a solve builds them once), and the whole re-solve
 *  it is part of (fit plus acting solve, agent::solveExperience). The ego level keeps the
 *  hand-set reward (docs/IRL.md), so this is the whole IRL cost of a re-solve. */
#include "dodge/agent/learning_npc.hpp"
#include "dodge/agent/mdp_level.hpp"
#include "dodge/agent/simulation.hpp"
#include "dodge/control/demonstrators.hpp"

#include <benchmark/benchmark.h>
#include <memory>

namespace dodge::bench {

namespace {

struct Trained {
    agent::AgentConfig config;
    core::World world;
    std::unique_ptr<agent::LearningNpc> npc;
    agent::LearnedReward previous; ///< the fit before the last 300 ticks
    learning::LaplaceModel model;
    learning::StateActionMatrix discounts;
};

const Trained& trained() {
    static const Trained t = [] {
        agent::AgentConfig cfg;
        cfg.learnedReward = true;
        core::GameConfig gc;
        gc.seed = 7;
        core::World w = core::makeWorld(gc);
        auto npc = std::make_unique<agent::LearningNpc>(cfg, w.arena, 7);
        control::Sidestepper player(8);
        npc->setMode(agent::Mode::Fsm);
        agent::play(w, player, *npc, npc.get(), 20000);
        npc->computePolicy(w.tick);
        agent::LearnedReward previous = *npc->zoneLevel().solved()->reward;
        agent::play(w, player, *npc, npc.get(), 300);
        const agent::MdpLevel& zone = npc->zoneLevel();
        learning::LaplaceModel model = zone.model();
        learning::StateActionMatrix g =
            agent::levelDiscounts(zone.experience(), &zone.optionStats(), cfg.gamma, zone.alpha());
        return Trained{
            cfg, std::move(w), std::move(npc), std::move(previous), std::move(model), std::move(g)};
    }();
    return t;
}

void BM_LearnedRewardUpdate(benchmark::State& state) {
    const Trained& t = trained();
    const agent::MdpLevel& zone = t.npc->zoneLevel();
    const learning::StateActionMatrix human = zone.humanActions();
    const learning::FeatureMatrix phi =
        learning::optionFeatures(zone.optionStats(), t.npc->config().gamma);
    const learning::LevelSolveSettings settings = agent::solveSettings(t.npc->config());
    agent::LearnedReward r;
    for (auto _ : state) {
        r = learning::fitLevelReward(
            t.model, human, settings, zone.shape(), phi, t.discounts, &t.previous);
        benchmark::DoNotOptimize(r.weights.data());
    }
    state.counters["iterations"] = r.iterations;
    state.counters["evaluations"] = r.evaluations;
    state.counters["observations"] = r.observations;
}
BENCHMARK(BM_LearnedRewardUpdate)
    ->Name("learned_reward/update_warm")
    ->Unit(benchmark::kMillisecond);

void BM_LearnedRewardResolve(benchmark::State& state) {
    const Trained& t = trained();
    const agent::MdpLevel& zone = t.npc->zoneLevel();
    const learning::StateActionMatrix human = zone.humanActions();
    const Eigen::VectorXd warm = zone.solved()->values;
    for (auto _ : state) {
        agent::SolvedPolicy p = agent::solveExperience(zone.experience(),
                                                       human,
                                                       t.npc->config(),
                                                       true,
                                                       &warm,
                                                       0,
                                                       &t.model,
                                                       &zone.shape(),
                                                       &zone.optionStats(),
                                                       &t.previous);
        benchmark::DoNotOptimize(p.values.data());
    }
}
BENCHMARK(BM_LearnedRewardResolve)
    ->Name("learned_reward/resolve_zone_level")
    ->Unit(benchmark::kMillisecond);

} // namespace

} // namespace dodge::bench
