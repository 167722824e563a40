// Scripted scenarios through the engine: parse a script, drive the sides, assert the outcome.
#include "dodge/control/demonstrators.hpp"
#include "dodge/control/fsm_controller.hpp"
#include "dodge/control/script.hpp"
#include "dodge/control/script_controller.hpp"
#include "dodge/control/simple_controllers.hpp"
#include "dodge/core/world.hpp"
#include "support/board.hpp"

#include <doctest/doctest.h>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

namespace {

using dodge::control::Controller;
using dodge::control::IdleController;
using dodge::control::Script;
using dodge::control::ScriptController;
using dodge::core::Dir;
using dodge::core::GameConfig;
using dodge::core::kNpc;
using dodge::core::kPlayer;
using dodge::core::TickEvents;
using dodge::core::Vec2;
using dodge::core::World;
using dodge::test::render;

Script parseOk(std::string_view text) {
    auto r = dodge::control::parseScript(text, "scenario.txt");
    if (!r.ok()) {
        FAIL("unexpected parse error: " << r.error().message);
    }
    return std::move(r).script();
}

/** Defaults with no obstacles and no match end, then the script's directives. */
GameConfig configFor(const Script& s) {
    GameConfig c;
    c.obstacles = 0;
    c.scoreLimit = 0;
    c.timeLimit = 0;
    dodge::control::applyDirectives(s.directives(), c);
    return c;
}

/** One outcome per tick, for assertions about when things happened. */
struct Played {
    World world;
    std::vector<TickEvents> events;
    std::vector<World> worlds; ///< the world after each tick
};

/**
 * Plays the script's player column (and NPC column, if it has one; else `npc` drives the NPC) for
 * `ticks` ticks, or the script's length when ticks < 0.
 */
Played play(const Script& script, Controller* npc = nullptr, std::int64_t ticks = -1) {
    Played p{dodge::core::makeWorld(configFor(script)), {}, {}};
    ScriptController player(script);
    ScriptController scriptedNpc(script);
    IdleController idle;
    Controller& npcSide = script.hasNpc() ? static_cast<Controller&>(scriptedNpc)
                                          : (npc ? *npc : static_cast<Controller&>(idle));
    const std::int64_t n = ticks < 0 ? script.tickCount() : ticks;
    for (std::int64_t t = 0; t < n; ++t) {
        const std::array<dodge::core::Command, 2> cmds{player.decide(p.world, kPlayer),
                                                       npcSide.decide(p.world, kNpc)};
        p.events.push_back(dodge::core::step(p.world, cmds));
        p.worlds.push_back(p.world);
    }
    return p;
}

} // namespace

TEST_CASE("scenario: the player throws at a standing NPC in line and scores") {
    const Script s = parseOk(R"(# dodgeball script 1
@seed 3
@arena 25x15
te          # the NPC stands at (22,7), 20 cells east; the ball flies 2 per tick
wait 12
)");
    const Played p = play(s);
    INFO(render(p.world));
    REQUIRE(p.events.size() == 13);
    CHECK(p.events[0].threw[kPlayer]);
    for (std::size_t t = 0; t < p.events.size(); ++t) {
        CAPTURE(t);
        // Thrown from x=2 in tick 0 (to x=4), the ball reaches x=22 in tick 9.
        CHECK(p.events[t].hitsTaken[kNpc] == (t == 9 ? 1 : 0));
        CHECK(p.worlds[t].chars[kNpc].hit == (t == 9));
    }
    CHECK(p.world.chars[kPlayer].score == 1);
    CHECK(p.world.chars[kNpc].score == 0);
    CHECK(p.world.balls.empty());
}

TEST_CASE("scenario: 't' throws where the player faces: east at the start, then where it walked") {
    const Script s = parseOk(R"(
@arena 25x15
t
wait 9
n
t
wait 9
)");
    const Played p = play(s);
    INFO(render(p.world));
    // The first ball (east) hits the NPC in line; the second goes north from (2,6).
    CHECK(p.world.chars[kPlayer].score == 1);
    CHECK(p.events[0].threw[kPlayer]);
    CHECK(p.events[11].threw[kPlayer]);
    CHECK(p.world.chars[kPlayer].facing == Dir::N);
    CHECK(p.world.chars[kPlayer].pos == Vec2{2, 6});
}

TEST_CASE("scenario: the player walks into a wall and stays") {
    const Script s = parseOk(R"(
@arena 25x15
w x10       # from (2,7): two steps to the wall, then eight blocked ones
n x20
)");
    const Played p = play(s);
    INFO(render(p.world));
    CHECK(p.worlds[1].chars[kPlayer].pos == Vec2{0, 7});
    for (std::size_t t = 2; t < 10; ++t) {
        CHECK(p.worlds[t].chars[kPlayer].pos == Vec2{0, 7});
        CHECK_FALSE(p.events[t].moved[kPlayer]);
    }
    CHECK(p.world.chars[kPlayer].pos == Vec2{0, 0});
    CHECK(p.world.chars[kPlayer].facing == Dir::N);
}

TEST_CASE("scenario: a scripted NPC throws, the player steps off the line and is not hit") {
    const char* dodge = R"(
@arena 15x6
@obstacles 0
. | tw      # the NPC at (12,3) throws west along the player's row
n | .       # the player steps north, off the line
wait 8
)";
    const char* stand = R"(
@arena 15x6
@obstacles 0
. | tw
. | .
wait 8
)";
    const Played dodged = play(parseOk(dodge));
    const Played hit = play(parseOk(stand));
    INFO(render(dodged.world) << render(hit.world));
    CHECK(dodged.world.chars[kNpc].score == 0);
    CHECK(dodged.world.chars[kPlayer].pos == Vec2{2, 2});
    CHECK(dodged.world.balls.empty()); // it flew on to the wall
    CHECK(hit.world.chars[kNpc].score == 1);
    // 10 cells at 2 per tick: it arrives in the fifth tick.
    CHECK(hit.events[4].hitsTaken[kPlayer] == 1);
}

TEST_CASE("scenario: the example script in tests/data/scripts plays with an idle NPC") {
    // The same moves typed here: e x5, n, t (north), wait 3, te, S x2, tw w.
    const Script s = parseOk(R"(
@seed 42
@arena 25x15
@obstacles 0
@cooldown 4
e x5
n
t
wait 3
. te
S x2
tw w
)");
    const Played p = play(s);
    INFO(render(p.world));
    CHECK(p.events.size() == 14);
    CHECK(p.world.chars[kPlayer].pos == Vec2{6, 8});
    CHECK(p.world.chars[kPlayer].facing == Dir::W);
    // Throws at ticks 6 (north) and 10 (east, on row 6: it misses the NPC on row 7); the west
    // throw of tick 13 comes one tick before the 4-tick cooldown is over and is refused.
    std::vector<std::size_t> throws;
    for (std::size_t t = 0; t < p.events.size(); ++t) {
        if (p.events[t].threw[kPlayer]) {
            throws.push_back(t);
        }
    }
    CHECK(throws == std::vector<std::size_t>{6, 10});
    CHECK(p.world.chars[kPlayer].score == 0);
}

TEST_CASE("scenario: a recorded both-sides session replays to the same world every tick") {
    for (const char* who : {"sidestepper", "kiter", "charger"}) {
        CAPTURE(who);
        GameConfig c;
        c.seed = 2024;
        c.timeLimit = 300; // several matches; the script runs on across restarts
        World w = dodge::core::makeWorld(c);
        auto player = dodge::control::makeDemonstrator(who, 5);
        dodge::control::FsmController npc(6);
        std::ostringstream text;
        std::vector<World> worlds;
        {
            dodge::control::ScriptWriter writer(text);
            writer.header(dodge::control::directivesFromConfig(c));
            for (int t = 0; t < 1500; ++t) {
                if (w.matchOver) {
                    dodge::core::startNextMatch(w);
                    player->reset();
                    npc.reset();
                }
                const std::array<dodge::core::Command, 2> cmds{player->decide(w, kPlayer),
                                                               npc.decide(w, kNpc)};
                writer.add(cmds[0], cmds[1]);
                dodge::core::step(w, cmds);
                worlds.push_back(w);
            }
        }
        const Script s = parseOk(text.str());
        REQUIRE(s.hasNpc());
        REQUIRE(s.tickCount() == 1500);
        GameConfig replayConfig;
        dodge::control::applyDirectives(s.directives(), replayConfig);
        CHECK(replayConfig == c);
        World r = dodge::core::makeWorld(replayConfig);
        ScriptController ps(s);
        ScriptController ns(s);
        for (std::size_t t = 0; t < worlds.size(); ++t) {
            if (r.matchOver) {
                dodge::core::startNextMatch(r);
            }
            const std::array<dodge::core::Command, 2> cmds{ps.decide(r, kPlayer),
                                                           ns.decide(r, kNpc)};
            dodge::core::step(r, cmds);
            INFO("tick " << t << render(worlds[t]) << render(r));
            REQUIRE(r == worlds[t]);
        }
        CHECK(ps.finished());
        CHECK(w.match > 3);
    }
}
