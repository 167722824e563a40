// The tick rule: movement, ball flight, hits, throws, match clock.
#include "dodge/core/world.hpp"

#include <algorithm>

namespace dodge::core {

namespace {

constexpr std::uint64_t kArenaStream = 0xa5e7a;

void recordEnd(TickEvents& ev, const Ball& b, bool hit) {
    if (ev.endedCount < static_cast<int>(ev.ended.size())) {
        ev.ended[static_cast<std::size_t>(ev.endedCount++)] =
            BallEnd{b.owner, b.id, hit, hit ? 0 : b.closest};
    }
}

void resetPositions(World& w) {
    for (int who = 0; who < 2; ++who) {
        Character& c = w.chars[static_cast<std::size_t>(who)];
        c.pos = spawnPoint(w.arena, who);
        c.facing = who == kPlayer ? Dir::E : Dir::W;
        c.cooldown = 0;
        c.score = 0;
        c.hit = false;
    }
    w.balls.clear();
    w.matchTick = 0;
    w.matchOver = false;
    w.winner = -1;
}

/** Fly ball b one cell; returns false when its flight ended (hit or blocked). */
bool advanceOneCell(World& w, Ball& b, TickEvents& ev) {
    const Vec2 next = stepFrom(b.pos, b.dir);
    if (!w.arena.free(next)) {
        recordEnd(ev, b, false);
        return false;
    }
    b.pos = next;
    const int target = other(b.owner);
    Character& t = w.chars[static_cast<std::size_t>(target)];
    if (b.pos == t.pos) {
        ++w.chars[static_cast<std::size_t>(b.owner)].score;
        ++ev.hitsTaken[static_cast<std::size_t>(target)];
        t.hit = true;
        recordEnd(ev, b, true);
        return false;
    }
    const int d = manhattan(b.pos, t.pos);
    if (d < b.closest) {
        b.closest = d;
    }
    return true;
}

} // namespace

Vec2 spawnPoint(const Arena& arena, int who) {
    const int y = arena.height() / 2;
    const int margin = arena.width() >= 8 ? 2 : 0;
    return who == kPlayer ? Vec2{margin, y} : Vec2{arena.width() - 1 - margin, y};
}

World makeWorld(const GameConfig& config) {
    World w;
    w.config = config;
    // Inputs are validated where they enter (flags, scripts, saves); clamp here so the fixed
    // event arrays can never overflow whatever a caller passes.
    if (w.config.maxBallsPerSide > kMaxBallsPerSide) {
        w.config.maxBallsPerSide = kMaxBallsPerSide;
    }
    w.arena = Arena(config.width, config.height);
    Rng layout(deriveSeed(config.seed, kArenaStream));
    placeObstacles(w.arena, config.obstacles, layout);
    w.rng = Rng(config.seed);
    w.balls.reserve(static_cast<std::size_t>(2 * config.maxBallsPerSide + 2));
    resetPositions(w);
    return w;
}

void startNextMatch(World& world) {
    resetPositions(world);
    ++world.match;
}

TickEvents step(World& w, const std::array<Command, 2>& cmd) {
    TickEvents ev;
    if (w.matchOver) {
        return ev;
    }
    for (Character& c : w.chars) {
        c.hit = false;
    }
    // (1) Simultaneous moves. A target is refused when it is not free, when both want the same
    // cell, when they would swap, or when it is the other's cell and the other stays put.
    std::array<Vec2, 2> from{w.chars[0].pos, w.chars[1].pos};
    std::array<Vec2, 2> to = from;
    for (std::size_t i = 0; i < 2; ++i) {
        const Dir d = cmd[i].move;
        if (d != Dir::None) {
            w.chars[i].facing = d;
            const Vec2 t = stepFrom(from[i], d);
            if (w.arena.free(t)) {
                to[i] = t;
            }
        }
    }
    if (to[0] == to[1] || (to[0] == from[1] && to[1] == from[0])) {
        to = from;
    } else {
        for (std::size_t i = 0; i < 2; ++i) {
            if (to[i] == from[1 - i] && to[1 - i] == from[1 - i]) {
                to[i] = from[i];
            }
        }
    }
    for (std::size_t i = 0; i < 2; ++i) {
        ev.moved[i] = !(to[i] == from[i]);
        w.chars[i].pos = to[i];
    }

    // (2) + (3) Live balls: a ball the target walked into hits; the others fly on.
    std::size_t keep = 0;
    for (std::size_t i = 0; i < w.balls.size(); ++i) {
        Ball b = w.balls[i];
        bool alive = true;
        const int target = other(b.owner);
        if (b.pos == w.chars[static_cast<std::size_t>(target)].pos) {
            ++w.chars[static_cast<std::size_t>(b.owner)].score;
            ++ev.hitsTaken[static_cast<std::size_t>(target)];
            w.chars[static_cast<std::size_t>(target)].hit = true;
            recordEnd(ev, b, true);
            alive = false;
        }
        for (int s = 0; alive && s < w.config.ballSpeed; ++s) {
            alive = advanceOneCell(w, b, ev);
        }
        if (alive) {
            w.balls[keep++] = b;
        }
    }
    w.balls.resize(keep);

    // (4) Throws.
    for (std::size_t i = 0; i < 2; ++i) {
        Character& c = w.chars[i];
        const Dir d = cmd[i].throwDir;
        if (d == Dir::None || c.cooldown > 0) {
            continue;
        }
        int inFlight = 0;
        for (const Ball& b : w.balls) {
            inFlight += b.owner == static_cast<int>(i) ? 1 : 0;
        }
        if (inFlight >= std::min(w.config.maxBallsPerSide, kMaxBallsPerSide)) {
            continue;
        }
        c.cooldown = w.config.throwCooldown;
        ev.threw[i] = true;
        Ball b{c.pos, d, static_cast<int>(i), w.nextBallId++, manhattan(c.pos, w.chars[1 - i].pos)};
        bool alive = true;
        for (int s = 0; alive && s < w.config.ballSpeed; ++s) {
            alive = advanceOneCell(w, b, ev);
        }
        if (alive) {
            w.balls.push_back(b);
        }
    }

    // (5) Clocks and the end of the match.
    for (Character& c : w.chars) {
        if (c.cooldown > 0) {
            --c.cooldown;
        }
    }
    ++w.tick;
    ++w.matchTick;
    const int limit = w.config.scoreLimit;
    const bool scoreEnd = limit > 0 && (w.chars[0].score >= limit || w.chars[1].score >= limit);
    const bool timeEnd = w.config.timeLimit > 0 && w.matchTick >= w.config.timeLimit;
    if (scoreEnd || timeEnd) {
        w.matchOver = true;
        const int a = w.chars[0].score;
        const int b = w.chars[1].score;
        w.winner = a > b ? kPlayer : (b > a ? kNpc : -1);
        ev.matchOver = true;
        ev.winner = w.winner;
    }
    return ev;
}

} // namespace dodge::core
