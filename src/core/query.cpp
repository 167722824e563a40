// Shared read-only queries: incoming balls, lines of sight, legal moves.
#include "dodge/core/query.hpp"

#include <algorithm>
#include <cstdlib>

namespace dodge::core {

bool clearLine(const Arena& arena, Vec2 a, Vec2 b) {
    if (a.x != b.x && a.y != b.y) {
        return false;
    }
    const Vec2 d{(b.x > a.x) - (b.x < a.x), (b.y > a.y) - (b.y < a.y)};
    for (Vec2 p = a + d; !(p == b); p = p + d) {
        if (!arena.free(p)) {
            return false;
        }
    }
    return true;
}

bool inLine(const Arena& arena, Vec2 a, Vec2 b) {
    return (a.x == b.x || a.y == b.y) && clearLine(arena, a, b);
}

namespace {

/** Along-flight distance from ball to the target's line and the perpendicular offset. */
bool approach(const Ball& b, Vec2 target, int& along, int& offset) {
    switch (b.dir) {
    case Dir::N:
        along = b.pos.y - target.y;
        offset = b.pos.x - target.x;
        break;
    case Dir::S:
        along = target.y - b.pos.y;
        offset = b.pos.x - target.x;
        break;
    case Dir::E:
        along = target.x - b.pos.x;
        offset = b.pos.y - target.y;
        break;
    case Dir::W:
        along = b.pos.x - target.x;
        offset = b.pos.y - target.y;
        break;
    case Dir::None:
        return false;
    }
    // A ball beside self (along 0, on the next line) still hits a step onto its line.
    return along >= 1 || (along == 0 && offset != 0);
}

Vec2 crossing(const Ball& b, Vec2 target) {
    return isVertical(b.dir) ? Vec2{b.pos.x, target.y} : Vec2{target.x, b.pos.y};
}

} // namespace

Threat nearestThreat(const World& w, int self, int window, int lateral) {
    Threat best;
    const Vec2 me = w.chars[static_cast<std::size_t>(self)].pos;
    const int speed = w.config.ballSpeed > 0 ? w.config.ballSpeed : 1;
    for (std::size_t i = 0; i < w.balls.size(); ++i) {
        const Ball& b = w.balls[i];
        if (b.owner == self) {
            continue;
        }
        int along = 0;
        int offset = 0;
        if (!approach(b, me, along, offset) || along > window || std::abs(offset) > lateral) {
            continue;
        }
        if (!clearLine(w.arena, b.pos, crossing(b, me)) || !w.arena.free(crossing(b, me))) {
            continue;
        }
        const int eta = along == 0 ? 1 : (along + speed - 1) / speed;
        // Most urgent first: sooner, then closer to self's line, then nearer.
        const bool better = !best.found || eta < best.eta ||
                            (eta == best.eta &&
                             (std::abs(offset) < std::abs(best.offset) ||
                              (std::abs(offset) == std::abs(best.offset) && along < best.along)));
        if (better) {
            best = Threat{true, static_cast<int>(i), b.dir, along, offset, eta};
        }
    }
    return best;
}

Threat poisedOpponent(const World& w, int self, int window) {
    const Character& me = w.chars[static_cast<std::size_t>(self)];
    const int them = other(self);
    const Character& op = w.chars[static_cast<std::size_t>(them)];
    if (op.cooldown > 1) {
        return {};
    }
    int inFlight = 0;
    for (const Ball& b : w.balls) {
        inFlight += b.owner == them ? 1 : 0;
    }
    if (inFlight >= std::min(w.config.maxBallsPerSide, kMaxBallsPerSide)) {
        return {};
    }
    const int dx = me.pos.x - op.pos.x;
    const int dy = me.pos.y - op.pos.y;
    // The line closer to the opponent's: horizontal when |dy| <= |dx| (x on ties, as dominantDir).
    const bool horizontal = std::abs(dy) <= std::abs(dx);
    Ball virtualBall;
    virtualBall.pos = op.pos;
    virtualBall.owner = them;
    virtualBall.dir = horizontal ? (dx > 0 ? Dir::E : Dir::W) : (dy > 0 ? Dir::S : Dir::N);
    int along = 0;
    int offset = 0;
    if (!approach(virtualBall, me.pos, along, offset) || along < 1 || along > window ||
        std::abs(offset) > 1) {
        return {};
    }
    const Vec2 cross = crossing(virtualBall, me.pos);
    if (!clearLine(w.arena, op.pos, cross) || !w.arena.free(cross)) {
        return {};
    }
    const int speed = w.config.ballSpeed > 0 ? w.config.ballSpeed : 1;
    return Threat{true, -1, virtualBall.dir, along, offset, (along + speed - 1) / speed};
}

bool throwingChance(const World& w, int self, int range) {
    const Character& me = w.chars[static_cast<std::size_t>(self)];
    if (me.cooldown > 0) {
        return false;
    }
    int inFlight = 0;
    for (const Ball& b : w.balls) {
        inFlight += b.owner == self ? 1 : 0;
    }
    if (inFlight >= std::min(w.config.maxBallsPerSide, kMaxBallsPerSide)) {
        return false;
    }
    const Vec2 them = w.chars[static_cast<std::size_t>(other(self))].pos;
    return manhattan(me.pos, them) <= range && inLine(w.arena, me.pos, them);
}

bool inBallPath(const World& w, int self, Vec2 cell, int horizon) {
    const int reach = horizon * w.config.ballSpeed;
    for (const Ball& b : w.balls) {
        if (b.owner == self) {
            continue;
        }
        int along = 0;
        int offset = 0;
        if (b.pos == cell) {
            return true;
        }
        if (approach(b, cell, along, offset) && offset == 0 && along <= reach &&
            clearLine(w.arena, b.pos, cell)) {
            return true;
        }
    }
    return false;
}

bool canMove(const World& w, int who, Dir d) {
    if (d == Dir::None) {
        return true;
    }
    const Vec2 t = stepFrom(w.chars[static_cast<std::size_t>(who)].pos, d);
    return w.arena.free(t) && !(t == w.chars[static_cast<std::size_t>(other(who))].pos);
}

Dir dominantDir(Vec2 a, Vec2 b) {
    const int dx = b.x - a.x;
    const int dy = b.y - a.y;
    if (dx == 0 && dy == 0) {
        return Dir::None;
    }
    if (std::abs(dx) >= std::abs(dy)) {
        return dx > 0 ? Dir::E : Dir::W;
    }
    return dy > 0 ? Dir::S : Dir::N;
}

} // namespace dodge::core
