// Scripted demonstrator styles: sidestepper, kiter, charger.
#include "dodge/control/demonstrators.hpp"

#include "dodge/control/keyboard_model.hpp"
#include "dodge/control/navigate.hpp"
#include "dodge/control/simple_controllers.hpp"
#include "dodge/core/query.hpp"

namespace dodge::control {

using core::Dir;

namespace {

constexpr int kHorizon = 2;
constexpr int kThrowRange = 12;

const core::Character& me(const core::World& w, int self) {
    return w.chars[static_cast<std::size_t>(self)];
}
const core::Character& them(const core::World& w, int self) {
    return w.chars[static_cast<std::size_t>(core::other(self))];
}

/** Perpendicular escape from a ball flying `ballDir`: `first` side if safe, else the other. */
Dir escape(const core::World& w, int self, Dir first) {
    if (safeMove(w, self, first, kHorizon)) {
        return first;
    }
    if (safeMove(w, self, core::opposite(first), kHorizon)) {
        return core::opposite(first);
    }
    for (Dir d : core::kDirs) {
        if (safeMove(w, self, d, kHorizon)) {
            return d;
        }
    }
    return Dir::None;
}

/** Keep `move` unless it lands in a ball's path; then stand (or any safe move). */
Dir guard(const core::World& w, int self, Dir move) {
    if (move == Dir::None || safeMove(w, self, move, kHorizon)) {
        if (move == Dir::None && core::inBallPath(w, self, me(w, self).pos, kHorizon)) {
            return escape(w, self, Dir::N);
        }
        return move;
    }
    return core::inBallPath(w, self, me(w, self).pos, kHorizon) ? escape(w, self, Dir::N)
                                                                : Dir::None;
}

core::Command withThrow(const core::World& w, int self, Dir move) {
    core::Command c{move, Dir::None};
    if (me(w, self).cooldown == 0) {
        const core::Vec2 from =
            core::canMove(w, self, move) ? core::stepFrom(me(w, self).pos, move) : me(w, self).pos;
        c.throwDir = aimFrom(w, self, from, kThrowRange);
    }
    return c;
}

} // namespace

core::Command Sidestepper::decide(const core::World& w, int self) {
    const core::Threat t = core::nearestThreat(w, self, 8, 0);
    if (t.found) {
        const Dir preferred = isVertical(t.dir) ? Dir::W : Dir::N;
        const Dir side = rng_.chance(preference_) ? preferred : core::opposite(preferred);
        return withThrow(w, self, escape(w, self, side));
    }
    const int d = core::manhattan(me(w, self).pos, them(w, self).pos);
    Dir move = Dir::None;
    if (d > 10) {
        move = stepToward(w, self, them(w, self).pos, rng_);
    } else if (d < 5) {
        move = stepAway(w, self, them(w, self).pos, rng_);
    } else if (rng_.chance(0.6)) {
        if (rng_.chance(0.25) || !core::canMove(w, self, strafe_)) {
            strafe_ = core::kDirs[static_cast<std::size_t>(rng_.below(4))];
        }
        move = strafe_;
    }
    return withThrow(w, self, guard(w, self, move));
}

core::Command Kiter::decide(const core::World& w, int self) {
    const core::Threat t = core::nearestThreat(w, self, 8, 0);
    if (t.found) {
        const Dir side = rng_.chance(0.5) ? core::turnLeft(t.dir) : core::turnRight(t.dir);
        return withThrow(w, self, escape(w, self, side));
    }
    const core::Vec2 p = me(w, self).pos;
    const core::Vec2 o = them(w, self).pos;
    const int d = core::manhattan(p, o);
    Dir move = Dir::None;
    if (d > range_ + 2) {
        move = stepToward(w, self, o, rng_);
    } else if (d < range_ - 2) {
        move = stepAway(w, self, o, rng_);
    } else {
        // Circle: step sideways to the opponent (clockwise until blocked). When the sideways
        // step would come too close, step back along the main axis instead; when that is walled
        // off, turn round. When it would go too far, step in.
        const Dir toward = core::dominantDir(p, o);
        Dir side = clockwise_ ? core::turnRight(toward) : core::turnLeft(toward);
        if (!core::canMove(w, self, side)) {
            clockwise_ = !clockwise_;
            side = core::opposite(side);
        }
        move = side;
        const int after = core::manhattan(core::stepFrom(p, side), o);
        if (after < range_ - 1) {
            if (core::canMove(w, self, core::opposite(toward))) {
                move = core::opposite(toward);
            } else {
                clockwise_ = !clockwise_;
                move = core::opposite(side);
            }
        } else if (after > range_ + 1 && core::canMove(w, self, toward)) {
            move = toward;
        }
    }
    return withThrow(w, self, guard(w, self, move));
}

core::Command Charger::decide(const core::World& w, int self) {
    const core::Threat t = core::nearestThreat(w, self, 2 * w.config.ballSpeed, 0);
    if (t.found && rng_.chance(0.8)) {
        const Dir side = rng_.chance(0.5) ? core::turnLeft(t.dir) : core::turnRight(t.dir);
        return withThrow(w, self, escape(w, self, side));
    }
    const Dir move = core::manhattan(me(w, self).pos, them(w, self).pos) > 2
                         ? stepToward(w, self, them(w, self).pos, rng_)
                         : Dir::None;
    return withThrow(w, self, move);
}

std::vector<std::string_view> demonstratorNames() {
    return {"sidestepper", "kiter", "charger", "random", "keyboard"};
}

std::unique_ptr<Controller> makeDemonstrator(std::string_view name, std::uint64_t seed) {
    if (name == "sidestepper") {
        return std::make_unique<Sidestepper>(seed);
    }
    if (name == "kiter") {
        return std::make_unique<Kiter>(seed);
    }
    if (name == "charger") {
        return std::make_unique<Charger>(seed);
    }
    if (name == "random") {
        return std::make_unique<RandomController>(seed);
    }
    if (name == "keyboard") { // the fair-throwing yardstick (issue 12)
        return std::make_unique<KeyboardModel>(seed);
    }
    return nullptr;
}

} // namespace dodge::control
