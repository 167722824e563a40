// The player's calm style (CalmStyle), the option persistence weights, and what the hold does
// with them after watching a demonstrator.
#include "dodge/agent/calm_style.hpp"
#include "dodge/agent/learning_npc.hpp"
#include "dodge/agent/metrics.hpp"
#include "dodge/agent/simulation.hpp"
#include "dodge/control/demonstrators.hpp"
#include "dodge/core/query.hpp"
#include "dodge/persist/save_codec.hpp"
#include "dodge/persist/save_data.hpp"

#include <doctest/doctest.h>
#include <numeric>

using namespace dodge;
using agent::CalmStyle;

namespace {
double sum(const std::array<double, CalmStyle::kMoves>& p) {
    return std::accumulate(p.begin(), p.end(), 0.0);
}
} // namespace

TEST_CASE("CalmStyle: uniform with no data, a seen habit dominates, unseen cases back off") {
    CalmStyle style;
    const auto u = style.distribution(3, CalmStyle::kStand);
    CHECK(sum(u) == doctest::Approx(1.0));
    for (const double p : u) {
        CHECK(p == doctest::Approx(0.2));
    }
    // 70 moves east and 30 south in situation 3 after an east move.
    const int east = core::index(core::Dir::E);
    const int south = core::index(core::Dir::S);
    style.add(3, east, east, 70);
    style.add(3, east, south, 30);
    const auto p = style.distribution(3, east);
    CHECK(sum(p) == doctest::Approx(1.0));
    CHECK(p[static_cast<std::size_t>(east)] == doctest::Approx(0.7).epsilon(0.03));
    CHECK(p[static_cast<std::size_t>(south)] == doctest::Approx(0.3).epsilon(0.05));
    // The same situation after another move borrows the situation's habits (east > south > rest).
    const auto q = style.distribution(3, CalmStyle::kStand);
    CHECK(q[static_cast<std::size_t>(east)] > q[static_cast<std::size_t>(south)]);
    CHECK(q[static_cast<std::size_t>(south)] > q[CalmStyle::kStand]);
    // Another situation borrows the overall habits, and no move ever gets probability 0.
    const auto r = style.distribution(17, CalmStyle::kStand);
    CHECK(r[static_cast<std::size_t>(east)] >
          r[static_cast<std::size_t>(core::index(core::Dir::W))]);
    for (const double x : r) {
        CHECK(x > 0);
    }
    CHECK(style.total() == doctest::Approx(100));
    style.decay(0.5);
    CHECK(style.total() == doctest::Approx(50));
    CHECK(style.distribution(3, east)[static_cast<std::size_t>(east)] > 0.6);
}

TEST_CASE("CalmStyle: situations by direction and 3-cell distance bands, assign validates") {
    core::GameConfig g;
    g.obstacles = 0;
    core::World w = core::makeWorld(g);
    w.chars[0].pos = {2, 5};
    w.chars[1].pos = {12, 5}; // the opponent 10 cells east
    CHECK(CalmStyle::situationOf(w, 0) ==
          core::index(core::Dir::E) * CalmStyle::kBands + 10 / CalmStyle::kBandWidth);
    CHECK(CalmStyle::situationOf(w, 1) ==
          core::index(core::Dir::W) * CalmStyle::kBands + 10 / CalmStyle::kBandWidth);
    w.chars[1].pos = {22, 5}; // 20 cells: the open last band
    CHECK(CalmStyle::situationOf(w, 0) % CalmStyle::kBands == CalmStyle::kBands - 1);
    CHECK(CalmStyle::moved({3, 3}, {3, 2}) == core::Dir::N);
    CHECK(CalmStyle::moved({3, 3}, {3, 3}) == core::Dir::None);
    CHECK(CalmStyle::moved({3, 3}, {9, 9}) == core::Dir::None); // placed anew, not a move

    CalmStyle style;
    std::vector<double> bad(CalmStyle::kSize, 0.0);
    bad[5] = -1;
    CHECK_FALSE(style.assign(bad));
    CHECK_FALSE(style.assign(std::vector<double>(3, 1.0)));
    std::vector<double> good(CalmStyle::kSize, 0.0);
    good[7] = 4;
    CHECK(style.assign(good));
    CHECK(style.total() == doctest::Approx(4));
}

TEST_CASE("option persistence: relations, the weight formula, and counts checked on load") {
    using L = agent::MdpLevel;
    const int n = core::index(core::Dir::N);
    const int e = core::index(core::Dir::E);
    const int s = core::index(core::Dir::S);
    CHECK(L::relation(n, n) == L::Same);
    CHECK(L::relation(n, s) == L::Back);
    CHECK(L::relation(n, e) == L::Turn);
    CHECK(L::relation(n, agent::kHold) == L::Stop);
    agent::AgentConfig cfg;
    core::World w = core::makeWorld(core::GameConfig{});
    agent::LearningNpc npc(cfg, w.arena, 1);
    L& zone = npc.zoneLevel();
    CHECK(zone.persistence(L::Back) == doctest::Approx(1.0)); // no data: no weight
    CHECK(zone.setPersistenceCounts({10, 0, 4, 1, 5, 5, 4, 1}));
    CHECK(zone.persistence(L::Same) == doctest::Approx(11.0 / 6.0));
    CHECK(zone.persistence(L::Back) == doctest::Approx(1.0 / 6.0));
    CHECK(zone.persistence(L::Turn) == doctest::Approx(1.0));
    CHECK_FALSE(zone.setPersistenceCounts({-1, 0, 0, 0, 0, 0, 0, 0}));
    CHECK(zone.persistence(L::Same) == doctest::Approx(11.0 / 6.0)); // unchanged
}

TEST_CASE("the calm style and the persistence counts survive a save (format 1.5)") {
    agent::AgentConfig cfg;
    core::GameConfig g;
    core::World w = core::makeWorld(g);
    agent::LearningNpc npc(cfg, w.arena, 3);
    auto demo = control::makeDemonstrator("kiter", 5);
    npc.setMode(agent::Mode::Fsm);
    agent::play(w, *demo, npc, &npc, 3000);
    REQUIRE(npc.calmStyle().total() > 100);
    persist::SaveData d = persist::capture(npc, g);
    const persist::DecodeResult r = persist::decodeFile(persist::encodeFile(d));
    REQUIRE(r.data);
    const auto back = persist::restore(*r.data, w.arena, 3);
    CHECK(back->calmStyle().counts() == npc.calmStyle().counts());
    CHECK(back->zoneLevel().persistenceCounts() == npc.zoneLevel().persistenceCounts());
    // A 1.4 file has neither: it loads with both empty.
    const persist::DecodeResult old = persist::decodeFile(persist::encodeFile(d, 4));
    REQUIRE(old.data);
    const auto fresh = persist::restore(*old.data, w.arena, 3);
    CHECK(fresh->calmStyle().total() == 0);
    CHECK(fresh->zoneLevel().persistence(agent::MdpLevel::Back) == doctest::Approx(1.0));
}

TEST_CASE("after watching the sniper, the learned NPC moves like it, its holds never turn back") {
    // Imitation distance (standing included, the experiments' metric) to the demonstrator's own
    // moves in training: the learned NPC's below the FSM's on each of 3 seeds (measured at this
    // commit: about 0.15 against 0.56 over 4 seeds, `dodgeball experiment --demonstrator sniper`).
    for (int seed = 1; seed <= 3; ++seed) {
        agent::AgentConfig cfg;
        core::GameConfig g;
        g.seed = 300 + static_cast<std::uint64_t>(seed);
        core::World world = core::makeWorld(g);
        agent::LearningNpc npc(cfg, world.arena, 40 + static_cast<std::uint64_t>(seed));
        auto trainer = control::makeDemonstrator("sniper", 60 + static_cast<std::uint64_t>(seed));
        agent::metrics::MoveCounts demo;
        core::World before = world;
        npc.setMode(agent::Mode::Fsm);
        agent::play(world,
                    *trainer,
                    npc,
                    &npc,
                    8000,
                    [&](const core::World& after,
                        const std::array<core::Command, 2>&,
                        const core::TickEvents&) {
                        demo.add(agent::metrics::situationOf(before, 0),
                                 CalmStyle::moved(before.chars[0].pos, after.chars[0].pos));
                        before = after;
                    });
        npc.computePolicy(8000);
        std::array<double, 2> distance{};
        std::int64_t holdMoves = 0;
        std::int64_t holdBacks = 0;
        for (const agent::Mode mode : {agent::Mode::Fsm, agent::Mode::Mdp}) {
            core::World w = world;
            npc.reset();
            npc.setMode(mode);
            auto player =
                control::makeDemonstrator("sniper", 90 + static_cast<std::uint64_t>(seed));
            agent::metrics::MoveCounts moves;
            core::World b = w;
            core::Dir last = core::Dir::None;
            agent::play(w,
                        *player,
                        npc,
                        nullptr,
                        6000,
                        [&](const core::World& after,
                            const std::array<core::Command, 2>&,
                            const core::TickEvents& ev) {
                            const core::Dir m =
                                CalmStyle::moved(b.chars[1].pos, after.chars[1].pos);
                            moves.add(agent::metrics::situationOf(b, 1), m);
                            if (mode == agent::Mode::Mdp && m != core::Dir::None &&
                                npc.lastSource() == agent::LearningNpc::MoveSource::Hold) {
                                ++holdMoves;
                                holdBacks += last != core::Dir::None && m == core::opposite(last);
                            }
                            last =
                                ev.matchOver ? core::Dir::None : (m != core::Dir::None ? m : last);
                            b = after;
                        });
            distance[mode == agent::Mode::Fsm ? 0 : 1] =
                agent::metrics::imitationDistance(moves, demo);
        }
        INFO("seed " << seed << ": mdp " << distance[1] << ", fsm " << distance[0]);
        CHECK(distance[1] < distance[0]);
        CHECK(holdMoves > 100);
        CHECK(holdBacks == 0);
    }
}
