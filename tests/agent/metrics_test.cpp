// Experiment metrics on hand-made trajectories whose answers are known by hand.
#include "dodge/agent/metrics.hpp"
#include "dodge/control/fsm_controller.hpp"

#include <cmath>
#include <doctest/doctest.h>
#include <vector>

using namespace dodge;
namespace m = dodge::agent::metrics;
using core::Dir;

namespace {

core::World openWorld() {
    core::GameConfig c;
    c.obstacles = 0;
    return core::makeWorld(c); // 25 x 15
}

/** The zone (5 x 5 on 25 x 15: zones are 5 cells wide, 3 high) of a cell, for readable tests. */
core::Vec2 cellInZone(int zx, int zy) {
    return {zx * 5 + 2, zy * 3 + 1};
}

m::Sample at(core::Vec2 p, Dir move = Dir::None) {
    m::Sample s;
    s.pos = p;
    s.move = move;
    return s;
}

} // namespace

TEST_CASE("metrics: ratios with a zero denominator are undefined, not zero") {
    CHECK(std::isnan(m::hitRate(0, 0)));
    CHECK(m::hitRate(3, 12) == doctest::Approx(0.25));
    CHECK(m::perThousandTicks(5, 20000) == doctest::Approx(0.25));
    CHECK(std::isnan(m::perThousandTicks(1, 0)));
}

TEST_CASE("metrics: dodge rate counts only the opponent's balls that came within 2 cells") {
    // Balls at the NPC (owner = player): closest 0 hit, 1 missed, 2 missed, 3 (too far), and
    // one of the NPC's own balls that must be ignored.
    const std::vector<core::BallEnd> ends{{core::kPlayer, 0, true, 0},
                                          {core::kPlayer, 1, false, 1},
                                          {core::kPlayer, 2, false, 2},
                                          {core::kPlayer, 3, false, 3},
                                          {core::kNpc, 4, false, 0}};
    const m::DodgeCount c = m::countDodges(ends, core::kNpc);
    CHECK(c.near == 3);
    CHECK(c.dodged == 2);
    CHECK(c.rate() == doctest::Approx(2.0 / 3.0));
    CHECK(std::isnan(m::countDodges({}, core::kNpc).rate()));
}

TEST_CASE("metrics: stuck index, a pure A-B-A oscillation is 1 and a straight walk 0") {
    SUBCASE("pure oscillation, with repeats collapsing") {
        const std::vector<int> z{1, 1, 2, 2, 2, 1, 2, 1, 1, 2};
        const m::StuckCount c = m::stuckIndex(z);
        CHECK(c.changes == 4); // 1 2 1 2 1 2: 5 changes, the first has no zone "just left"
        CHECK(c.returns == 4);
        CHECK(c.index() == doctest::Approx(1.0));
    }
    SUBCASE("a walk that never turns back") {
        const std::vector<int> z{0, 1, 2, 3, 4, 9, 14};
        CHECK(m::stuckIndex(z).index() == doctest::Approx(0.0));
        CHECK(m::stuckIndex(z).changes == 5);
    }
    SUBCASE("a mix: A B A C D C -> of 4 eligible changes, 2 return") {
        const std::vector<int> z{0, 1, 0, 2, 3, 2};
        CHECK(m::stuckIndex(z).index() == doctest::Approx(0.5));
    }
    SUBCASE("a break (new match) forgets the zone just left") {
        const std::vector<int> z{0, 1, m::kBreak, 0, 1, 0};
        const m::StuckCount c = m::stuckIndex(z);
        CHECK(c.changes == 1); // only 1 -> 0 after the break is eligible
        CHECK(c.returns == 1);
    }
    SUBCASE("never leaving a zone: undefined") {
        const std::vector<int> z{3, 3, 3};
        CHECK(std::isnan(m::stuckIndex(z).index()));
    }
}

TEST_CASE("metrics: coverage, two-zone share and distance keeping") {
    const std::vector<int> ids{4, 4, 7, 9, 7, -1};
    CHECK(m::coverage(ids, 10) == doctest::Approx(0.3));
    CHECK(m::topTwoShare(ids) == doctest::Approx(4.0 / 5.0)); // 4,4,7,7 of 5 valid
    CHECK(m::topTwoShare(std::vector<int>{1, 2, 1, 2}) == doctest::Approx(1.0));
    CHECK(std::isnan(m::topTwoShare(std::vector<int>{})));
    const std::vector<int> d{8, 6, 11, 8};
    CHECK(m::meanAbsDeviation(d, 8.0) == doctest::Approx((0 + 2 + 3 + 0) / 4.0));
    CHECK(std::isnan(m::meanAbsDeviation(std::vector<int>{}, 8.0)));
}

TEST_CASE("metrics: Jensen-Shannon divergence (bits) on known distributions") {
    const std::vector<double> p{1, 2, 3, 4};
    const std::vector<double> p10{10, 20, 30, 40}; // same distribution, other counts
    CHECK(m::jensenShannon(p, p10) == doctest::Approx(0.0));
    const std::vector<double> a{1, 0, 0, 0};
    const std::vector<double> b{0, 0, 5, 0};
    CHECK(m::jensenShannon(a, b) == doctest::Approx(1.0)); // disjoint supports
    // (1, 0) vs (1/2, 1/2): m = (3/4, 1/4); JS = 1/2 log2(4/3) + 1/4 log2(2/3) + 1/4 log2 2.
    const std::vector<double> c{1, 0};
    const std::vector<double> e{1, 1};
    const double expected =
        0.5 * std::log2(4.0 / 3.0) + 0.25 * std::log2(2.0 / 3.0) + 0.25 * std::log2(2.0);
    CHECK(m::jensenShannon(c, e) == doctest::Approx(expected));
    CHECK(m::jensenShannon(c, e) == doctest::Approx(m::jensenShannon(e, c)));
    CHECK(std::isnan(m::jensenShannon(std::vector<double>{0, 0}, e)));
}

TEST_CASE("metrics: imitation distance, identical move distributions have divergence 0") {
    m::MoveCounts npc;
    m::MoveCounts demo;
    const int s0 = m::situationIndex(Dir::E, 1, false);
    const int s1 = m::situationIndex(Dir::N, 0, true);
    for (int i = 0; i < 3; ++i) {
        npc.add(s0, Dir::E);
        demo.add(s0, Dir::E);
        demo.add(s0, Dir::E); // twice as many samples, the same distribution
    }
    npc.add(s1, Dir::W);
    demo.add(s1, Dir::W);
    npc.add(s1, Dir::None); // standing still: not a move of the four, the fifth of five
    CHECK(m::imitationDistance(npc, demo, 4) == doctest::Approx(0.0));
    CHECK(m::imitationDistance(npc, demo) > 0.0); // five moves by default: the stand counts

    // Disjoint moves in s1 only. Weights: s0 = (3/4 + 6/7) / 2, s1 = (1/4 + 1/7) / 2.
    m::MoveCounts other = demo;
    other.n[static_cast<std::size_t>(s1)] = {0, 1, 0, 0}; // E instead of W
    const double w0 = (3.0 / 4 + 6.0 / 7) / 2;
    const double w1 = (1.0 / 4 + 1.0 / 7) / 2;
    CHECK(m::imitationDistance(npc, other, 4) == doctest::Approx(w1 / (w0 + w1)));

    // A situation only one side has moves in does not count.
    m::MoveCounts extra = demo;
    extra.add(m::situationIndex(Dir::S, 2, false), Dir::S);
    CHECK(m::imitationDistance(npc, extra, 4) == doctest::Approx(0.0));
    CHECK(std::isnan(m::imitationDistance(npc, m::MoveCounts{})));
}

TEST_CASE("metrics: imitation distance with standing as a fifth move") {
    const int s0 = m::situationIndex(Dir::E, 1, false);
    const int s1 = m::situationIndex(Dir::W, 2, false);
    // a stands half the time in s0 and walks E otherwise; b walks E only. Over four moves they
    // are identical; over five, s0 compares (1/2, 1/2) with (1, 0) on (E, stand).
    m::MoveCounts a;
    m::MoveCounts b;
    for (int i = 0; i < 4; ++i) {
        a.add(s0, Dir::E);
        a.add(s0, Dir::None);
        b.add(s0, Dir::E);
        b.add(s0, Dir::E);
    }
    CHECK(a.n[static_cast<std::size_t>(s0)][m::MoveCounts::kStand] == doctest::Approx(4.0));
    CHECK(a.total(s0) == doctest::Approx(8.0));
    CHECK(a.total(s0, 4) == doctest::Approx(4.0));
    CHECK(m::imitationDistance(a, b, 4) == doctest::Approx(0.0));
    const double js = 0.5 * std::log2(4.0 / 3.0) + 0.25 * std::log2(2.0 / 3.0) + 0.25;
    CHECK(m::imitationDistance(a, b, 5) == doctest::Approx(js));
    // A situation where one side only stands: no moves of four, so it does not count there, but
    // it counts over five (JS 1: disjoint). Weights over five: s0 (8/9 + 8/16)/2 = 25/36,
    // s1 (1/9 + 8/16)/2 = 11/36.
    a.add(s1, Dir::None);
    for (int i = 0; i < 8; ++i) {
        b.add(s1, Dir::S);
    }
    CHECK(m::imitationDistance(a, b, 4) == doctest::Approx(0.0));
    CHECK(m::imitationDistance(a, b, 5) == doctest::Approx((25.0 * js + 11.0) / 36.0));
    // Only standing on one side at all: undefined over four moves, defined over five.
    m::MoveCounts idle;
    idle.add(s0, Dir::None);
    CHECK(std::isnan(m::imitationDistance(idle, b, 4)));
    CHECK(m::imitationDistance(idle, b, 5) > 0.0);
}

TEST_CASE("metrics: jitter, the share of moves that reverse the previous move") {
    using V = std::vector<Dir>;
    // A-B-A-B: every move after the first reverses the one before.
    CHECK(m::jitter(V{Dir::E, Dir::W, Dir::E, Dir::W}).share() == doctest::Approx(1.0));
    CHECK(m::jitter(V{Dir::E, Dir::W, Dir::E, Dir::W}).moves == 3);
    // A straight walk and a square never turn straight back.
    CHECK(m::jitter(V{Dir::N, Dir::N, Dir::N}).share() == doctest::Approx(0.0));
    CHECK(m::jitter(V{Dir::N, Dir::E, Dir::S, Dir::W, Dir::N}).share() == doctest::Approx(0.0));
    // Standing ticks are skipped: E, stand, stand, W is a reversal.
    const m::JitterCount j = m::jitter(V{Dir::E, Dir::None, Dir::None, Dir::W, Dir::W});
    CHECK(j.moves == 2);
    CHECK(j.reversals == 1);
    CHECK(j.share() == doctest::Approx(0.5));
    // No move, or a single one: nothing eligible.
    CHECK(std::isnan(m::jitter(V{Dir::None, Dir::None}).share()));
    CHECK(std::isnan(m::jitter(V{Dir::S}).share()));
    // A new match forgets the last move.
    m::JitterCount c;
    c.add(Dir::E);
    c.breakMatch();
    c.add(Dir::W);
    CHECK(c.moves == 0);
    c.add(Dir::E);
    CHECK(c.moves == 1);
    CHECK(c.reversals == 1);
}

TEST_CASE("metrics: stalemates, 200-tick windows without a throw while a line existed") {
    using F = m::TickFlags;
    // A tick sequence from runs of (length, thrown, line); built by push_back (GCC 12 at -O2
    // reports a false -Warray-bounds on vector::insert of these two-bool structs).
    struct Run {
        int n;
        bool thrown;
        bool line;
    };
    const auto seq = [](std::initializer_list<Run> runs) {
        std::vector<F> v;
        for (const Run& r : runs) {
            for (int i = 0; i < r.n; ++i) {
                v.push_back(F{r.thrown, r.line});
            }
        }
        return v;
    };
    CHECK(m::stalemates(seq({{199, false, true}})) == 0); // not a full window
    CHECK(m::stalemates(seq({{200, false, true}})) == 1);
    CHECK(m::stalemates(seq({{599, false, true}})) == 2);  // one per full 200 ticks of the stretch
    CHECK(m::stalemates(seq({{600, false, false}})) == 0); // no line: hiding is no stalemate
    // One line tick anywhere in the window is enough; a window without one does not count.
    CHECK(m::stalemates(seq({{150, false, false}, {1, false, true}, {249, false, false}})) == 1);
    CHECK(m::stalemates(seq({{200, false, false}, {199, false, false}, {1, false, true}})) == 1);
    // A throw ends the stretch: 150 + 150 ticks around a throw are two short stretches.
    CHECK(m::stalemates(seq({{150, false, true}, {1, true, true}, {150, false, true}})) == 0);
    CHECK(m::stalemates(seq({{250, false, true}, {1, true, true}, {400, false, true}})) == 3);
    CHECK(m::stalemates({}) == 0);
    CHECK(m::stalemates(seq({{30, false, true}}), 10) == 3); // the window is a parameter
}

TEST_CASE("metrics: a throwing line is a clear row or column within 12 cells") {
    CHECK(m::kLineRange == control::FsmController::Params{}.throwRange); // the FSM's range
    core::World w = openWorld();
    w.chars[core::kPlayer].pos = {2, 5};
    w.chars[core::kNpc].pos = {14, 5};
    CHECK(m::throwingLine(w)); // 12 cells
    w.chars[core::kNpc].pos = {15, 5};
    CHECK_FALSE(m::throwingLine(w)); // 13
    w.chars[core::kNpc].pos = {2, 13};
    CHECK(m::throwingLine(w)); // a column, 8 cells
    w.arena.setObstacle({2, 9}, true);
    CHECK_FALSE(m::throwingLine(w)); // blocked
    w.chars[core::kNpc].pos = {3, 6};
    CHECK_FALSE(m::throwingLine(w)); // diagonal
}

TEST_CASE("metrics: side share in the ball's frame, the left as seen facing the ball") {
    // A ball flying east comes from the west; facing west, the left hand is south.
    CHECK(m::leftOfBall(Dir::E) == Dir::S);
    CHECK(m::leftOfBall(Dir::W) == Dir::N);
    CHECK(m::leftOfBall(Dir::S) == Dir::W);
    CHECK(m::leftOfBall(Dir::N) == Dir::E);
    m::StyleCount c;
    c.add(Dir::E, Dir::S); // left of the ball; compass: not preferred (north)
    c.add(Dir::W, Dir::N); // left of the ball and compass-preferred
    c.add(Dir::N, Dir::E); // left of the ball; compass: not preferred (west)
    c.add(Dir::S, Dir::E); // right of the ball, not preferred
    c.add(Dir::E, Dir::E); // along the line: not a dodge
    CHECK(c.dodges == 4);
    CHECK(c.ballLeft == 3);
    CHECK(c.shareBall() == doctest::Approx(0.75));
    CHECK(c.share() == doctest::Approx(0.25));
    CHECK(std::isnan(m::StyleCount{}.shareBall()));
    // The two frames are independent: always dodging north is compass share 1, ball share 1/2
    // over E and W balls.
    m::StyleCount north;
    north.add(Dir::E, Dir::N);
    north.add(Dir::W, Dir::N);
    CHECK(north.share() == doctest::Approx(1.0));
    CHECK(north.shareBall() == doctest::Approx(0.5));
}

TEST_CASE("metrics: situations cover direction x distance band x threat exactly once") {
    std::vector<int> seen(m::kSituations, 0);
    for (Dir d : core::kDirs) {
        for (int band = 0; band < 3; ++band) {
            for (bool t : {false, true}) {
                const int s = m::situationIndex(d, band, t);
                REQUIRE(s >= 0);
                REQUIRE(s < m::kSituations);
                ++seen[static_cast<std::size_t>(s)];
            }
        }
    }
    for (int n : seen) {
        CHECK(n == 1);
    }
    CHECK(m::distanceBand(4) == 0);
    CHECK(m::distanceBand(5) == 1);
    CHECK(m::distanceBand(10) == 1);
    CHECK(m::distanceBand(11) == 2);
}

TEST_CASE("metrics: situation of a world, a ball on self's row flying at it is a threat") {
    // Row 5, x = 0..14:   . . P . . . . . . . N . . . b   (b: the player's ball, flying W)
    core::World w = openWorld();
    w.chars[core::kPlayer].pos = {2, 5};
    w.chars[core::kNpc].pos = {10, 5};
    CHECK(m::threatOnLine(w, core::kNpc) == Dir::None);
    CHECK(m::situationOf(w, core::kNpc) == m::situationIndex(Dir::W, 1, false));
    core::Ball b;
    b.pos = {14, 5};
    b.dir = Dir::W;
    b.owner = core::kPlayer;
    w.balls.push_back(b);
    CHECK(m::threatOnLine(w, core::kNpc) == Dir::W);
    CHECK(m::situationOf(w, core::kNpc) == m::situationIndex(Dir::W, 1, true));
    // The NPC's own ball is no threat to it; a ball flying away is none either.
    w.balls[0].owner = core::kNpc;
    CHECK(m::threatOnLine(w, core::kNpc) == Dir::None);
    w.balls[0].owner = core::kPlayer;
    w.balls[0].dir = Dir::E;
    CHECK(m::threatOnLine(w, core::kNpc) == Dir::None);
}

TEST_CASE("metrics: style share, sidesteps to the preferred side (N for E/W balls, W for N/S)") {
    CHECK(m::preferredSide(Dir::E) == Dir::N);
    CHECK(m::preferredSide(Dir::W) == Dir::N);
    CHECK(m::preferredSide(Dir::N) == Dir::W);
    CHECK(m::preferredSide(Dir::S) == Dir::W);
    m::StyleCount c;
    c.add(Dir::E, Dir::N);    // preferred
    c.add(Dir::W, Dir::N);    // preferred
    c.add(Dir::S, Dir::W);    // preferred
    c.add(Dir::E, Dir::S);    // the other side
    c.add(Dir::E, Dir::E);    // along the line: not a sidestep
    c.add(Dir::N, Dir::None); // standing: not a sidestep
    c.add(Dir::None, Dir::N); // no ball: not a dodge
    CHECK(c.dodges == 4);
    CHECK(c.preferred == 3);
    CHECK(c.share() == doctest::Approx(0.75));
    CHECK(std::isnan(m::StyleCount{}.share()));
}

TEST_CASE("metrics: summarize a hand-made trajectory of an NPC oscillating between two zones") {
    // The NPC steps back and forth across the border of zones (1,1) and (2,1) for 8 ticks while
    // the player stands still at (1,4): distances 9 and 8 against a safe distance of 8.
    const core::World w = openWorld();
    const agent::ZoneGrid zones(w.arena, 5);
    m::Trajectory t;
    const core::Vec2 west{9, 4};  // zone (1,1)
    const core::Vec2 east{10, 4}; // zone (2,1)
    REQUIRE(zones.zoneOf(west) == zones.zoneOf(cellInZone(1, 1)));
    REQUIRE(zones.zoneOf(east) == zones.zoneOf(cellInZone(2, 1)));
    for (int i = 0; i < 8; ++i) {
        const bool e = i % 2 == 0;
        m::Sample npc = at(e ? east : west, e ? Dir::E : Dir::W);
        npc.before = e ? west : east;
        t.samples[core::kNpc].push_back(npc);
        m::Sample player = at({1, 4});
        player.before = {1, 4};
        t.samples[core::kPlayer].push_back(player);
    }
    // A line (row 4, 8 cells) on every tick, one throw on tick 2: no 200-tick stretch.
    t.flags.assign(8, m::TickFlags{false, true});
    t.flags[2].thrown = true;
    t.samples[core::kNpc][3].threat = Dir::S; // moving W with a ball flying S: a preferred dodge
    t.ticks = 8;
    t.thrown = {4, 1};
    t.hitsTaken = {0, 1};
    t.ballEnds = {{core::kPlayer, 0, true, 0}, {core::kPlayer, 1, false, 2}};
    const m::Summary s = m::summarize(t, core::kNpc, zones, w.arena.freeCount(), 8.0);
    CHECK(s.hitRate == doctest::Approx(0.25));
    CHECK(s.hitsPer1000 == doctest::Approx(125.0));
    CHECK(std::isnan(s.opponentHitRate) == false);
    CHECK(s.opponentHitRate == doctest::Approx(0.0));
    CHECK(s.dodges.rate() == doctest::Approx(0.5));
    CHECK(s.stuck.index() == doctest::Approx(1.0));
    CHECK(s.stuck.changes == 6);
    CHECK(s.twoZoneShare == doctest::Approx(1.0));
    CHECK(s.zoneCoverage == doctest::Approx(2.0 / 25.0));
    CHECK(s.cellCoverage == doctest::Approx(2.0 / 375.0));
    CHECK(s.distanceDeviation == doctest::Approx((1.0 + 0.0) / 2.0)); // 9 and 8 cells
    CHECK(s.style.dodges == 1);
    CHECK(s.style.share() == doctest::Approx(1.0));
    CHECK(std::isnan(s.imitation4));            // the player never moved: no four-move distribution
    CHECK(s.imitation == doctest::Approx(1.0)); // over five: stands vs walks, disjoint
    CHECK(s.jitter.moves == 7);                 // A-B-A-B: every move reverses the last
    CHECK(s.jitter.share() == doctest::Approx(1.0));
    CHECK(s.meanDistance == doctest::Approx(8.5));
    CHECK(s.ballsAtPer1000 == doctest::Approx(500.0)); // 4 balls in 8 ticks
    CHECK(s.throwsPer1000 == doctest::Approx(125.0));
    CHECK(s.stalemates == 0);
    CHECK(s.standShare == doctest::Approx(0.0));
    CHECK(s.style.shareBall() == doctest::Approx(1.0)); // a ball flying S: facing N, W is left
    const m::Summary p = m::summarize(t, core::kPlayer, zones, w.arena.freeCount(), 8.0);
    CHECK(std::isnan(p.jitter.share())); // never moved
    CHECK(p.standShare == doctest::Approx(1.0));
    CHECK(p.meanDistance == doctest::Approx(8.5));
}

TEST_CASE("metrics: t quantiles, mean with 95% interval, Welch's t") {
    CHECK(m::tQuantile975(1) == doctest::Approx(12.7062));
    CHECK(m::tQuantile975(9) == doctest::Approx(2.2622));
    CHECK(m::tQuantile975(30) == doctest::Approx(2.0423));
    CHECK(m::tQuantile975(1e9) == doctest::Approx(1.96).epsilon(1e-3));
    // Between table entries the quantile lies between its neighbours and decreases.
    CHECK(m::tQuantile975(9.5) < m::tQuantile975(9));
    CHECK(m::tQuantile975(9.5) > m::tQuantile975(10));
    CHECK(m::tQuantile975(50) < m::tQuantile975(40));
    CHECK(m::tQuantile975(50) > m::tQuantile975(60));

    const std::vector<double> v{1, 2, 3, 4, 5, m::kUndefined};
    const m::MeanCi c = m::meanCi(v);
    CHECK(c.n == 5);
    CHECK(c.mean == doctest::Approx(3.0));
    CHECK(c.sd == doctest::Approx(std::sqrt(2.5)));
    CHECK(c.half == doctest::Approx(2.7764 * std::sqrt(2.5) / std::sqrt(5.0)));
    CHECK(std::isnan(m::meanCi(std::vector<double>{7}).half));
    CHECK(m::meanCi(std::vector<double>{7}).mean == doctest::Approx(7.0));

    // a: mean 2, var 1 (n 3); b: mean 5, var 4 (n 3): t = -3 / sqrt(1/3 + 4/3).
    const std::vector<double> a{1, 2, 3};
    const std::vector<double> b{3, 5, 7};
    const m::Welch wt = m::welch(a, b);
    CHECK(wt.t == doctest::Approx(-3.0 / std::sqrt(5.0 / 3.0)));
    const double df = (5.0 / 3) * (5.0 / 3) / ((1.0 / 9) / 2 + (16.0 / 9) / 2);
    CHECK(wt.df == doctest::Approx(df));
    CHECK(std::isinf(m::welch(std::vector<double>{1, 1}, std::vector<double>{0, 0}).t));
}
