// DebugView: the value / policy / visit maps the debug pane shows, the slice keys, and value
// iteration stepped sweep by sweep, on a small hand-built model whose good zone is known.
#include "dodge/agent/debug_view.hpp"
#include "dodge/agent/ego_encoder.hpp"
#include "dodge/agent/paper_encoder.hpp"
#include "support/board.hpp"
#include "support/zone_teaching.hpp"

#include <cmath>
#include <doctest/doctest.h>
#include <set>
#include <string>

using namespace dodge;
using agent::BallSlice;
using agent::DebugView;
using agent::ViewLevel;
using core::Dir;

namespace {

constexpr int kGood = 0; ///< zone (0, 0): the corner where the reward is

/** A 9x9 open arena cut into 3x3 zones, the player in zone 4 (the centre), the NPC in zone 8. */
core::World smallWorld() {
    core::GameConfig g = test::BoardOptions::plainConfig();
    g.width = 9;
    g.height = 9;
    core::World w = core::makeWorld(g);
    w.chars[core::kPlayer].pos = {4, 4};
    w.chars[core::kNpc].pos = {7, 7};
    w.balls.clear();
    return w;
}

agent::AgentConfig paperConfig() {
    agent::AgentConfig c;
    c.state = agent::StateKind::Paper;
    c.zones = 3;
    return c;
}

/** teachZones() into the NPC's zone level, the reward in kGood. */
void teach(agent::LearningNpc& npc, int playerZone) {
    test::teachZones(npc.zoneLevel().experience(), npc.zoneEncoder(), playerZone, kGood);
}

int distanceToGood(const agent::ZoneGrid& zones, int z) {
    return zones.zoneDistance(z, kGood);
}

} // namespace

TEST_CASE("The zone map ranks zones by value and its arrows are the NPC's policy") {
    const core::World w = smallWorld();
    agent::LearningNpc npc(paperConfig(), w.arena, 1);
    teach(npc, 4);
    npc.computePolicy(0);
    REQUIRE(npc.hasPolicy());

    const DebugView view;
    const agent::DebugSnapshot snap = view.snapshot(npc, w);
    const agent::ValueMap& map = snap.map;
    const agent::ZoneGrid& zones = npc.zoneEncoder().zones();
    REQUIRE(map.level == ViewLevel::Zone);
    REQUIRE(map.width == 3);
    REQUIRE(map.height == 3);
    CHECK(map.hasValues);
    CHECK(map.npc == core::Vec2{2, 2});
    CHECK(map.player == core::Vec2{1, 1});
    CHECK(map.cursor == map.npc);
    CHECK(snap.cursorFollows);

    const agent::SolvedPolicy& solved = *npc.zoneLevel().solved();
    for (int z = 0; z < 9; ++z) {
        const agent::MapEntry& e = map.at(zones.zx(z), zones.zy(z));
        INFO("zone " << z);
        CHECK(e.state == npc.zoneEncoder().compose({z, 4, false}));
        CHECK(e.value == doctest::Approx(solved.values[e.state]));
        CHECK(e.visits == doctest::Approx(20.0));
        CHECK(e.sure);
        CHECK(e.arrow == npc.zoneLevel().act(e.state, true));
        if (z != kGood) {
            // The arrow leads one zone closer to the good corner.
            CHECK(distanceToGood(zones, zones.neighbour(z, e.arrow)) ==
                  distanceToGood(zones, z) - 1);
        }
    }
    // Values fall strictly with the distance to the good zone.
    for (int a = 0; a < 9; ++a) {
        for (int b = 0; b < 9; ++b) {
            if (distanceToGood(zones, a) < distanceToGood(zones, b)) {
                CHECK(map.at(zones.zx(a), zones.zy(a)).value >
                      map.at(zones.zx(b), zones.zy(b)).value);
            }
        }
    }
    CHECK(map.maxValue == doctest::Approx(map.at(0, 0).value));
    CHECK(map.minValue == doctest::Approx(map.at(2, 2).value));

    // The cursor (on the NPC) shows all four Q-values; the policy's action is their argmax.
    const agent::CursorInfo& c = snap.cursor;
    REQUIRE(c.hasQ);
    CHECK(c.state == map.at(2, 2).state);
    for (int a = 0; a < 4; ++a) {
        CHECK(c.q[static_cast<std::size_t>(a)] == doctest::Approx(solved.q(c.state, a)));
        CHECK(c.visits[static_cast<std::size_t>(a)] == doctest::Approx(5.0));
    }
    CHECK((c.arrow == Dir::N || c.arrow == Dir::W));

    // Solver status: the last solve's figures.
    CHECK(snap.solver.available);
    CHECK_FALSE(snap.solver.stepping);
    CHECK(snap.solver.sweeps == solved.sweeps);
    CHECK(snap.solver.converged);
    CHECK(snap.solver.bound == doctest::Approx(2 * 1e-6 * 0.95 / 0.05));
    CHECK(snap.solver.observations == 9 * 4 * 5);
}

TEST_CASE("Without a policy the map has visits but no values or arrows") {
    const core::World w = smallWorld();
    agent::LearningNpc npc(paperConfig(), w.arena, 1);
    teach(npc, 4);
    const agent::DebugSnapshot snap = DebugView().snapshot(npc, w);
    CHECK_FALSE(snap.map.hasValues);
    CHECK_FALSE(snap.solver.available);
    CHECK(snap.map.maxVisits == doctest::Approx(20.0));
    for (const agent::MapEntry& e : snap.map.entries) {
        CHECK(e.arrow == Dir::None);
        CHECK(e.visits == doctest::Approx(20.0));
    }
}

TEST_CASE("Slice keys: the cursor pins the player's zone, t flips the threat, f follows") {
    const core::World w = smallWorld();
    agent::LearningNpc npc(paperConfig(), w.arena, 1);
    teach(npc, 4);
    teach(npc, 0);
    npc.computePolicy(0);
    const agent::PaperEncoder& enc = npc.zoneEncoder();
    DebugView view;

    // Move the cursor from the NPC's zone (2, 2) to (0, 0), clamped at the edge.
    for (int i = 0; i < 5; ++i) {
        view.moveCursor(Dir::W, npc, w);
        view.moveCursor(Dir::N, npc, w);
    }
    agent::DebugSnapshot snap = view.snapshot(npc, w);
    CHECK(snap.map.cursor == core::Vec2{0, 0});
    CHECK_FALSE(snap.cursorFollows);
    CHECK(snap.cursor.state == enc.compose({0, 4, false}));

    REQUIRE(view.pinPlayer(npc, w));
    snap = view.snapshot(npc, w);
    CHECK(snap.playerPinned);
    CHECK(snap.map.player == core::Vec2{0, 0});
    CHECK(snap.map.at(1, 2).state == enc.compose({7, 0, false}));

    CHECK(view.cycleBall() == BallSlice::Off);
    CHECK(view.cycleBall() == BallSlice::On);
    snap = view.snapshot(npc, w);
    CHECK(snap.map.at(1, 2).state == enc.compose({7, 0, true}));
    CHECK(enc.threatened(snap.map.at(2, 0).state));

    view.follow();
    snap = view.snapshot(npc, w);
    CHECK_FALSE(snap.playerPinned);
    CHECK(snap.ball == BallSlice::Live);
    CHECK(snap.cursorFollows);
    CHECK(snap.map.at(1, 2).state == enc.compose({7, 4, false}));
}

TEST_CASE("Live threat: a ball near the NPC sets the slice's threat bit") {
    core::World w = smallWorld();
    agent::LearningNpc npc(paperConfig(), w.arena, 1);
    w.balls.push_back(core::Ball{{7, 5}, Dir::S, core::kPlayer, 0});
    const agent::DebugSnapshot snap = DebugView().snapshot(npc, w);
    CHECK(snap.liveBall);
    for (const agent::MapEntry& e : snap.map.entries) {
        CHECK(npc.zoneEncoder().decode(e.state).threat);
    }
}

TEST_CASE("Stepping: after k sweeps the view shows V_k of a separately run solver") {
    const core::World w = smallWorld();
    agent::LearningNpc npc(paperConfig(), w.arena, 1);
    teach(npc, 4);
    const learning::Experience ex = test::taughtZones(npc, 4, kGood);
    learning::ValueIteration reference(
        learning::LaplaceModel(ex, 1.0 / static_cast<double>(ex.stateCount())),
        learning::meanRewards(ex),
        test::configSettings(npc.config()));

    DebugView view;
    view.enterStep(npc);
    REQUIRE(view.stepping());
    agent::DebugSnapshot snap = view.snapshot(npc, w);
    CHECK(snap.solver.stepping);
    CHECK(snap.solver.sweeps == 0);
    CHECK(snap.map.hasValues);
    CHECK(std::isinf(snap.solver.residual));
    for (const agent::MapEntry& e : snap.map.entries) {
        CHECK(e.value == 0.0);
        CHECK(e.arrow == Dir::None); // no argmax before the first sweep
    }

    bool sawChange = false;
    for (std::size_t k = 1; k <= 12; ++k) {
        const learning::Policy before = reference.policy();
        reference.step();
        view.stepOnce();
        snap = view.snapshot(npc, w);
        INFO("sweep " << k);
        REQUIRE(snap.solver.sweeps == k);
        CHECK(snap.solver.residual == doctest::Approx(reference.residual()));
        CHECK(snap.solver.recentResiduals.back() == doctest::Approx(reference.residual()));
        CHECK(snap.solver.recentResiduals.size() ==
              std::min<std::size_t>(k, DebugView::kRecentResiduals));
        for (const agent::MapEntry& e : snap.map.entries) {
            const auto s = static_cast<std::size_t>(e.state);
            CHECK(e.value == reference.values()[e.state]);
            CHECK(e.changed == (reference.policy()[s] != before[s]));
            sawChange = sawChange || e.changed;
            if (e.arrow != Dir::None) {
                CHECK(e.arrow == core::dirFromIndex(static_cast<int>(reference.policy()[s])));
            }
        }
    }
    CHECK(sawChange);

    // The stepped snapshot does not follow the live policy: nothing was solved for the NPC.
    CHECK_FALSE(npc.hasPolicy());

    const std::size_t ran = view.stepToConvergence();
    reference.solve();
    snap = view.snapshot(npc, w);
    CHECK(ran == reference.sweeps() - 12);
    CHECK(snap.solver.converged);
    CHECK(snap.solver.sweeps == reference.sweeps());
    for (const agent::MapEntry& e : snap.map.entries) {
        CHECK(e.value == reference.values()[e.state]);
    }
    // Converged, the stepped policy walks to the good zone as the solved one does. Zones with
    // two shortest ways (e.g. the centre: N or W) may show a tie (no arrow); on the edges next
    // to the corner's row and column the way is unique.
    const agent::ZoneGrid& zones = npc.zoneEncoder().zones();
    for (int z = 1; z < 9; ++z) {
        const agent::MapEntry& e = snap.map.at(zones.zx(z), zones.zy(z));
        INFO("zone " << z);
        const bool unique = zones.zx(z) == 0 || zones.zy(z) == 0;
        if (unique) {
            REQUIRE(e.arrow != Dir::None);
        }
        if (e.arrow != Dir::None) {
            CHECK(distanceToGood(zones, zones.neighbour(z, e.arrow)) ==
                  distanceToGood(zones, z) - 1);
        }
    }

    view.resetStep();
    snap = view.snapshot(npc, w);
    CHECK(snap.solver.sweeps == 0);
    CHECK(snap.solver.recentResiduals.empty());
    for (const agent::MapEntry& e : snap.map.entries) {
        CHECK(e.value == 0.0);
        CHECK_FALSE(e.changed);
    }
    view.leaveStep();
    CHECK_FALSE(view.stepping());
    CHECK_FALSE(view.snapshot(npc, w).solver.available);
}

TEST_CASE("The ego map: V(encode(world with the NPC at c)), obstacles and the player excluded") {
    test::BoardOptions opt;
    opt.ballOwner = core::kPlayer; // the ball is thrown at the NPC
    const core::World w = test::worldFromAscii(
        {
            ".........",
            "..#......",
            ".....<...",
            "....@....",
            "N........",
        },
        opt);
    agent::AgentConfig cfg; // the default ego state
    agent::LearningNpc npc(cfg, w.arena, 3);
    REQUIRE(npc.egoLevel() != nullptr);
    DebugView view;
    REQUIRE(view.toggleLevel(npc));
    CHECK(view.level() == ViewLevel::Ego);

    const auto& enc = static_cast<const agent::EgoEncoder&>(npc.egoLevel()->encoder());
    agent::DebugSnapshot snap = view.snapshot(npc, w);
    REQUIRE(snap.map.level == ViewLevel::Ego);
    REQUIRE(snap.map.width == 9);
    REQUIRE(snap.map.height == 5);
    CHECK(snap.map.npc == core::Vec2{0, 4});
    CHECK(snap.map.player == core::Vec2{4, 3});
    CHECK(snap.map.at(2, 1).obstacle);
    CHECK(snap.map.at(2, 1).state == -1);
    CHECK(snap.map.at(4, 3).state == -1);
    bool someThreat = false;
    for (int y = 0; y < 5; ++y) {
        for (int x = 0; x < 9; ++x) {
            const core::Vec2 c{x, y};
            if (!w.arena.free(c) || c == w.chars[core::kPlayer].pos) {
                continue;
            }
            core::World moved = w;
            moved.chars[core::kNpc].pos = c;
            INFO("cell " << x << "," << y);
            CHECK(snap.map.at(x, y).state == enc.encode(moved, core::kNpc));
            someThreat = someThreat || enc.threatened(snap.map.at(x, y).state);
        }
    }
    CHECK(someThreat); // cells in the ball's path see it coming
    // Ball slice On: a ball from the east on the NPC's line, two ticks away, in every cell.
    view.cycleBall();
    view.cycleBall();
    snap = view.snapshot(npc, w);
    const agent::EgoEncoder::Features f = enc.decode(snap.map.at(7, 0).state);
    CHECK(f.ball >= 2);
    CHECK(f.ballDir == Dir::W);
    CHECK(f.offset == 0);
    CHECK(f.eta == 2);
    CHECK(f.walls == 1); // only north is blocked, by the wall
    view.cycleBall();
    view.cycleBall(); // Off
    snap = view.snapshot(npc, w);
    CHECK(enc.decode(snap.map.at(7, 0).state).ball == 0);
    // The paper's state has no ego level.
    agent::LearningNpc paper(paperConfig(), w.arena, 3);
    DebugView pv;
    CHECK_FALSE(pv.toggleLevel(paper));
    CHECK(pv.level() == ViewLevel::Zone);
}

TEST_CASE("debug view: the snapshot says which rule moved the NPC, nothing while the FSM trains") {
    agent::AgentConfig cfg;
    cfg.mistakes = 0;
    cfg.fallback = false; // no data: without this the FSM falls back everywhere
    core::World w = test::worldFromAscii({"@...........",
                                          "............",
                                          "............",
                                          "............",
                                          "............",
                                          "..........N."});
    agent::LearningNpc npc(cfg, w.arena, 3);
    npc.setMode(agent::Mode::Mdp);
    (void)npc.decide(w, core::kNpc);
    CHECK(DebugView().snapshot(npc, w).moveRule.empty()); // no policy yet: the FSM trains
    npc.computePolicy(0);
    std::set<std::string> seen;
    for (int t = 0; t < 40; ++t) {
        const core::Command c = npc.decide(w, core::kNpc);
        const std::string rule = DebugView().snapshot(npc, w).moveRule;
        CHECK(rule == agent::moveSourceName(npc.lastSource()));
        seen.insert(rule);
        core::step(w, {core::Command{}, c});
    }
    // Calm, no style seen yet: the options' hold patrols, or a go; never the training FSM's.
    CHECK_FALSE(seen.count("fsm"));
    CHECK((seen.count("hold (patrols the zone)") || seen.count("go (to the next zone)")));
}
