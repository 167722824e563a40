// Headless play loop shared by tests, headless runs and experiments.
#include "dodge/agent/simulation.hpp"

#include "dodge/agent/tick_driver.hpp"

namespace dodge::agent {

PlayStats play(core::World& world,
               control::Controller& player,
               control::Controller& npc,
               LearningNpc* learner,
               std::int64_t ticks,
               const TickObserver& observer) {
    PlayStats stats;
    TickDriver driver(world, player, npc, learner);
    driver.setObserver(
        [&](const core::World& after, const Commands& cmds, const core::TickEvents& ev) {
            stats.add(ev);
            if (observer) {
                observer(after, cmds, ev);
            }
        });
    driver.setAutoRestart(true);
    for (std::int64_t t = 0; t < ticks; ++t) {
        driver.tick();
    }
    return stats;
}

} // namespace dodge::agent
