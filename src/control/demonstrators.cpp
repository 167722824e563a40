// Scripted demonstrator styles: sidestepper, kiter, charger, lefty, sniper, brawler, wallrunner,
// keeperN.
#include "dodge/control/demonstrators.hpp"

#include "dodge/control/keyboard_model.hpp"
#include "dodge/control/navigate.hpp"
#include "dodge/control/simple_controllers.hpp"
#include "dodge/core/query.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cstdlib>
#include <fmt/format.h>
#include <fmt/ranges.h>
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

// --- Keeper: a whole game at a chosen distance (issue 16)
// -----------------------------------------

namespace {

constexpr std::string_view kKeeperPrefix = "keeper";

/** Free cells from `p` in direction `d` before a wall or an obstacle. */
int freeRun(const core::Arena& a, core::Vec2 p, Dir d) {
    int n = 0;
    for (core::Vec2 q = core::stepFrom(p, d); a.free(q); q = core::stepFrom(q, d)) {
        ++n;
    }
    return n;
}

} // namespace

std::optional<int> keeperCells(std::string_view name) {
    if (!name.starts_with(kKeeperPrefix)) {
        return std::nullopt;
    }
    const std::string_view digits = name.substr(kKeeperPrefix.size());
    if (digits.empty() || digits.front() == '0' ||
        !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; })) {
        return std::nullopt;
    }
    int n = 0;
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), n);
    if (ec != std::errc{} || end != digits.data() + digits.size() || n < Keeper::kMinCells ||
        n > Keeper::kMaxCells) {
        return std::nullopt;
    }
    return n;
}

Keeper::Keeper(int cells, std::uint64_t seed)
    : rng_(seed), cells_(std::clamp(cells, kMinCells, kMaxCells)) {
    name_ = std::string{kKeeperPrefix};
    name_ += std::to_string(cells_);
}

int Keeper::throwRange() const {
    return std::max(kThrowRange, cells_ + 2);
}

/**
 * A step that gains distance from the opponent: of the safe ones, the one that ends furthest
 * from it with the most room to the walls (flee's score), ties at random. When none gains (a
 * corner or a wall with the opponent in front), it slides along the wall: the safe direction that
 * passes the opponent furthest off (then the longer free run), kept while it can move, turning
 * along the next wall when blocked, until the slide's own step gains distance again (it is past
 * the opponent). A step back the way it slides does not end the slide, else it would step back
 * into the corner it left and be stuck there.
 */
Dir Keeper::retreat(const core::World& w, int self) {
    const core::Arena& a = w.arena;
    const core::Vec2 p = me(w, self).pos;
    const core::Vec2 o = them(w, self).pos;
    const int d = core::manhattan(p, o);
    const auto score = [&](core::Vec2 q) {
        const int gapX = std::min(q.x, a.width() - 1 - q.x);
        const int gapY = std::min(q.y, a.height() - 1 - q.y);
        return 2 * core::manhattan(q, o) + std::min(gapX, gapY);
    };
    if (slide_ != Dir::None) {
        ++slideTicks_;
        if (!core::canMove(w, self, slide_)) {
            // Round the corner: the perpendicular that is open, the one away from the opponent
            // first.
            std::array<Dir, 2> turns{core::turnLeft(slide_), core::turnRight(slide_)};
            const auto away = [&](Dir t) { return core::manhattan(core::stepFrom(p, t), o); };
            if (away(turns[1]) > away(turns[0])) {
                std::swap(turns[0], turns[1]);
            }
            slide_ = core::canMove(w, self, turns[0])   ? turns[0]
                     : core::canMove(w, self, turns[1]) ? turns[1]
                                                        : Dir::None;
        }
        const int limit = 2 * (a.width() + a.height());
        if (slide_ == Dir::None || slideTicks_ > limit ||
            core::manhattan(core::stepFrom(p, slide_), o) > d) {
            slide_ = Dir::None; // past the opponent (or boxed in, or sliding too long)
        } else {
            return slide_;
        }
    }
    std::array<Dir, 4> gain{};
    std::size_t gains = 0;
    int best = 0;
    for (Dir m : core::kDirs) {
        if (!safeMove(w, self, m, kHorizon)) {
            continue;
        }
        const core::Vec2 q = core::stepFrom(p, m);
        if (core::manhattan(q, o) <= d) {
            continue;
        }
        const int sc = score(q);
        if (gains == 0 || sc > best) {
            gains = 0;
            best = sc;
        }
        if (sc == best) {
            gain[gains++] = m;
        }
    }
    if (gains > 0) {
        return gain[static_cast<std::size_t>(rng_.below(static_cast<int>(gains)))];
    }
    // Cornered: slide along the wall, passing the opponent as far off as it can.
    Dir pick = Dir::None;
    int pickScore = 0;
    int ties = 0;
    for (Dir m : core::kDirs) {
        if (!safeMove(w, self, m, kHorizon)) {
            continue;
        }
        const int offset = core::isVertical(m) ? std::abs(o.x - p.x) : std::abs(o.y - p.y);
        const int sc = 100 * offset + std::min(freeRun(a, p, m), 99);
        if (pick == Dir::None || sc > pickScore) {
            pick = m;
            pickScore = sc;
            ties = 1;
        } else if (sc == pickScore && rng_.below(++ties) == 0) {
            pick = m;
        }
    }
    slide_ = pick;
    slideTicks_ = 0;
    return pick;
}

/**
 * In the band (distance cells - 1 .. cells + 1): stands now and then; steers to the middle of
 * the band (mostly backing off below it or when the opponent just came closer, half the time
 * stepping in above it when the opponent is not coming); else lines up for a throw when its
 * cooldown is nearly over (closing the smaller gap), strafes sideways to the opponent (the sense
 * kept until blocked or on a whim) or steps at random. A step that would leave the band is
 * replaced by a random one that stays in it.
 */
Dir Keeper::inBand(const core::World& w, int self) {
    const core::Character& c = me(w, self);
    const core::Vec2 p = c.pos;
    const core::Vec2 o = them(w, self).pos;
    const auto stays = [&](Dir m) {
        return core::canMove(w, self, m) &&
               std::abs(core::manhattan(core::stepFrom(p, m), o) - cells_) <= 1;
    };
    const double r = rng_.uniform();
    if (r < 0.15) {
        return Dir::None;
    }
    Dir want = Dir::None;
    const int d = core::manhattan(p, o);
    // Steering to the middle of the band answers the opponent's last step: back off when it
    // came closer (or below the middle), step in when it went away (or above the middle and it
    // is not coming anyway).
    const int came = closing(w, self);
    if ((d < cells_ || (d == cells_ && came > 0)) && rng_.chance(0.7)) {
        want = retreat(w, self);
    } else if (((d > cells_ && came <= 0) || (d == cells_ && came < 0)) && rng_.chance(0.5)) {
        want = stepToward(w, self, o, rng_);
    } else if (r < 0.4 && c.cooldown <= 2 && aimFrom(w, self, p, throwRange()) == Dir::None) {
        const int dx = o.x - p.x;
        const int dy = o.y - p.y;
        if (dx != 0 && (std::abs(dx) <= std::abs(dy) || dy == 0)) {
            want = dx > 0 ? Dir::E : Dir::W;
        } else if (dy != 0) {
            want = dy > 0 ? Dir::S : Dir::N;
        }
    } else if (r < 0.85) {
        const Dir toward = core::dominantDir(p, o);
        Dir side = strafeLeft_ ? core::turnLeft(toward) : core::turnRight(toward);
        if (rng_.chance(0.1) || !stays(side)) {
            strafeLeft_ = !strafeLeft_;
            side = core::opposite(side);
        }
        want = side;
    } else {
        want = core::kDirs[static_cast<std::size_t>(rng_.below(4))];
    }
    if (want != Dir::None && stays(want)) {
        return want;
    }
    std::array<Dir, 4> ok{};
    std::size_t n = 0;
    for (Dir m : core::kDirs) {
        if (stays(m)) {
            ok[n++] = m;
        }
    }
    return n == 0 ? Dir::None : ok[static_cast<std::size_t>(rng_.below(static_cast<int>(n)))];
}

int Keeper::closing(const core::World& w, int self) const {
    if (lastOpponent_.x < 0) {
        return 0;
    }
    const core::Vec2 p = me(w, self).pos;
    return core::manhattan(p, lastOpponent_) - core::manhattan(p, them(w, self).pos);
}

core::Command Keeper::decide(const core::World& w, int self) {
    const core::Vec2 p = me(w, self).pos;
    const core::Vec2 o = them(w, self).pos;
    const int d = core::manhattan(p, o);
    const int range = throwRange();
    struct Remember { // the opponent's cell, for the next tick's inBand
        core::Vec2& last;
        core::Vec2 now;
        ~Remember() { last = now; }
    } remember{lastOpponent_, o};
    const core::Threat t = core::nearestThreat(w, self, 8, 0);
    if (t.found) {
        // Either side, but most often the one that lands nearer its distance.
        Dir first = rng_.chance(0.5) ? core::turnLeft(t.dir) : core::turnRight(t.dir);
        const auto miss = [&](Dir s) {
            return std::abs(core::manhattan(core::stepFrom(p, s), o) - cells_);
        };
        if (miss(core::opposite(first)) < miss(first) && rng_.chance(0.75)) {
            first = core::opposite(first);
        }
        return facingCommand(w, self, escape(w, self, first), range);
    }
    Dir move = Dir::None;
    if (d > cells_ + 1) {
        slide_ = Dir::None;
        // Approach, but mostly wait while the opponent is coming anyway.
        move = closing(w, self) > 0 && rng_.chance(0.7) ? Dir::None : stepToward(w, self, o, rng_);
    } else if (d < cells_ - 1) {
        move = retreat(w, self);
    } else {
        slide_ = Dir::None;
        move = inBand(w, self);
    }
    // Turn to the opponent for a throw when in line: mostly in or beyond the band, now and then
    // while backing off (the step toward it costs a cell).
    if (rng_.chance(d >= cells_ - 1 ? 0.8 : 0.35)) {
        move = turnToThrow(w, self, move, range);
    }
    return facingCommand(w, self, guard(w, self, move), range);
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
    if (const std::optional<int> cells = keeperCells(name)) { // issue 16's distances
        return std::make_unique<Keeper>(*cells, seed);
    }
    return nullptr;
}

std::string demonstratorNamesText() {
    return fmt::format("{}, keeperN (N = {}..{})",
                       fmt::join(demonstratorNames(), ", "),
                       Keeper::kMinCells,
                       Keeper::kMaxCells);
}

bool isDemonstratorName(std::string_view name) {
    const auto names = demonstratorNames();
    return std::find(names.begin(), names.end(), name) != names.end() ||
           keeperCells(name).has_value();
}

} // namespace dodge::control
