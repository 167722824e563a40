// Greedy steering, safe-move test and aiming shared by the FSM and the bots.
#include "dodge/control/navigate.hpp"

#include "dodge/core/query.hpp"

#include <cstdlib>

namespace dodge::control {

using core::Dir;
using core::Vec2;

namespace {
const core::Character& me(const core::World& w, int self) {
    return w.chars[static_cast<std::size_t>(self)];
}
} // namespace

Dir stepToward(const core::World& w, int self, Vec2 goal, core::Rng& rng) {
    const Vec2 p = me(w, self).pos;
    const int dx = goal.x - p.x;
    const int dy = goal.y - p.y;
    if (dx == 0 && dy == 0) {
        return Dir::None;
    }
    const Dir hx = dx > 0 ? Dir::E : Dir::W;
    const Dir hy = dy > 0 ? Dir::S : Dir::N;
    Dir first = std::abs(dx) >= std::abs(dy) ? hx : hy;
    Dir second = first == hx ? hy : hx;
    if (dx == 0) {
        second = Dir::None;
    }
    if (dy == 0) {
        second = Dir::None;
    }
    if (core::canMove(w, self, first)) {
        return first;
    }
    if (second != Dir::None && core::canMove(w, self, second)) {
        return second;
    }
    // Both useful axes blocked: step sideways around the obstacle.
    const Dir side = rng.chance(0.5) ? core::turnLeft(first) : core::turnRight(first);
    if (core::canMove(w, self, side)) {
        return side;
    }
    if (core::canMove(w, self, core::opposite(side))) {
        return core::opposite(side);
    }
    return Dir::None;
}

Dir stepAway(const core::World& w, int self, Vec2 from, core::Rng& rng) {
    const Vec2 p = me(w, self).pos;
    const int now = core::manhattan(p, from);
    // Prefer moves that increase the distance; cornered, slide along the wall (distance kept);
    // boxed in, any legal move: standing still in a corner forever helps nobody.
    for (int need = 1; need >= -1; --need) {
        Dir options[4];
        int n = 0;
        for (Dir d : core::kDirs) {
            if (core::canMove(w, self, d) &&
                core::manhattan(core::stepFrom(p, d), from) - now >= need) {
                options[n++] = d;
            }
        }
        if (n > 0) {
            return options[rng.below(n)];
        }
    }
    return Dir::None;
}

bool safeMove(const core::World& w, int self, Dir d, int horizon) {
    if (!core::canMove(w, self, d)) {
        return false;
    }
    return !core::inBallPath(w, self, core::stepFrom(me(w, self).pos, d), horizon);
}

Dir aimAtOpponent(const core::World& w, int self, int range) {
    return aimFrom(w, self, me(w, self).pos, range);
}

Dir aimFrom(const core::World& w, int self, Vec2 a, int range) {
    const Vec2 b = w.chars[static_cast<std::size_t>(core::other(self))].pos;
    if (core::manhattan(a, b) > range || !core::inLine(w.arena, a, b)) {
        return Dir::None;
    }
    return core::dominantDir(a, b);
}

} // namespace dodge::control
