/** A bot that plays like a person at a keyboard: the yardstick of the fair-throwing rules. */
#pragma once

#include "dodge/control/controller.hpp"
#include "dodge/core/rng.hpp"

namespace dodge::control {

/**
 * A model of a reasonable human at the keyboard (issue 12), to measure whether the NPC is fair:
 *
 * - throws only the way it faces after this tick's move (the space bar's rule,
 *   ScriptCommand::resolve), so it must step towards the opponent to turn;
 * - reacts late: a throw chance (the opponent in line, clear path, within throwRange) must have
 *   been in sight for more than `reactionTicks` ticks (3 = 300 ms at 10 tps) before it throws;
 *   a ball coming at it (within threatWindow cells) is dodged at once or, for `lateDodgeShare`
 *   of the balls, one tick (100 ms) later: people watch the NPC line up and half expect the
 *   ball, so dodging is quicker than aiming. (Measured: with every dodge a tick late it won
 *   6 of 40 first matches, with none late 37 of 40; see tests/control/keyboard_model_test.cpp.)
 * - moves like a player: keeps a middle distance, lines up with the opponent to throw, wanders
 *   a few steps in one direction (held keys), and fumbles `slipRate` of its moves (a wrong or
 *   missed key).
 */
class KeyboardModel final : public Controller {
public:
    struct Params {
        int reactionTicks = 3;
        int dodgeReactionTicks = 0;
        double lateDodgeShare = 0.4; ///< share of balls seen one tick later than that
        int threatWindow = 10;       ///< cells ahead of a ball at which it is seen coming
        int nearDistance = 4;
        int farDistance = 9;
        int throwRange = 12;
        double slipRate = 0.05;
    };

    explicit KeyboardModel(std::uint64_t seed) : KeyboardModel(seed, Params{}) {}
    KeyboardModel(std::uint64_t seed, Params params) : rng_(seed), params_(params) {}

    core::Command decide(const core::World& world, int self) override;
    std::string_view name() const override { return "keyboard"; }
    void reset() override;

private:
    core::Dir chooseMove(const core::World& world, int self, bool throwDue);

    core::Rng rng_;
    Params params_;
    int chanceTicks_ = 0; ///< consecutive ticks a throw chance has been in sight
    int threatTicks_ = 0; ///< consecutive ticks a ball has been coming at it
    int dodgeDelay_ = 0;  ///< this threat's reaction: dodgeReactionTicks, or one more
    core::Dir held_ = core::Dir::None;
    int heldFor_ = 0;
};

} // namespace dodge::control
