/** Headless play: two controllers, an optional learner watching, matches restarted as they end. */
#pragma once

#include "dodge/agent/learning_npc.hpp"
#include "dodge/control/controller.hpp"
#include "dodge/core/world.hpp"

#include <array>
#include <cstdint>
#include <functional>

namespace dodge::agent {

/** Totals over a run. "At" a side = thrown by the other side. */
struct PlayStats {
    std::int64_t ticks = 0;
    std::array<std::int64_t, 2> thrown{};    ///< balls thrown by each side
    std::array<std::int64_t, 2> hitsTaken{}; ///< hits each side took
    std::int64_t matches = 0;                ///< matches finished
    /** NPC hits per ball the player threw (0 when none was thrown). */
    /** Count one tick's events. */
    void add(const core::TickEvents& ev) {
        for (std::size_t i = 0; i < 2; ++i) {
            thrown[i] += ev.threw[i] ? 1 : 0;
            hitsTaken[i] += ev.hitsTaken[i];
        }
        matches += ev.matchOver ? 1 : 0;
        ++ticks;
    }
    double npcHitRate() const {
        return thrown[0] > 0 ? static_cast<double>(hitsTaken[1]) / static_cast<double>(thrown[0])
                             : 0.0;
    }
};

/** Called after every tick with the world after it, the commands and the events (before the
 *  tick driver's training trigger; play() sets none). */
using TickObserver = std::function<void(
    const core::World&, const std::array<core::Command, 2>&, const core::TickEvents&)>;

/**
 * Run `ticks` ticks through a TickDriver (tick_driver.hpp). `npc` drives the NPC; when `learner`
 * is given it observes every tick (it may also be the npc). A finished match is followed at once
 * by the next (startNextMatch), and the controllers are reset().
 */
PlayStats play(core::World& world,
               control::Controller& player,
               control::Controller& npc,
               LearningNpc* learner,
               std::int64_t ticks,
               const TickObserver& observer = {});

} // namespace dodge::agent
