/** The one tick protocol every driver runs: play, headless, experiments, tests, benchmarks. */
#pragma once

#include "dodge/agent/learning_npc.hpp"
#include "dodge/control/controller.hpp"
#include "dodge/core/world.hpp"

#include <array>
#include <cstdint>
#include <functional>

namespace dodge::agent {

using Commands = std::array<core::Command, 2>;

/** What one tick did. */
struct Tick {
    Commands commands{};
    core::TickEvents events{};
    bool trained = false; ///< the training trigger fired after this tick (the first policy)
};

/**
 * Owns the order of a tick (docs/ARCHITECTURE.md, "The tick"): both sides decide (player first)
 * from the read-only world, the learner encodes the state before (beginTick), core::step, the
 * learner records (endTick), the observer sees the tick (a recorder, totals, a curve), then the
 * training trigger: without a policy, once the learner has observed `trainTicks` ticks, it is
 * solved. Between ticks the caller starts the next match and makes its edits through the driver,
 * which tells the learner that what it encoded last no longer describes the world.
 *
 * The driver holds references: the world, the controllers and the learner outlive it. The
 * learner may be one of the controllers (it then observes what it decided) or nullptr (nothing
 * learns). No I/O.
 */
class TickDriver {
public:
    /** Called after endTick, before the training trigger, with the world after the step. */
    using Observer =
        std::function<void(const core::World& after, const Commands&, const core::TickEvents&)>;

    TickDriver(core::World& world,
               control::Controller& player,
               control::Controller& npc,
               LearningNpc* learner);

    /** The training trigger: without a policy, once the learner has observed `trainTicks` (> 0)
     *  ticks, `solve` runs after the tick (by default learner->computePolicy(world.tick)).
     *  0 (the default): never. */
    void setTraining(std::int64_t trainTicks, std::function<void()> solve = {});
    void setObserver(Observer observer) { observer_ = std::move(observer); }
    /** On: a tick that finds the match over starts the next one first (startNextMatch), as
     *  batch drivers want. Off (the default): the caller decides when, e.g. the game after its
     *  "match over" card, headless only with --ticks. */
    void setAutoRestart(bool on) { autoRestart_ = on; }

    /** One tick, in the order above (after the restart, when auto-restart is on). */
    Tick tick();
    /** After a match ended: core::startNextMatch, then reset both controllers and the learner
     *  (once, when it is one of them); what was learned is kept. */
    void startNextMatch();
    /** An edit of the world between ticks (a test's set-up, an editor): `edit(world)`, then the
     *  learner encodes the next tick's state afresh. */
    template <class Edit>
    void edit(Edit&& edit) {
        edit(world_);
        worldEdited();
    }
    /** The world was changed between ticks by other means than edit(). */
    void worldEdited();

    core::World& world() { return world_; }
    const core::World& world() const { return world_; }
    LearningNpc* learner() { return learner_; }

private:
    core::World& world_;
    control::Controller& player_;
    control::Controller& npc_;
    LearningNpc* learner_;
    Observer observer_;
    std::int64_t trainTicks_ = 0;
    std::function<void()> solve_;
    bool autoRestart_ = false;
};

} // namespace dodge::agent
