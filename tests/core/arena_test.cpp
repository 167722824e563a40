// Arena and obstacles: seeded layouts, connected free space, free spawns, tiny arenas.
#include "dodge/core/arena.hpp"
#include "dodge/core/world.hpp"
#include "support/board.hpp"

#include <doctest/doctest.h>
#include <set>
#include <vector>

namespace {

using dodge::core::Arena;
using dodge::core::GameConfig;
using dodge::core::kNpc;
using dodge::core::kPlayer;
using dodge::core::Vec2;
using dodge::core::World;
using dodge::test::render;

/** Our own flood fill, so the test does not trust Arena::connected(). */
int reachableFrom(const Arena& a, Vec2 start) {
    if (!a.free(start)) {
        return 0;
    }
    std::vector<char> seen(static_cast<std::size_t>(a.cellCount()), 0);
    std::vector<Vec2> todo{start};
    seen[static_cast<std::size_t>(a.cellIndex(start))] = 1;
    int n = 0;
    while (!todo.empty()) {
        const Vec2 p = todo.back();
        todo.pop_back();
        ++n;
        for (const Vec2 d : {Vec2{1, 0}, Vec2{-1, 0}, Vec2{0, 1}, Vec2{0, -1}}) {
            const Vec2 q = p + d;
            if (a.free(q) && seen[static_cast<std::size_t>(a.cellIndex(q))] == 0) {
                seen[static_cast<std::size_t>(a.cellIndex(q))] = 1;
                todo.push_back(q);
            }
        }
    }
    return n;
}

int obstacleCells(const Arena& a) {
    return a.cellCount() - a.freeCount();
}

GameConfig layout(std::uint64_t seed, int w = 25, int h = 15, int obstacles = 6) {
    GameConfig c;
    c.seed = seed;
    c.width = w;
    c.height = h;
    c.obstacles = obstacles;
    return c;
}

} // namespace

TEST_CASE("core: Arena basics: inside, free, obstacle, connected") {
    Arena a(4, 3);
    CHECK(a.cellCount() == 12);
    CHECK(a.freeCount() == 12);
    CHECK(a.inside({0, 0}));
    CHECK(a.inside({3, 2}));
    CHECK_FALSE(a.inside({4, 0}));
    CHECK_FALSE(a.inside({0, -1}));
    CHECK_FALSE(a.free({-1, 1}));
    CHECK_FALSE(a.obstacle({-1, 1})); // a wall is not an obstacle
    a.setObstacle({1, 1}, true);
    CHECK(a.obstacle({1, 1}));
    CHECK_FALSE(a.free({1, 1}));
    CHECK(a.freeCount() == 11);
    CHECK(a.connected());
    // A full column of obstacles cuts the arena in two.
    a.setObstacle({1, 0}, true);
    a.setObstacle({1, 2}, true);
    CHECK_FALSE(a.connected());
    a.setObstacle({1, 2}, false);
    CHECK(a.connected());
    CHECK(a.cellAt(a.cellIndex({3, 2})) == Vec2{3, 2});
}

TEST_CASE("core: obstacle layouts are seeded: same seed same layout, other seeds differ") {
    std::set<std::vector<bool>> layouts;
    for (std::uint64_t seed = 1; seed <= 40; ++seed) {
        CAPTURE(seed);
        const World a = dodge::core::makeWorld(layout(seed));
        const World b = dodge::core::makeWorld(layout(seed));
        REQUIRE(a.arena == b.arena);
        CHECK(obstacleCells(a.arena) > 0);
        std::vector<bool> cells;
        for (int i = 0; i < a.arena.cellCount(); ++i) {
            cells.push_back(a.arena.obstacle(a.arena.cellAt(i)));
        }
        layouts.insert(cells);
    }
    // Forty seeds, forty layouts (a collision is possible in principle, but not many).
    CHECK(layouts.size() >= 38);
    // The layout depends on the seed only, not on the rules.
    GameConfig c = layout(7);
    GameConfig d = c;
    d.ballSpeed = 5;
    d.throwCooldown = 1;
    d.scoreLimit = 3;
    CHECK(dodge::core::makeWorld(c).arena == dodge::core::makeWorld(d).arena);
}

TEST_CASE("core: obstacles keep the free space connected and the spawns clear") {
    const struct {
        int w, h, obstacles;
    } sizes[] = {{25, 15, 6},
                 {25, 15, 30},
                 {25, 15, 200},
                 {8, 6, 20},
                 {40, 20, 60},
                 {12, 30, 40},
                 {9, 9, 100}};
    for (const auto& s : sizes) {
        for (std::uint64_t seed = 0; seed < 60; ++seed) {
            const World w = dodge::core::makeWorld(layout(seed, s.w, s.h, s.obstacles));
            CAPTURE(s.w);
            CAPTURE(s.h);
            CAPTURE(s.obstacles);
            CAPTURE(seed);
            INFO(render(w));
            const Vec2 spawn = dodge::core::spawnPoint(w.arena, kPlayer);
            REQUIRE(reachableFrom(w.arena, spawn) == w.arena.freeCount());
            REQUIRE(w.arena.connected());
            for (int who = 0; who < 2; ++who) {
                const Vec2 sp = dodge::core::spawnPoint(w.arena, who);
                CHECK(w.chars[static_cast<std::size_t>(who)].pos == sp);
                for (int dy = -2; dy <= 2; ++dy) {
                    for (int dx = -2; dx <= 2; ++dx) {
                        const Vec2 q{sp.x + dx, sp.y + dy};
                        if (w.arena.inside(q)) {
                            REQUIRE_MESSAGE(!w.arena.obstacle(q),
                                            "obstacle at " << q.x << "," << q.y);
                        }
                    }
                }
            }
            // Each block is at most 2x2: never more cells than 4 per block.
            CHECK(obstacleCells(w.arena) <= 4 * s.obstacles);
        }
    }
}

TEST_CASE("core: obstacles=0 gives an open arena") {
    for (std::uint64_t seed = 0; seed < 20; ++seed) {
        const World w = dodge::core::makeWorld(layout(seed, 25, 15, 0));
        CHECK(w.arena.freeCount() == w.arena.cellCount());
    }
}

TEST_CASE("core: spawn points: on the middle row, facing each other, inside tiny arenas") {
    const World w = dodge::core::makeWorld(layout(1, 25, 15, 0));
    CHECK(w.chars[kPlayer].pos == Vec2{2, 7});
    CHECK(w.chars[kNpc].pos == Vec2{22, 7});
    CHECK(w.chars[kPlayer].facing == dodge::core::Dir::E);
    CHECK(w.chars[kNpc].facing == dodge::core::Dir::W);
    for (int width = 2; width <= 12; ++width) {
        for (int height = 1; height <= 4; ++height) {
            const Arena a(width, height);
            const Vec2 p = dodge::core::spawnPoint(a, kPlayer);
            const Vec2 n = dodge::core::spawnPoint(a, kNpc);
            CAPTURE(width);
            CAPTURE(height);
            CHECK(a.inside(p));
            CHECK(a.inside(n));
            CHECK_FALSE(p == n);
            CHECK(p.x < n.x);
        }
    }
}

TEST_CASE("core: tiny arenas with many obstacles do not hang and stay playable") {
    // Ask for far more blocks than fit: placement gives up per block after bounded tries.
    for (int width = 3; width <= 9; ++width) {
        for (int height = 1; height <= 7; ++height) {
            for (std::uint64_t seed = 0; seed < 3; ++seed) {
                const World w = dodge::core::makeWorld(layout(seed, width, height, 2000));
                CAPTURE(width);
                CAPTURE(height);
                CAPTURE(seed);
                INFO(render(w));
                REQUIRE(w.arena.connected());
                REQUIRE(reachableFrom(w.arena, w.chars[kPlayer].pos) == w.arena.freeCount());
                CHECK(w.arena.free(w.chars[kPlayer].pos));
                CHECK(w.arena.free(w.chars[kNpc].pos));
            }
        }
    }
    // The smallest arenas scripts allow get no obstacle at all.
    for (int height = 1; height <= 3; ++height) {
        const World w = dodge::core::makeWorld(layout(5, 3, height, 10000));
        CHECK(w.arena.freeCount() == w.arena.cellCount());
    }
}
