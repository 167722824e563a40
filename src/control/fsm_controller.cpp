// The FSM opponent: priority-ordered states, safe moves, throws when in line.
#include "dodge/control/fsm_controller.hpp"

#include "dodge/control/navigate.hpp"
#include "dodge/control/script.hpp"
#include "dodge/core/query.hpp"

namespace dodge::control {

using core::Dir;

namespace {
// Ticks ahead a landing cell is checked against approaching balls.
constexpr int kSafeHorizon = 2;
} // namespace

const char* stateName(FsmController::State s) {
    switch (s) {
    case FsmController::State::Wander:
        return "wander";
    case FsmController::State::Approach:
        return "approach";
    case FsmController::State::Retreat:
        return "retreat";
    case FsmController::State::Dodge:
        return "dodge";
    case FsmController::State::Goal:
        return "goal";
    case FsmController::State::Aim:
        return "aim";
    }
    return "?";
}

FsmController::FsmController(std::uint64_t seed) : FsmController(seed, Params{}) {}
FsmController::FsmController(std::uint64_t seed, Params params) : rng_(seed), params_(params) {}

void FsmController::reset() {
    enter(State::Wander, "new match");
    wanderDir_ = Dir::None;
    chanceTicks_ = 0;
    unseenTicks_ = 0;
}

void FsmController::enter(State s, const char* why) {
    if (s != state_) {
        state_ = s;
        reason_ = why;
    }
}

Dir FsmController::dodgeMove(const core::World& w, int self, Dir ballDir) {
    Dir sides[2] = {core::turnLeft(ballDir), core::turnRight(ballDir)};
    if (rng_.chance(0.5)) {
        std::swap(sides[0], sides[1]);
    }
    for (Dir d : sides) {
        if (safeMove(w, self, d, kSafeHorizon)) {
            return d;
        }
    }
    // Boxed in sideways: any move off the line that is safe, else stand and hope.
    for (Dir d : core::kDirs) {
        if (safeMove(w, self, d, kSafeHorizon) && d != ballDir && d != core::opposite(ballDir)) {
            return d;
        }
    }
    return Dir::None;
}

Dir FsmController::wanderMove(const core::World& w, int self) {
    if (wanderDir_ == Dir::None || !core::canMove(w, self, wanderDir_) ||
        rng_.below(params_.wanderPersistence) == 0) {
        wanderDir_ = core::kDirs[static_cast<std::size_t>(rng_.below(4))];
    }
    return wanderDir_;
}

Dir FsmController::chooseMove(const core::World& w, int self) {
    const auto& me = w.chars[static_cast<std::size_t>(self)];
    const auto& them = w.chars[static_cast<std::size_t>(core::other(self))];
    const core::Threat t = core::nearestThreat(w, self, params_.threatWindow, 0);
    Dir move = Dir::None;
    if (t.found) {
        enter(State::Dodge, "ball on my line");
        move = dodgeMove(w, self, t.dir);
    } else {
        const int d = core::manhattan(me.pos, them.pos);
        if (goal_) {
            enter(State::Goal, "goal set");
            move = stepToward(w, self, *goal_, rng_);
        } else if (d > params_.farDistance) {
            enter(State::Approach, "opponent far");
            move = stepToward(w, self, them.pos, rng_);
        } else if (d < params_.nearDistance) {
            enter(State::Retreat, "opponent near");
            move = stepAway(w, self, them.pos, rng_);
        } else {
            enter(State::Wander, "opponent at a good distance");
            move = wanderMove(w, self);
        }
        // A throw is due this tick (the chance in sight long enough): face the opponent, as the
        // player must: stand when already facing them, else step towards them (the only turn
        // that keeps the line).
        if (const std::optional<Dir> turn = aimMove(w, self)) {
            enter(State::Aim, "opponent in line: facing them to throw");
            move = *turn;
        }
    }
    if (params_.mistakeRate > 0 && rng_.chance(params_.mistakeRate)) {
        move = core::kDirs[static_cast<std::size_t>(rng_.below(4))];
    } else if (move != Dir::None && !safeMove(w, self, move, kSafeHorizon)) {
        // Never step into an approaching ball's path: stand, or take any safe move if standing
        // is not safe either.
        move = Dir::None;
        if (core::inBallPath(w, self, me.pos, kSafeHorizon)) {
            for (Dir alt : core::kDirs) {
                if (safeMove(w, self, alt, kSafeHorizon)) {
                    move = alt;
                    break;
                }
            }
        }
    }
    return move;
}

core::Command FsmController::decide(const core::World& w, int self) {
    core::Command c;
    c.move = chooseMove(w, self);
    c.throwDir = throwFor(w, self, c.move);
    return c;
}

std::optional<Dir> FsmController::aimMove(const core::World& w, int self) const {
    const auto& me = w.chars[static_cast<std::size_t>(self)];
    const Dir aim = aimFrom(w, self, me.pos, params_.throwRange);
    const int reaction = lastReaction_ >= 0 ? lastReaction_ : params_.reactionTicks;
    if (aim != Dir::None && me.cooldown == 0 && chanceTicks_ + 1 > reaction) {
        return me.facing == aim ? Dir::None : aim;
    }
    return std::nullopt;
}

Dir FsmController::throwFor(const core::World& w, int self, Dir move) {
    return throwFor(w, self, move, params_.reactionTicks);
}

Dir FsmController::throwFor(const core::World& w, int self, Dir move, int reaction, int memory) {
    const auto& me = w.chars[static_cast<std::size_t>(self)];
    lastReaction_ = reaction;
    // Seeing a chance: the opponent in line from where self stands, whichever way it faces.
    const bool inSight = aimFrom(w, self, me.pos, params_.throwRange) != Dir::None;
    if (inSight) {
        ++chanceTicks_;
        unseenTicks_ = 0;
    } else if (chanceTicks_ > 0 && ++unseenTicks_ <= memory) {
        // remembered: the count waits for the chance to come back
    } else {
        chanceTicks_ = 0;
        unseenTicks_ = 0;
    }
    if (me.cooldown > 0 || chanceTicks_ <= reaction) {
        return Dir::None;
    }
    // The keyboard's rule: the throw goes where self faces after this tick's move; the ball
    // starts from where the move lands.
    const Dir facing = control::ScriptCommand{move, Dir::None, true}.resolve(me.facing).throwDir;
    const core::Vec2 from = core::canMove(w, self, move) ? core::stepFrom(me.pos, move) : me.pos;
    const Dir aim = aimFrom(w, self, from, params_.throwRange);
    if (aim != Dir::None && aim == facing && rng_.chance(params_.throwProbability)) {
        return aim;
    }
    return Dir::None;
}

} // namespace dodge::control
