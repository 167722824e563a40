/** Test helper: play two controllers against each other for a number of ticks, with totals. */
#pragma once

#include "dodge/agent/tick_driver.hpp"
#include "dodge/control/controller.hpp"
#include "dodge/core/world.hpp"

#include <array>
#include <cstdint>
#include <functional>

namespace dodge::test {

/** Totals over a run, per side (index core::kPlayer / core::kNpc). */
struct RunTotals {
    std::int64_t ticks = 0;
    std::int64_t matchesFinished = 0;
    std::array<std::int64_t, 2> thrown{};     ///< balls this side threw
    std::array<std::int64_t, 2> hitsTaken{};  ///< balls that hit this side
    std::array<std::int64_t, 2> ballsEnded{}; ///< this side's balls whose flight ended

    /** Hits this side took per ball the other side threw (0 when none was thrown). */
    double hitRate(int side) const {
        const std::int64_t balls = thrown[static_cast<std::size_t>(core::other(side))];
        return balls == 0 ? 0.0
                          : static_cast<double>(hitsTaken[static_cast<std::size_t>(side)]) /
                                static_cast<double>(balls);
    }
};

/**
 * Runs `ticks` ticks through agent::TickDriver, each side's controller called once per tick
 * (player first); starts the next match (and resets both controllers) when one is over, as the
 * game does. `observe`, when given,
 * sees the world before each step, the commands, the events and the world after.
 */
using TickObserver = std::function<void(const core::World& before,
                                        const std::array<core::Command, 2>& commands,
                                        const core::TickEvents& events,
                                        const core::World& after)>;

inline RunTotals runMatch(core::World& w,
                          control::Controller& player,
                          control::Controller& npc,
                          std::int64_t ticks,
                          const TickObserver& observe = {}) {
    RunTotals totals;
    agent::TickDriver driver(w, player, npc, nullptr);
    core::World before;
    driver.setObserver(
        [&](const core::World& after, const agent::Commands& cmds, const core::TickEvents& ev) {
            ++totals.ticks;
            totals.matchesFinished += ev.matchOver ? 1 : 0;
            for (std::size_t i = 0; i < 2; ++i) {
                totals.thrown[i] += ev.threw[i] ? 1 : 0;
                totals.hitsTaken[i] += ev.hitsTaken[i];
            }
            for (int e = 0; e < ev.endedCount; ++e) {
                ++totals.ballsEnded[static_cast<std::size_t>(
                    ev.ended[static_cast<std::size_t>(e)].owner)];
            }
            if (observe) {
                observe(before, cmds, ev, after);
            }
        });
    for (std::int64_t t = 0; t < ticks; ++t) {
        if (w.matchOver) {
            driver.startNextMatch();
        }
        if (observe) {
            before = w; // deciding reads the world only: this is the world the step starts from
        }
        driver.tick();
    }
    return totals;
}

} // namespace dodge::test
