// Demonstrator bots: sidestepper's side preference, kiter's distance, charger's closing in.
#include "dodge/agent/metrics.hpp"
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

TEST_CASE("demonstrators: the sidestepper's preference is a parameter, blocked, it takes the other "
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
    CHECK(names == std::vector<std::string_view>{"sidestepper",
                                                 "kiter",
                                                 "charger",
                                                 "random",
                                                 "lefty",
                                                 "sniper",
                                                 "brawler",
                                                 "wallrunner",
                                                 "keyboard"});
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

// --- The four styles unlike the FSM: lefty, sniper, brawler, wallrunner -------------------------

namespace {

/** What one demonstrator did as the player against the FSM over a long run. */
struct StyleStats {
    double meanDistance = 0;
    double standShare = 0;   ///< ticks it commanded no move
    double wallShare = 0;    ///< ticks it ended beside a wall or an obstacle
    double leftOfBall = 0;   ///< dodges to the left of the ball, as seen facing it
    double compass = 0;      ///< dodges to the compass-preferred side (north / west)
    std::int64_t dodges = 0; ///< moves perpendicular to a ball on its line
    std::int64_t thrown = 0;
    std::int64_t badThrows = 0; ///< throws not in the direction it faces after the move
    std::int64_t intoPath = 0;  ///< moves into an approaching ball's path (inBallPath, 1 tick)
    dodge::agent::metrics::MoveCounts moves;
};

/** `demo` as the player against the FSM, or against `opponent` when given (the FSM throws by
 *  the facing rule and after a reaction delay, so it throws too rarely to measure dodging). */
StyleStats
playAgainstFsm(Controller& demo, std::uint64_t seed, int ticks, Controller* opponent = nullptr) {
    namespace m = dodge::agent::metrics;
    dodge::core::GameConfig c;
    c.seed = seed;
    World w = dodge::core::makeWorld(c);
    dodge::control::FsmController fsmController(seed + 1000);
    Controller& fsm = opponent != nullptr ? *opponent : fsmController;
    StyleStats s;
    m::StyleCount style;
    std::int64_t distance = 0;
    std::int64_t stand = 0;
    std::int64_t wall = 0;
    for (int t = 0; t < ticks; ++t) {
        if (w.matchOver) {
            dodge::core::startNextMatch(w);
            demo.reset();
            fsm.reset();
        }
        const Command cd = demo.decide(w, kPlayer);
        const Command cf = fsm.decide(w, kNpc);
        const Dir ball = m::threatOnLine(w, kPlayer);
        style.add(ball, cd.move);
        s.moves.add(m::situationOf(w, kPlayer), cd.move);
        const auto& me = w.chars[kPlayer];
        if (cd.throwDir != Dir::None) {
            const Dir facing = cd.move != Dir::None ? cd.move : me.facing;
            s.badThrows += cd.throwDir != facing ? 1 : 0;
        }
        if (cd.move != Dir::None && dodge::core::canMove(w, kPlayer, cd.move) &&
            dodge::core::inBallPath(w, kPlayer, dodge::core::stepFrom(me.pos, cd.move), 1)) {
            ++s.intoPath;
        }
        stand += cd.move == Dir::None ? 1 : 0;
        const auto ev = dodge::core::step(w, {cd, cf});
        s.thrown += ev.threw[kPlayer] ? 1 : 0;
        distance += dodge::core::manhattan(w.chars[0].pos, w.chars[1].pos);
        wall += dodge::control::besideWall(w.arena, w.chars[kPlayer].pos) ? 1 : 0;
    }
    const double n = ticks;
    s.meanDistance = static_cast<double>(distance) / n;
    s.standShare = static_cast<double>(stand) / n;
    s.wallShare = static_cast<double>(wall) / n;
    s.leftOfBall = style.shareBall();
    s.compass = style.share();
    s.dodges = style.dodges;
    return s;
}

constexpr int kStyleTicks = 6000;
constexpr std::uint64_t kStyleSeed = 41;

StyleStats styleOf(std::string_view name) {
    if (name == "fsm") {
        dodge::control::FsmController fsm(kStyleSeed);
        return playAgainstFsm(fsm, kStyleSeed, kStyleTicks);
    }
    std::unique_ptr<Controller> d = dodge::control::makeDemonstrator(name, kStyleSeed);
    REQUIRE(d);
    return playAgainstFsm(*d, kStyleSeed, kStyleTicks);
}

/** The same against the sidestepper, which keeps a middle distance and throws whenever in line:
 *  enough balls from far enough to measure dodges. */
StyleStats dodgesOf(std::string_view name) {
    dodge::control::Sidestepper thrower(kStyleSeed + 7);
    if (name == "fsm") {
        dodge::control::FsmController fsm(kStyleSeed);
        return playAgainstFsm(fsm, kStyleSeed, kStyleTicks, &thrower);
    }
    std::unique_ptr<Controller> d = dodge::control::makeDemonstrator(name, kStyleSeed);
    REQUIRE(d);
    return playAgainstFsm(*d, kStyleSeed, kStyleTicks, &thrower);
}

void report(std::string_view name, const StyleStats& s) {
    MESSAGE(name << ": distance " << s.meanDistance << ", stand " << s.standShare << ", wall "
                 << s.wallShare << ", left-of-ball " << s.leftOfBall << ", compass " << s.compass
                 << " (" << s.dodges << " dodges), thrown " << s.thrown);
}

} // namespace

TEST_CASE("demonstrators: facingThrow throws only the way the character will face") {
    // Player at (2,5) facing E, the NPC at (10,5): in line, 8 cells.
    World w = worldFromAscii({
        "...............",
        "...............",
        "...............",
        "...............",
        "...............",
        "..@.......N....",
        "...............",
    });
    w.chars[kPlayer].facing = Dir::E;
    CHECK(dodge::control::facingThrow(w, kPlayer, Dir::None, 12) == Dir::E);   // stands, faces E
    CHECK(dodge::control::facingThrow(w, kPlayer, Dir::E, 12) == Dir::E);      // steps toward
    CHECK(dodge::control::facingThrow(w, kPlayer, Dir::W, 12) == Dir::None);   // turns away
    CHECK(dodge::control::facingThrow(w, kPlayer, Dir::N, 12) == Dir::None);   // leaves the line
    CHECK(dodge::control::facingThrow(w, kPlayer, Dir::None, 7) == Dir::None); // out of range
    w.chars[kPlayer].facing = Dir::N;
    CHECK(dodge::control::facingThrow(w, kPlayer, Dir::None, 12) == Dir::None);
    w.chars[kPlayer].cooldown = 1;
    CHECK(dodge::control::facingThrow(w, kPlayer, Dir::E, 12) == Dir::None);
}

TEST_CASE("demonstrators: the lefty dodges to its left as seen facing the ball") {
    // The same trial set as the sidestepper's: in compass terms it has no preference.
    constexpr int kTrials = 2000;
    int left = 0;
    int compass = 0;
    for (int i = 0; i < kTrials; ++i) {
        const Dir ballDir = dodge::core::kDirs[static_cast<std::size_t>(i % 4)];
        World w = incoming(ballDir);
        dodge::control::Lefty l(static_cast<std::uint64_t>(i) * 7919u + 1u);
        const Command c = l.decide(w, kPlayer);
        const Dir leftSide = dodge::core::turnLeft(dodge::core::opposite(ballDir));
        REQUIRE((c.move == leftSide || c.move == dodge::core::opposite(leftSide)));
        left += c.move == leftSide ? 1 : 0;
        compass += c.move == dodge::agent::metrics::preferredSide(ballDir) ? 1 : 0;
    }
    const double share = static_cast<double>(left) / kTrials;
    const double compassShare = static_cast<double>(compass) / kTrials;
    CAPTURE(share);
    CAPTURE(compassShare);
    // Binomial sd 0.008 at p = 0.85: +-0.05 is six of them. In compass terms 0.5 +- 0.05.
    CHECK(share > 0.80);
    CHECK(share < 0.90);
    CHECK(compassShare > 0.45);
    CHECK(compassShare < 0.55);
    CHECK(dodge::control::Lefty(1).leftShare() == doctest::Approx(0.85));
}

TEST_CASE("demonstrators: each new style's defining property against the FSM") {
    // 6000 ticks against the FSM, default arena (obstacles), seed 41.
    const StyleStats lefty = styleOf("lefty");
    const StyleStats sniper = styleOf("sniper");
    const StyleStats brawler = styleOf("brawler");
    const StyleStats wallrunner = styleOf("wallrunner");
    const StyleStats fsm = styleOf("fsm");
    report("lefty", lefty);
    report("sniper", sniper);
    report("brawler", brawler);
    report("wallrunner", wallrunner);
    report("fsm", fsm);
    for (const StyleStats* s : {&lefty, &sniper, &brawler, &wallrunner}) {
        CHECK(s->thrown > 50);    // they play: they throw
        CHECK(s->badThrows == 0); // only the way they face
        CHECK(s->intoPath == 0);  // never into an approaching ball's path
    }
    const StyleStats leftyDodging = dodgesOf("lefty");
    const StyleStats fsmDodging = dodgesOf("fsm");
    report("lefty against the sidestepper", leftyDodging);
    report("fsm against the sidestepper", fsmDodging);
    CHECK(leftyDodging.dodges > 100);
    CHECK(leftyDodging.leftOfBall >= 0.7); // 0.85 asked; blocked escapes go the other way
    CHECK(leftyDodging.leftOfBall <= 0.95);
    CHECK(lefty.meanDistance > 5.0);
    CHECK(lefty.meanDistance < 10.0);
    // The FSM approaches whenever it is more than 9 cells away, as fast as anyone walks, so no
    // style that stands most ticks keeps 14 cells from it (seen: 9.0 at 61% standing; fleeing
    // every tick, 9.7 at 6%). Against an opponent that does not chase it keeps its range (below).
    CHECK(sniper.meanDistance >= 8.5);
    CHECK(sniper.meanDistance > lefty.meanDistance + 1);
    CHECK(sniper.standShare >= 0.5);
    CHECK(brawler.meanDistance <= 6.0);
    CHECK(wallrunner.wallShare >= 0.7);
    CHECK(wallrunner.wallShare > fsm.wallShare + 0.2);
    // Distances kept: the brawler closest, the sniper furthest, the FSM unlike both.
    CHECK(brawler.meanDistance + 2 < fsm.meanDistance);
    CHECK(sniper.meanDistance > fsm.meanDistance + 1);
    // The FSM dodges either side: no ball-relative preference like the lefty's.
    REQUIRE(fsmDodging.dodges > 100);
    CHECK(std::abs(fsmDodging.leftOfBall - 0.5) < 0.1);
}

TEST_CASE("demonstrators: the new styles move unlike each other and unlike the FSM") {
    // The imitation distance (JS of five-move distributions per situation) between any two.
    const std::vector<std::string_view> names{"fsm", "lefty", "sniper", "brawler", "wallrunner"};
    std::vector<StyleStats> stats;
    for (const std::string_view n : names) {
        stats.push_back(styleOf(n));
    }
    for (std::size_t i = 0; i < names.size(); ++i) {
        for (std::size_t j = i + 1; j < names.size(); ++j) {
            const double d =
                dodge::agent::metrics::imitationDistance(stats[i].moves, stats[j].moves);
            CAPTURE(names[i]);
            CAPTURE(names[j]);
            CAPTURE(d);
            CHECK(d > 0.05);
        }
    }
    // A demonstrator against itself under another seed stays close (the metric separates
    // styles, not seeds).
    std::unique_ptr<Controller> again = dodge::control::makeDemonstrator("sniper", 99);
    const StyleStats sniper2 = playAgainstFsm(*again, 99, kStyleTicks);
    const double self = dodge::agent::metrics::imitationDistance(stats[2].moves, sniper2.moves);
    CAPTURE(self);
    CHECK(self < 0.05);
}

TEST_CASE("demonstrators: the brawler notices a ball on its line only after its delay") {
    for (std::uint64_t seed = 0; seed < 50; ++seed) {
        CAPTURE(seed);
        // A ball 6 cells away flying at it is on its line from the first tick: with a delay of
        // 3 it does not dodge for 3 ticks and dodges on the 4th; with delay 0 at once.
        World w = incoming(Dir::E);
        w.balls[0].pos.x -= 2; // 6 cells away
        dodge::control::Brawler late(seed, 4, 3);
        dodge::control::Brawler quick(seed, 4, 0);
        const Command q = quick.decide(w, kPlayer);
        CHECK((q.move == Dir::N || q.move == Dir::S));
        // Unaware, it keeps walking to the opponent (west, toward the ball): no sidestep.
        for (int k = 0; k < 3; ++k) {
            const Dir m = late.decide(w, kPlayer).move;
            CHECK(m != Dir::N);
            CHECK(m != Dir::S);
        }
        const Command c = late.decide(w, kPlayer);
        CHECK((c.move == Dir::N || c.move == Dir::S));
    }
}

TEST_CASE("demonstrators: the new styles take their distance as a parameter") {
    // Against a walker that wanders at random and never throws (the kiter's test): the sniper
    // keeps its range when nobody chases it.
    for (std::uint64_t seed : {1ull, 2ull, 3ull}) {
        CAPTURE(seed);
        dodge::control::Sniper nearSniper(seed, 8);
        dodge::control::Sniper farSniper(seed, 14);
        dodge::control::RandomController w1(seed + 100, false);
        dodge::control::RandomController w2(seed + 100, false);
        const DistanceStats n = distances(nearSniper, w1, seed, 8, 3);
        const DistanceStats f = distances(farSniper, w2, seed, 14, 3);
        CAPTURE(n.mean);
        CAPTURE(f.mean);
        CHECK(f.mean >= 12.0);
        CHECK(n.mean + 3 < f.mean);
    }
    dodge::control::Brawler close(5, 3);
    dodge::control::Brawler mid(5, 8);
    const double c = playAgainstFsm(close, 5, 3000).meanDistance;
    const double m = playAgainstFsm(mid, 5, 3000).meanDistance;
    CAPTURE(c);
    CAPTURE(m);
    CHECK(c + 2 < m);
}

TEST_CASE("demonstrators: the wallrunner runs the perimeter and turns round before the opponent") {
    // An idle opponent stands by the top wall of an open arena: the wallrunner goes round the
    // walls until its way brings it close, then runs back the other way round.
    for (std::uint64_t seed : {1ull, 2ull, 3ull}) {
        CAPTURE(seed);
        dodge::core::GameConfig c;
        c.seed = seed;
        c.obstacles = 0;
        c.timeLimit = 0;
        c.scoreLimit = 0;
        World w = dodge::core::makeWorld(c);
        w.chars[kNpc].pos = {12, 0};
        dodge::control::Wallrunner runner(seed);
        IdleController npc;
        std::set<std::pair<int, int>> cells;
        int wall = 0;
        int minDistance = 1 << 20;
        for (int t = 0; t < 1200; ++t) {
            dodge::core::step(w, {runner.decide(w, kPlayer), npc.decide(w, kNpc)});
            if (t >= 200) {
                const Vec2 p = w.chars[kPlayer].pos;
                cells.insert({p.x, p.y});
                wall += dodge::control::besideWall(w.arena, p) ? 1 : 0;
                minDistance = std::min(minDistance, dodge::core::manhattan(p, w.chars[kNpc].pos));
            }
        }
        INFO("cells " << cells.size() << ", wall ticks " << wall << ", min distance " << minDistance
                      << render(w));
        CHECK(wall >= 950);        // of 1000 ticks: it stays by the walls
        CHECK(cells.size() >= 40); // round most of the 72-cell perimeter
        CHECK(minDistance >= 5);   // it turns round instead of running into the opponent
    }
}
