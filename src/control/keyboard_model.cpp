// The keyboard-model bot: human reaction times and the space bar's facing rule.
#include "dodge/control/keyboard_model.hpp"

#include "dodge/control/navigate.hpp"
#include "dodge/control/script.hpp"
#include "dodge/core/query.hpp"

#include <cstdlib>

namespace dodge::control {

using core::Dir;

namespace {
constexpr int kSafeHorizon = 2;
} // namespace

void KeyboardModel::reset() {
    chanceTicks_ = 0;
    threatTicks_ = 0;
    held_ = Dir::None;
    heldFor_ = 0;
}

Dir KeyboardModel::chooseMove(const core::World& w, int self, bool throwDue) {
    const auto& me = w.chars[static_cast<std::size_t>(self)];
    const core::Vec2 them = w.chars[static_cast<std::size_t>(core::other(self))].pos;
    const core::Threat t = core::nearestThreat(w, self, params_.threatWindow, 0);
    threatTicks_ = t.found ? threatTicks_ + 1 : 0;
    if (threatTicks_ == 1) {
        dodgeDelay_ = params_.dodgeReactionTicks + (rng_.chance(params_.lateDodgeShare) ? 1 : 0);
    }
    if (t.found && threatTicks_ > dodgeDelay_) {
        Dir sides[2] = {core::turnLeft(t.dir), core::turnRight(t.dir)};
        if (rng_.chance(0.5)) {
            std::swap(sides[0], sides[1]);
        }
        for (Dir d : sides) {
            if (safeMove(w, self, d, kSafeHorizon)) {
                return d;
            }
        }
        return Dir::None;
    }
    if (throwDue) {
        // Turn to the opponent: stand when already facing them, else step that way.
        const Dir aim = aimFrom(w, self, me.pos, params_.throwRange);
        return me.facing == aim ? Dir::None : aim;
    }
    const int d = core::manhattan(me.pos, them);
    Dir move = Dir::None;
    if (d > params_.farDistance) {
        move = stepToward(w, self, them, rng_);
    } else if (d < params_.nearDistance) {
        move = stepAway(w, self, them, rng_);
    } else if (rng_.chance(0.5)) {
        // Line up for a throw: close the smaller gap (row or column).
        const int dx = them.x - me.pos.x;
        const int dy = them.y - me.pos.y;
        if (dx != 0 && dy != 0) {
            move = std::abs(dx) < std::abs(dy) ? (dx > 0 ? Dir::E : Dir::W)
                                               : (dy > 0 ? Dir::S : Dir::N);
        }
    } else {
        // A held key: keep a direction a few ticks.
        if (held_ == Dir::None || heldFor_ <= 0 || !core::canMove(w, self, held_)) {
            held_ = core::kDirs[static_cast<std::size_t>(rng_.below(4))];
            heldFor_ = 2 + rng_.below(4);
        }
        --heldFor_;
        move = held_;
    }
    if (move != Dir::None && !safeMove(w, self, move, kSafeHorizon)) {
        move = Dir::None;
    }
    return move;
}

core::Command KeyboardModel::decide(const core::World& w, int self) {
    const auto& me = w.chars[static_cast<std::size_t>(self)];
    const bool inSight = aimFrom(w, self, me.pos, params_.throwRange) != Dir::None;
    chanceTicks_ = inSight ? chanceTicks_ + 1 : 0;
    const bool throwDue = inSight && me.cooldown == 0 && chanceTicks_ > params_.reactionTicks;
    Dir move = chooseMove(w, self, throwDue);
    if (params_.slipRate > 0 && rng_.chance(params_.slipRate)) {
        move = rng_.chance(0.5) ? Dir::None : core::kDirs[static_cast<std::size_t>(rng_.below(4))];
    }
    core::Command c{move, Dir::None};
    if (throwDue) {
        // The space bar: where it faces after this tick's move, if the opponent is that way.
        const Dir facing = ScriptCommand{move, Dir::None, true}.resolve(me.facing).throwDir;
        const core::Vec2 from =
            core::canMove(w, self, move) ? core::stepFrom(me.pos, move) : me.pos;
        if (aimFrom(w, self, from, params_.throwRange) == facing && facing != Dir::None) {
            c.throwDir = facing;
        }
    }
    return c;
}

} // namespace dodge::control
