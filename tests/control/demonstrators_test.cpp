// Demonstrator bots: sidestepper's side preference, kiter's distance, charger's closing in.
#include "dodge/control/demonstrators.hpp"
#include "dodge/control/fsm_controller.hpp"
#include "dodge/control/simple_controllers.hpp"
#include "dodge/core/query.hpp"
#include "dodge/core/world.hpp"
#include "support/board.hpp"
#include "support/match.hpp"

#include <algorithm>
#include <doctest/doctest.h>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace {

using dodge::control::Charger;
using dodge::control::Controller;
using dodge::control::IdleController;
using dodge::control::Kiter;
using dodge::control::Sidestepper;
using dodge::core::Command;
using dodge::core::Dir;
using dodge::core::kNpc;
using dodge::core::kPlayer;
using dodge::core::Vec2;
using dodge::core::World;
using dodge::test::render;
using dodge::test::worldFromAscii;

/** The player (the demonstrator) in the middle, an NPC ball 4 cells away coming at it. */
World incoming(Dir ballDir) {
    World w = worldFromAscii({
        "N..............",
        "...............",
        "...............",
        "...............",
        "...............",
        ".......@.......",
        "...............",
        "...............",
        "...............",
        "...............",
        "...............",
    });
    const Vec2 me = w.chars[kPlayer].pos;
    const Vec2 d = dodge::core::delta(ballDir);
    w.balls.push_back(
        dodge::core::Ball{{me.x - 4 * d.x, me.y - 4 * d.y}, ballDir, kNpc, w.nextBallId++, 4});
    return w;
}

/** Distances between the two characters over ticks [from, to). */
struct DistanceStats {
    double mean = 0;
    double shareWithin = 0; ///< share of ticks within `band` of `target`
};

/** `player` plays against `npc` in an open arena with no match end. */
DistanceStats distances(Controller& player,
                        Controller& npc,
                        std::uint64_t seed,
                        int target,
                        int band,
                        int from = 100,
                        int to = 1100) {
    dodge::core::GameConfig c;
    c.seed = seed;
    c.obstacles = 0;
    c.timeLimit = 0;
    c.scoreLimit = 0;
    World w = dodge::core::makeWorld(c);
    double sum = 0;
    int within = 0;
    for (int t = 0; t < to; ++t) {
        dodge::core::step(w, {player.decide(w, kPlayer), npc.decide(w, kNpc)});
        if (t >= from) {
            const int d = dodge::core::manhattan(w.chars[0].pos, w.chars[1].pos);
            sum += d;
            within += std::abs(d - target) <= band ? 1 : 0;
        }
    }
    const double n = to - from;
    return {sum / n, within / n};
}

} // namespace

TEST_CASE("demonstrators: the sidestepper dodges to its preferred side about 70% of the time") {
    // Preferred: north for a ball flying east or west, west for one flying north or south.
    constexpr int kTrials = 2000;
    int preferred = 0;
    for (int i = 0; i < kTrials; ++i) {
        const Dir ballDir = dodge::core::kDirs[static_cast<std::size_t>(i % 4)];
        World w = incoming(ballDir);
        Sidestepper s(static_cast<std::uint64_t>(i) * 7919u + 1u);
        const Command c = s.decide(w, kPlayer);
        const Dir pref = dodge::core::isVertical(ballDir) ? Dir::W : Dir::N;
        CAPTURE(i);
        INFO(render(w));
        REQUIRE((c.move == pref || c.move == dodge::core::opposite(pref)));
        preferred += c.move == pref ? 1 : 0;
    }
    const double share = static_cast<double>(preferred) / kTrials;
    CAPTURE(share);
    // Binomial sd over 2000 trials is 0.010: +-0.06 is six of them.
    CHECK(share > 0.64);
    CHECK(share < 0.76);
    CHECK(Sidestepper(1).sidePreference() == doctest::Approx(0.7));
}

TEST_CASE("demonstrators: the sidestepper's preference is a parameter; blocked, it takes the other "
          "side") {
    for (std::uint64_t seed = 0; seed < 100; ++seed) {
        CAPTURE(seed);
        World w = incoming(Dir::E);
        Sidestepper always(seed, 1.0);
        Sidestepper never(seed, 0.0);
        CHECK(always.decide(w, kPlayer).move == Dir::N);
        CHECK(never.decide(w, kPlayer).move == Dir::S);
        // An obstacle on the preferred side: it goes the other way.
        World b = w;
        b.arena.setObstacle({7, 4}, true);
        Sidestepper s(seed, 1.0);
        CHECK(s.decide(b, kPlayer).move == Dir::S);
    }
}

TEST_CASE("demonstrators: the sidestepper never steps into a ball's path, and dodges well") {
    dodge::core::GameConfig c;
    c.seed = 21;
    World w = dodge::core::makeWorld(c);
    Sidestepper player(3);
    dodge::control::RandomController npc(4);
    int moves = 0;
    const auto totals = dodge::test::runMatch(
        w,
        player,
        npc,
        10000,
        [&](const World& before,
            const std::array<Command, 2>& cmds,
            const dodge::core::TickEvents&,
            const World&) {
            const Dir m = cmds[kPlayer].move;
            if (m != Dir::None) {
                ++moves;
                const Vec2 to = dodge::core::stepFrom(before.chars[kPlayer].pos, m);
                INFO("moves " << dodge::core::dirLetter(m) << render(before));
                REQUIRE(dodge::core::canMove(before, kPlayer, m));
                REQUIRE_FALSE(dodge::core::inBallPath(before, kPlayer, to, 1));
            }
        });
    CHECK(moves > 1000);
    CHECK(totals.thrown[kNpc] > 100);
    CHECK(totals.thrown[kPlayer] > 100);
}

TEST_CASE("demonstrators: the kiter keeps a distance near its range") {
    // Against a walker that wanders at random (and never throws, so no dodging interferes).
    // Seen: mean distance within 0.5 of the range for 5 and 7, 9.0..9.6 for 10; 79-98% of ticks
    // within 3 cells of it.
    for (const int range : {5, 7, 10}) {
        for (std::uint64_t seed : {1ull, 2ull, 3ull}) {
            CAPTURE(range);
            CAPTURE(seed);
            Kiter k(seed, range);
            dodge::control::RandomController walker(seed + 100, false);
            const DistanceStats s = distances(k, walker, seed, range, 3);
            CAPTURE(s.mean);
            CAPTURE(s.shareWithin);
            CHECK(s.mean > range - 2.0);
            CHECK(s.mean < range + 2.0);
            CHECK(s.shareWithin > 0.7);
        }
    }
    // A longer range holds a longer distance.
    Kiter shortRange(9, 4);
    Kiter longRange(9, 10);
    dodge::control::RandomController w1(9, false);
    dodge::control::RandomController w2(9, false);
    CHECK(distances(shortRange, w1, 9, 4, 3).mean + 3 < distances(longRange, w2, 9, 10, 3).mean);
}

TEST_CASE("demonstrators: the kiter circles a standing opponent") {
    // Its doc: "holds a distance of about range cells and circles the opponent (clockwise,
    // reversing when blocked)". Around an opponent who stands still it should come round to
    // several sides of it over 1000 ticks, through many cells.
    for (const int range : {5, 7, 10}) {
        for (std::uint64_t seed : {1ull, 2ull, 3ull}) {
            CAPTURE(range);
            CAPTURE(seed);
            dodge::core::GameConfig c;
            c.seed = seed;
            c.obstacles = 0;
            c.timeLimit = 0;
            c.scoreLimit = 0;
            World w = dodge::core::makeWorld(c);
            Kiter k(seed, range);
            IdleController npc;
            std::set<std::pair<int, int>> cells;
            std::set<int> sides; // quadrants around the opponent: sign of dx and dy
            for (int t = 0; t < 1100; ++t) {
                dodge::core::step(w, {k.decide(w, kPlayer), npc.decide(w, kNpc)});
                if (t >= 100) {
                    const Vec2 p = w.chars[kPlayer].pos;
                    const Vec2 o = w.chars[kNpc].pos;
                    cells.insert({p.x, p.y});
                    sides.insert((p.x > o.x ? 2 : 0) + (p.y > o.y ? 1 : 0));
                }
            }
            INFO("cells visited " << cells.size() << ", sides " << sides.size() << render(w));
            CHECK(cells.size() >= 12);
            // The idle NPC stands 2 cells from the east wall: at range 10 the quadrants east of
            // it hold no cell at distance 9..11 except one corner, so two sides is all it has.
            CHECK(sides.size() >= (range == 10 ? 2u : 3u));
        }
    }
}

TEST_CASE("demonstrators: the charger closes in and hits an idle opponent") {
    for (std::uint64_t seed = 0; seed < 10; ++seed) {
        CAPTURE(seed);
        dodge::core::GameConfig c;
        c.seed = seed;
        c.obstacles = 0;
        c.scoreLimit = 0;
        c.timeLimit = 0;
        World w = dodge::core::makeWorld(c);
        Charger charger(seed);
        IdleController npc;
        const int start = dodge::core::manhattan(w.chars[0].pos, w.chars[1].pos);
        REQUIRE(start == 20);
        int closeTicks = 0;
        for (int t = 0; t < 200; ++t) {
            dodge::core::step(w, {charger.decide(w, kPlayer), npc.decide(w, kNpc)});
            if (t == 25) {
                INFO(render(w));
                CHECK(dodge::core::manhattan(w.chars[0].pos, w.chars[1].pos) <= 3);
            }
            closeTicks += dodge::core::manhattan(w.chars[0].pos, w.chars[1].pos) <= 3 ? 1 : 0;
        }
        INFO(render(w));
        CHECK(closeTicks > 150);
        CHECK(w.chars[kPlayer].score >= 10); // throws at every chance
    }
}

TEST_CASE("demonstrators: all are Controllers made by name, deterministic, and play legal moves") {
    const std::vector<std::string_view> names = dodge::control::demonstratorNames();
    CHECK(names ==
          std::vector<std::string_view>{"sidestepper", "kiter", "charger", "random", "keyboard"});
    CHECK(dodge::control::makeDemonstrator("nobody", 1) == nullptr);
    for (const std::string_view name : names) {
        CAPTURE(name);
        std::unique_ptr<Controller> a = dodge::control::makeDemonstrator(name, 17);
        std::unique_ptr<Controller> b = dodge::control::makeDemonstrator(name, 17);
        REQUIRE(a);
        REQUIRE(b);
        CHECK(a->name() == name);
        // Either side: as the player against the FSM, then as the NPC against an idle player.
        for (const int side : {kPlayer, kNpc}) {
            CAPTURE(side);
            dodge::core::GameConfig c;
            c.seed = 33;
            World w = dodge::core::makeWorld(c);
            dodge::control::FsmController fsm(5);
            IdleController idle;
            Controller& opponent =
                side == kPlayer ? static_cast<Controller&>(fsm) : static_cast<Controller&>(idle);
            std::int64_t thrown = 0;
            for (int t = 0; t < 2000; ++t) {
                if (w.matchOver) {
                    dodge::core::startNextMatch(w);
                    a->reset();
                    b->reset();
                    opponent.reset();
                }
                const Command ca = a->decide(w, side);
                const Command cb = b->decide(w, side);
                REQUIRE(ca == cb);
                REQUIRE(static_cast<int>(ca.move) <= static_cast<int>(Dir::None));
                REQUIRE(static_cast<int>(ca.throwDir) <= static_cast<int>(Dir::None));
                const Command co = opponent.decide(w, dodge::core::other(side));
                std::array<Command, 2> cmds{};
                cmds[static_cast<std::size_t>(side)] = ca;
                cmds[static_cast<std::size_t>(dodge::core::other(side))] = co;
                const auto ev = dodge::core::step(w, cmds);
                thrown += ev.threw[static_cast<std::size_t>(side)] ? 1 : 0;
            }
            CHECK(thrown > 0);
        }
    }
}
