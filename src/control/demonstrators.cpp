// Scripted demonstrator styles: sidestepper, kiter, charger, lefty, sniper, brawler, wallrunner.
#include "dodge/control/demonstrators.hpp"

#include "dodge/control/keyboard_model.hpp"
#include "dodge/control/navigate.hpp"
#include "dodge/control/simple_controllers.hpp"
#include "dodge/core/query.hpp"

#include <algorithm>
#include <array>
#include <cstdlib>
#include <utility>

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

/** Any clear line counts for the sniper, whose balls fly to the wall anyway. */
constexpr int kAnyRange = 1 << 20;

/**
 * When ready to throw and in line with the opponent but facing elsewhere, the step toward it (it
 * turns the character, keeps the line and the ball goes that way), else `move` unchanged.
 */
Dir turnToThrow(const core::World& w, int self, Dir move, int range) {
    if (me(w, self).cooldown > 0 || facingThrow(w, self, move, range) != Dir::None) {
        return move;
    }
    const Dir aim = aimFrom(w, self, me(w, self).pos, range);
    if (aim == Dir::None) {
        return move;
    }
    // Adjacent to the opponent the step is refused but still turns the character.
    if (!core::canMove(w, self, aim) || safeMove(w, self, aim, kHorizon)) {
        return aim;
    }
    return move;
}

core::Command facingCommand(const core::World& w, int self, Dir move, int range) {
    return {move, facingThrow(w, self, move, range)};
}

/** The direction of the nearest outer wall (ties: N, E, S, W order). */
Dir towardNearestWall(const core::Arena& a, core::Vec2 p) {
    const std::array<int, 4> gap{p.y, a.width() - 1 - p.x, a.height() - 1 - p.y, p.x};
    std::size_t best = 0;
    for (std::size_t i = 1; i < gap.size(); ++i) {
        if (gap[i] < gap[best]) {
            best = i;
        }
    }
    return core::kDirs[best];
}

} // namespace

Dir facingThrow(const core::World& w, int self, Dir move, int range) {
    const core::Character& c = me(w, self);
    if (c.cooldown > 0) {
        return Dir::None;
    }
    const core::Vec2 from = core::canMove(w, self, move) ? core::stepFrom(c.pos, move) : c.pos;
    const Dir facing = move != Dir::None ? move : c.facing;
    const Dir aim = aimFrom(w, self, from, range);
    return aim == facing ? aim : Dir::None;
}

bool besideWall(const core::Arena& arena, core::Vec2 p) {
    for (Dir d : core::kDirs) {
        if (!arena.free(core::stepFrom(p, d))) {
            return true;
        }
    }
    return false;
}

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
    } else if (d < range_ - 3) {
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

core::Command Lefty::decide(const core::World& w, int self) {
    const core::Threat t = core::nearestThreat(w, self, 8, 0);
    if (t.found) {
        // Its own left as seen facing the ball: the ball comes from opposite(t.dir).
        const Dir left = core::turnLeft(core::opposite(t.dir));
        const Dir side = rng_.chance(leftShare_) ? left : core::opposite(left);
        return facingCommand(w, self, escape(w, self, side), kThrowRange);
    }
    const core::Vec2 p = me(w, self).pos;
    const core::Vec2 o = them(w, self).pos;
    const int d = core::manhattan(p, o);
    Dir move = Dir::None;
    if (d > range_ + 2) {
        move = stepToward(w, self, o, rng_);
    } else if (d < range_ - 3) {
        move = stepAway(w, self, o, rng_);
    } else if (rng_.chance(0.7)) {
        // Strafe: sideways to the opponent, keeping the sense until blocked or on a whim.
        const Dir toward = core::dominantDir(p, o);
        Dir side = strafeLeft_ ? core::turnLeft(toward) : core::turnRight(toward);
        if (rng_.chance(0.1) || !core::canMove(w, self, side)) {
            strafeLeft_ = !strafeLeft_;
            side = core::opposite(side);
        }
        move = side;
    }
    move = turnToThrow(w, self, move, kThrowRange);
    return facingCommand(w, self, guard(w, self, move), kThrowRange);
}

namespace {

/** A flight step: the legal, safe move that ends furthest from `o`, corners counting against it,
 *  or None when standing is as good. */
Dir flee(const core::World& w, int self, core::Vec2 o) {
    const core::Arena& a = w.arena;
    const auto score = [&](core::Vec2 q) {
        const int gapX = std::min(q.x, a.width() - 1 - q.x);
        const int gapY = std::min(q.y, a.height() - 1 - q.y);
        return 2 * core::manhattan(q, o) + std::min(gapX, gapY);
    };
    Dir best = Dir::None;
    int bestScore = score(me(w, self).pos);
    for (Dir d : core::kDirs) {
        if (!safeMove(w, self, d, kHorizon)) {
            continue;
        }
        const int sc = score(core::stepFrom(me(w, self).pos, d));
        if (sc > bestScore) {
            best = d;
            bestScore = sc;
        }
    }
    return best;
}

} // namespace

core::Command Sniper::decide(const core::World& w, int self) {
    const core::Threat t = core::nearestThreat(w, self, 8, 0);
    if (t.found) {
        const Dir side = rng_.chance(0.5) ? core::turnLeft(t.dir) : core::turnRight(t.dir);
        return facingCommand(w, self, escape(w, self, side), kAnyRange);
    }
    const core::Character& c = me(w, self);
    const core::Vec2 p = c.pos;
    const core::Vec2 o = them(w, self).pos;
    const int d = core::manhattan(p, o);
    Dir move = Dir::None;
    const Dir aim = aimFrom(w, self, p, kAnyRange);
    if (c.cooldown == 0 && aim != Dir::None) {
        move = turnToThrow(w, self, Dir::None, kAnyRange); // stands when it already faces it
    } else if (d < range_ - 1) {
        move = flee(w, self, o);
    } else if (d > range_ + 3) {
        move = stepToward(w, self, o, rng_);
    } else if (aim == Dir::None && c.cooldown <= 1 && rng_.chance(0.2)) {
        // Get a line: close the smaller gap (the larger one is the range it keeps).
        const int dx = o.x - p.x;
        const int dy = o.y - p.y;
        if (dx != 0 && (std::abs(dx) <= std::abs(dy) || dy == 0)) {
            move = dx > 0 ? Dir::E : Dir::W;
        } else if (dy != 0) {
            move = dy > 0 ? Dir::S : Dir::N;
        }
        if (!core::canMove(w, self, move)) {
            move = Dir::None;
        }
    }
    return facingCommand(w, self, guard(w, self, move), kAnyRange);
}

core::Command Brawler::decide(const core::World& w, int self) {
    const core::Threat t = core::nearestThreat(w, self, 8, 0);
    bool noticed = false;
    if (t.found) {
        const int id = w.balls[static_cast<std::size_t>(t.ball)].id;
        seenTicks_ = id == seenBall_ ? seenTicks_ + 1 : 1;
        seenBall_ = id;
        noticed = seenTicks_ > delay_;
    } else {
        seenBall_ = -1;
        seenTicks_ = 0;
    }
    if (noticed) {
        const Dir side = rng_.chance(0.5) ? core::turnLeft(t.dir) : core::turnRight(t.dir);
        return facingCommand(w, self, escape(w, self, side), kThrowRange);
    }
    const core::Vec2 p = me(w, self).pos;
    const core::Vec2 o = them(w, self).pos;
    const int d = core::manhattan(p, o);
    Dir move = Dir::None;
    if (d > range_ + 1) {
        move = stepToward(w, self, o, rng_);
    } else if (d < range_ - 3) {
        move = stepAway(w, self, o, rng_);
    } else {
        // Counter-clockwise as drawn (north up): seen from the opponent its bearing goes
        // N, W, S, E, i.e. it steps to the right of the direction pointing at the opponent.
        const Dir toward = core::dominantDir(p, o);
        const Dir side = core::turnRight(toward);
        if (core::canMove(w, self, side)) {
            move = side;
            const int after = core::manhattan(core::stepFrom(p, side), o);
            if (after < range_ - 1 && core::canMove(w, self, core::opposite(toward))) {
                move = core::opposite(toward);
            } else if (after > range_ + 1 && core::canMove(w, self, toward)) {
                move = toward;
            }
        } else {
            // Blocked: edge round the obstacle by stepping in or out, whichever is open.
            move = core::canMove(w, self, toward) && d > range_ ? toward : core::opposite(toward);
        }
    }
    move = turnToThrow(w, self, move, kThrowRange);
    // It looks where it steps but not at what is coming at it: no escape from a ball on its
    // line before it notices (no guard()).
    if (move != Dir::None && !safeMove(w, self, move, kHorizon)) {
        move = Dir::None;
    }
    return facingCommand(w, self, move, kThrowRange);
}

core::Command Wallrunner::decide(const core::World& w, int self) {
    const core::Arena& a = w.arena;
    const core::Vec2 p = me(w, self).pos;
    const core::Vec2 o = them(w, self).pos;
    ++sinceReverse_;
    const core::Threat t = core::nearestThreat(w, self, 8, 0);
    if (t.found) {
        std::array<Dir, 2> sides{core::turnLeft(t.dir), core::turnRight(t.dir)};
        if (rng_.chance(0.5)) {
            std::swap(sides[0], sides[1]);
        }
        for (Dir s : sides) { // the side that keeps it by a wall first
            if (safeMove(w, self, s, kHorizon) && besideWall(a, core::stepFrom(p, s))) {
                return facingCommand(w, self, s, kThrowRange);
            }
        }
        return facingCommand(w, self, escape(w, self, sides[0]), kThrowRange);
    }
    Dir move = Dir::None;
    if (!besideWall(a, p)) {
        move = towardNearestWall(a, p);
        if (!core::canMove(w, self, move)) {
            move = stepAway(w, self, o, rng_);
        }
    } else {
        // Wall follower: keep the wall on the chosen hand.
        const auto follow = [&] {
            const Dir h = heading_;
            const Dir r = rightHand_ ? core::turnRight(h) : core::turnLeft(h);
            const Dir l = core::opposite(r);
            const core::Vec2 behindSide = core::stepFrom(core::stepFrom(p, r), core::opposite(h));
            if (a.free(core::stepFrom(p, r)) && !a.free(behindSide)) {
                return r; // round a convex corner
            }
            if (a.free(core::stepFrom(p, h))) {
                return h;
            }
            if (a.free(core::stepFrom(p, l))) {
                return l;
            }
            return core::opposite(h);
        };
        move = follow();
        const core::Vec2 next = core::stepFrom(p, move);
        const int dNext = core::manhattan(next, o);
        const bool blocked = next == o || (dNext < range_ - 3 && dNext < core::manhattan(p, o));
        if (blocked && sinceReverse_ > 6) {
            rightHand_ = !rightHand_;
            heading_ = core::opposite(heading_);
            sinceReverse_ = 0;
            move = follow();
        }
        heading_ = move;
        if (!core::canMove(w, self, move)) {
            move = Dir::None;
        }
    }
    if (rng_.chance(0.5)) {
        move = turnToThrow(w, self, move, kThrowRange);
    }
    return facingCommand(w, self, guard(w, self, move), kThrowRange);
}

std::vector<std::string_view> demonstratorNames() {
    return {"sidestepper",
            "kiter",
            "charger",
            "random",
            "lefty",
            "sniper",
            "brawler",
            "wallrunner",
            "keyboard"};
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
    if (name == "lefty") {
        return std::make_unique<Lefty>(seed);
    }
    if (name == "sniper") {
        return std::make_unique<Sniper>(seed);
    }
    if (name == "brawler") {
        return std::make_unique<Brawler>(seed);
    }
    if (name == "wallrunner") {
        return std::make_unique<Wallrunner>(seed);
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
