// Headless play loop shared by tests, headless runs and experiments.
#include "dodge/agent/simulation.hpp"

namespace dodge::agent {

PlayStats play(core::World& world,
               control::Controller& player,
               control::Controller& npc,
               LearningNpc* learner,
               std::int64_t ticks,
               const TickObserver& observer) {
    PlayStats stats;
    for (std::int64_t t = 0; t < ticks; ++t) {
        if (world.matchOver) {
            core::startNextMatch(world);
            player.reset();
            npc.reset();
            if (learner != nullptr && learner != &npc) {
                learner->reset();
            }
        }
        const std::array<core::Command, 2> cmds{player.decide(world, core::kPlayer),
                                                npc.decide(world, core::kNpc)};
        if (learner != nullptr) {
            learner->beginTick(world);
        }
        const core::TickEvents ev = core::step(world, cmds);
        if (learner != nullptr) {
            learner->endTick(world, cmds, ev);
        }
        for (std::size_t i = 0; i < 2; ++i) {
            stats.thrown[i] += ev.threw[i] ? 1 : 0;
            stats.hitsTaken[i] += ev.hitsTaken[i];
        }
        stats.matches += ev.matchOver ? 1 : 0;
        ++stats.ticks;
        if (observer) {
            observer(world, cmds, ev);
        }
    }
    return stats;
}

} // namespace dodge::agent
