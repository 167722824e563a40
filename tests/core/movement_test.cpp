// Movement: one cell per tick, walls and obstacles block, two characters never share a cell.
#include "dodge/core/world.hpp"
#include "support/board.hpp"

#include <doctest/doctest.h>

namespace {

using dodge::core::Dir;
using dodge::core::kNpc;
using dodge::core::kPlayer;
using dodge::core::Vec2;
using dodge::core::World;
using dodge::test::kStand;
using dodge::test::move;
using dodge::test::render;
using dodge::test::step;
using dodge::test::worldFromAscii;

Vec2 pos(const World& w, int who) {
    return w.chars[static_cast<std::size_t>(who)].pos;
}
Dir facing(const World& w, int who) {
    return w.chars[static_cast<std::size_t>(who)].facing;
}

} // namespace

TEST_CASE("core: the ASCII board helper builds the world it draws and renders it back") {
    World w = worldFromAscii({
        "@..#.",
        "..>..",
        "....N",
    });
    CHECK(w.arena.width() == 5);
    CHECK(w.arena.height() == 3);
    CHECK(pos(w, kPlayer) == Vec2{0, 0});
    CHECK(pos(w, kNpc) == Vec2{4, 2});
    CHECK(w.arena.obstacle({3, 0}));
    CHECK(w.arena.freeCount() == 14);
    REQUIRE(w.balls.size() == 1);
    CHECK(w.balls[0].pos == Vec2{2, 1});
    CHECK(w.balls[0].dir == Dir::E);
    CHECK(w.balls[0].owner == kNpc);
    CHECK(w.balls[0].closest == 3);
    const std::string drawn = render(w);
    INFO(drawn);
    CHECK(drawn.find("|@..#.|\n|..>..|\n|....N|\n") != std::string::npos);
    CHECK_THROWS(worldFromAscii({"@..", "..."})); // no NPC
    CHECK_THROWS(worldFromAscii({"@.N", ".."}));  // ragged
    CHECK_THROWS(worldFromAscii({"@.N", ".x."})); // unknown char
}

TEST_CASE("core: a move goes one cell in its direction and turns the character") {
    World w = worldFromAscii({
        ".....",
        "..@..",
        ".....",
        "N....",
    });
    const struct {
        Dir d;
        Vec2 to;
    } cases[] = {{Dir::N, {2, 0}}, {Dir::E, {3, 1}}, {Dir::S, {2, 2}}, {Dir::W, {1, 1}}};
    for (const auto& c : cases) {
        World t = w;
        CAPTURE(dodge::core::dirLetter(c.d));
        const auto ev = step(t, move(c.d));
        INFO(render(t));
        CHECK(pos(t, kPlayer) == c.to);
        CHECK(facing(t, kPlayer) == c.d);
        CHECK(ev.moved[kPlayer]);
        CHECK_FALSE(ev.moved[kNpc]);
        CHECK(pos(t, kNpc) == Vec2{0, 3});
    }
    // Standing keeps cell and facing.
    World t = w;
    const auto ev = step(t, kStand);
    CHECK(pos(t, kPlayer) == Vec2{2, 1});
    CHECK(facing(t, kPlayer) == Dir::E);
    CHECK_FALSE(ev.moved[kPlayer]);
    CHECK(t.tick == 1);
}

TEST_CASE("core: the arena edge blocks a move, the character still turns") {
    World w = worldFromAscii({
        "@...",
        "....",
        "...N",
    });
    for (Dir d : {Dir::N, Dir::W}) {
        World t = w;
        const auto ev = step(t, move(d));
        INFO(render(t));
        CHECK(pos(t, kPlayer) == Vec2{0, 0});
        CHECK(facing(t, kPlayer) == d);
        CHECK_FALSE(ev.moved[kPlayer]);
    }
    for (Dir d : {Dir::S, Dir::E}) {
        World t = w;
        step(t, kStand, move(d));
        CHECK(pos(t, kNpc) == Vec2{3, 2});
        CHECK(facing(t, kNpc) == d);
    }
    // Walking west for ten ticks from x=3 stops at the wall.
    World t = worldFromAscii({"...@", "N..."});
    for (int i = 0; i < 10; ++i) {
        step(t, move(Dir::W));
    }
    CHECK(pos(t, kPlayer) == Vec2{0, 0});
}

TEST_CASE("core: an obstacle blocks a move, the character still turns") {
    World w = worldFromAscii({
        ".#.",
        "#@#",
        ".#N",
    });
    for (Dir d : dodge::core::kDirs) {
        World t = w;
        const auto ev = step(t, move(d));
        INFO(render(t));
        CHECK(pos(t, kPlayer) == Vec2{1, 1});
        CHECK(facing(t, kPlayer) == d);
        CHECK_FALSE(ev.moved[kPlayer]);
    }
}

TEST_CASE("core: two characters wanting the same cell: neither moves") {
    World w = worldFromAscii({"@.N"});
    const auto ev = step(w, move(Dir::E), move(Dir::W));
    INFO(render(w));
    CHECK(pos(w, kPlayer) == Vec2{0, 0});
    CHECK(pos(w, kNpc) == Vec2{2, 0});
    CHECK(facing(w, kPlayer) == Dir::E);
    CHECK(facing(w, kNpc) == Dir::W);
    CHECK_FALSE(ev.moved[kPlayer]);
    CHECK_FALSE(ev.moved[kNpc]);

    // Same target from perpendicular directions.
    World v = worldFromAscii({
        "@.",
        ".N",
    });
    step(v, move(Dir::E), move(Dir::N));
    INFO(render(v));
    CHECK(pos(v, kPlayer) == Vec2{0, 0});
    CHECK(pos(v, kNpc) == Vec2{1, 1});
}

TEST_CASE("core: two characters swapping cells: neither moves") {
    World w = worldFromAscii({".@N."});
    const auto ev = step(w, move(Dir::E), move(Dir::W));
    INFO(render(w));
    CHECK(pos(w, kPlayer) == Vec2{1, 0});
    CHECK(pos(w, kNpc) == Vec2{2, 0});
    CHECK_FALSE(ev.moved[kPlayer]);
    CHECK_FALSE(ev.moved[kNpc]);
}

TEST_CASE("core: moving into a standing character is refused, into a leaving one allowed") {
    SUBCASE("into a standing character: refused") {
        World w = worldFromAscii({"@N.."});
        step(w, move(Dir::E), kStand);
        INFO(render(w));
        CHECK(pos(w, kPlayer) == Vec2{0, 0});
        CHECK(pos(w, kNpc) == Vec2{1, 0});
        CHECK(facing(w, kPlayer) == Dir::E);
    }
    SUBCASE("the NPC into the standing player: refused") {
        World w = worldFromAscii({".@", ".N"});
        step(w, kStand, move(Dir::N));
        INFO(render(w));
        CHECK(pos(w, kNpc) == Vec2{1, 1});
        CHECK(pos(w, kPlayer) == Vec2{1, 0});
    }
    SUBCASE("into a character that is blocked by the wall: refused") {
        World w = worldFromAscii({"..@N"});
        step(w, move(Dir::E), move(Dir::E));
        INFO(render(w));
        CHECK(pos(w, kPlayer) == Vec2{2, 0});
        CHECK(pos(w, kNpc) == Vec2{3, 0});
    }
    SUBCASE("following a moving character: both move") {
        World w = worldFromAscii({"@N.."});
        const auto ev = step(w, move(Dir::E), move(Dir::E));
        INFO(render(w));
        CHECK(pos(w, kPlayer) == Vec2{1, 0});
        CHECK(pos(w, kNpc) == Vec2{2, 0});
        CHECK(ev.moved[kPlayer]);
        CHECK(ev.moved[kNpc]);
    }
    SUBCASE("the NPC following the player who turns away: both move") {
        World w = worldFromAscii({"N@", ".."});
        step(w, move(Dir::S), move(Dir::E));
        INFO(render(w));
        CHECK(pos(w, kPlayer) == Vec2{1, 1});
        CHECK(pos(w, kNpc) == Vec2{1, 0});
    }
}

TEST_CASE("core: over random moves the two characters never share a cell or leave free space") {
    World w = worldFromAscii({
        "..#.....",
        "..#..##.",
        "@......N",
        "...#....",
    });
    dodge::core::Rng rng(99);
    for (int t = 0; t < 5000; ++t) {
        const World before = w;
        const Dir a = dodge::core::dirFromIndex(rng.below(5));
        const Dir b = dodge::core::dirFromIndex(rng.below(5));
        const auto ev = step(w, move(a), move(b));
        INFO("tick " << t << render(w));
        REQUIRE_FALSE(pos(w, kPlayer) == pos(w, kNpc));
        for (int who = 0; who < 2; ++who) {
            const Vec2 p = pos(w, who);
            REQUIRE(w.arena.free(p));
            REQUIRE(dodge::core::manhattan(p, pos(before, who)) <= 1);
            REQUIRE(ev.moved[static_cast<std::size_t>(who)] == !(p == pos(before, who)));
        }
    }
}
