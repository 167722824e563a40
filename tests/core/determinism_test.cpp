// Determinism: same seed and commands give the same world every tick; the PCG32 generator.
#include "dodge/control/demonstrators.hpp"
#include "dodge/control/fsm_controller.hpp"
#include "dodge/control/simple_controllers.hpp"
#include "dodge/core/rng.hpp"
#include "dodge/core/world.hpp"
#include "support/board.hpp"

#include <array>
#include <cstdint>
#include <doctest/doctest.h>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace {

using dodge::core::Command;
using dodge::core::GameConfig;
using dodge::core::Rng;
using dodge::core::TickEvents;
using dodge::core::World;
using dodge::test::render;

bool sameEvents(const TickEvents& a, const TickEvents& b) {
    if (a.moved != b.moved || a.threw != b.threw || a.hitsTaken != b.hitsTaken ||
        a.endedCount != b.endedCount || a.matchOver != b.matchOver || a.winner != b.winner) {
        return false;
    }
    for (int i = 0; i < a.endedCount; ++i) {
        const auto& x = a.ended[static_cast<std::size_t>(i)];
        const auto& y = b.ended[static_cast<std::size_t>(i)];
        if (x.owner != y.owner || x.id != y.id || x.hit != y.hit || x.closest != y.closest) {
            return false;
        }
    }
    return true;
}

std::unique_ptr<dodge::control::Controller> makeNpc(const std::string& name, std::uint64_t seed) {
    if (name == "fsm") {
        return std::make_unique<dodge::control::FsmController>(seed);
    }
    return dodge::control::makeDemonstrator(name, seed);
}

/** Chi-square statistic of observed counts against a uniform expectation. */
double chiSquare(const std::vector<std::int64_t>& counts, std::int64_t draws) {
    const double expected = static_cast<double>(draws) / static_cast<double>(counts.size());
    double chi = 0;
    for (const std::int64_t c : counts) {
        const double d = static_cast<double>(c) - expected;
        chi += d * d / expected;
    }
    return chi;
}

} // namespace

TEST_CASE("core: same seed and same controllers: equal worlds every tick for 5000 ticks") {
    for (const char* npc : {"sidestepper", "kiter", "charger", "random", "fsm"}) {
        const std::string npcName = npc;
        const std::uint64_t seed = 1000 + npcName.size();
        CAPTURE(npcName);
        CAPTURE(seed);
        GameConfig c;
        c.seed = seed;
        c.timeLimit = 600; // several matches, so restarts are covered too
        World a = dodge::core::makeWorld(c);
        World b = dodge::core::makeWorld(c);
        dodge::control::RandomController pa(dodge::core::deriveSeed(seed, 1));
        dodge::control::RandomController pb(dodge::core::deriveSeed(seed, 1));
        auto na = makeNpc(npcName, dodge::core::deriveSeed(seed, 2));
        auto nb = makeNpc(npcName, dodge::core::deriveSeed(seed, 2));
        REQUIRE(na);
        REQUIRE(nb);
        std::int64_t thrown = 0;
        std::int64_t hits = 0;
        int matches = 0;
        for (int t = 0; t < 5000; ++t) {
            if (a.matchOver) {
                REQUIRE(b.matchOver);
                dodge::core::startNextMatch(a);
                dodge::core::startNextMatch(b);
                pa.reset();
                pb.reset();
                na->reset();
                nb->reset();
                ++matches;
            }
            const std::array<Command, 2> ca{pa.decide(a, dodge::core::kPlayer),
                                            na->decide(a, dodge::core::kNpc)};
            const std::array<Command, 2> cb{pb.decide(b, dodge::core::kPlayer),
                                            nb->decide(b, dodge::core::kNpc)};
            REQUIRE(ca == cb);
            const TickEvents ea = dodge::core::step(a, ca);
            const TickEvents eb = dodge::core::step(b, cb);
            INFO("tick " << t << render(a) << render(b));
            REQUIRE(a == b);
            REQUIRE(sameEvents(ea, eb));
            thrown += (ea.threw[0] ? 1 : 0) + (ea.threw[1] ? 1 : 0);
            hits += ea.hitsTaken[0] + ea.hitsTaken[1];
        }
        // Not a vacuous run: balls flew, some hit, matches restarted.
        CHECK(thrown > 50);
        CHECK(hits > 0);
        CHECK(matches >= 5);
    }
}

TEST_CASE("core: a copied world replays identically, a different seed diverges") {
    GameConfig c;
    c.seed = 77;
    World a = dodge::core::makeWorld(c);
    dodge::control::RandomController p(3);
    dodge::control::RandomController n(4);
    std::vector<std::array<Command, 2>> cmds;
    for (int t = 0; t < 300; ++t) {
        cmds.push_back({p.decide(a, 0), n.decide(a, 1)});
        dodge::core::step(a, cmds.back());
    }
    // Replaying the same commands on a fresh world gives the same world.
    World b = dodge::core::makeWorld(c);
    for (const auto& cmd : cmds) {
        dodge::core::step(b, cmd);
    }
    CHECK(a == b);
    // A snapshot taken midway and stepped on matches too (a World copies everything).
    World s = dodge::core::makeWorld(c);
    for (std::size_t t = 0; t < 150; ++t) {
        dodge::core::step(s, cmds[t]);
    }
    World snap = s;
    for (std::size_t t = 150; t < cmds.size(); ++t) {
        dodge::core::step(snap, cmds[t]);
    }
    CHECK(snap == a);
    // Another seed: another layout or another generator, so another world.
    c.seed = 78;
    World d = dodge::core::makeWorld(c);
    for (const auto& cmd : cmds) {
        dodge::core::step(d, cmd);
    }
    CHECK_FALSE(d == a);
}

TEST_CASE("core: Rng is the reference PCG32 (portable output)") {
    // pcg32_srandom_r(&rng, 42, 54) from pcg-random.org's pcg32-demo: the published reference
    // sequence. The header promises PCG32 XSH RR so replays match on every platform; these
    // values pin the algorithm, not this build's behaviour.
    Rng rng(42, 54);
    const std::array<std::uint32_t, 6> reference{
        0xa15c02b7u, 0x7b47f409u, 0xba1d3330u, 0x83d2f293u, 0xbfa4784bu, 0xcbed606eu};
    for (const std::uint32_t v : reference) {
        CHECK(rng.next() == v);
    }
}

TEST_CASE("core: Rng: same seed agrees, different seeds and streams differ, copies continue") {
    for (std::uint64_t seed : {0ull, 1ull, 42ull, 0xffffffffffffffffull}) {
        CAPTURE(seed);
        Rng a(seed);
        Rng b(seed);
        for (int i = 0; i < 1000; ++i) {
            REQUIRE(a.next() == b.next());
        }
        CHECK(a == b);
        Rng c = a;
        for (int i = 0; i < 100; ++i) {
            REQUIRE(a.next() == c.next());
        }
    }
    for (std::uint64_t seed = 0; seed < 50; ++seed) {
        CAPTURE(seed);
        Rng a(seed);
        Rng b(seed + 1);
        Rng s(seed, 12345);
        int sameSeedNeighbour = 0;
        int sameStream = 0;
        for (int i = 0; i < 1000; ++i) {
            const std::uint32_t x = a.next();
            sameSeedNeighbour += x == b.next() ? 1 : 0;
            sameStream += x == s.next() ? 1 : 0;
        }
        CHECK(sameSeedNeighbour <= 1);
        CHECK(sameStream <= 1);
    }
    // deriveSeed: salts give different seeds, and it is a pure function.
    CHECK(dodge::core::deriveSeed(1, 0) == dodge::core::deriveSeed(1, 0));
    CHECK(dodge::core::deriveSeed(1, 0) != dodge::core::deriveSeed(1, 1));
    CHECK(dodge::core::deriveSeed(1, 0) != dodge::core::deriveSeed(2, 0));
}

TEST_CASE("core: Rng::below stays in range and is uniform (chi-square over 100k draws)") {
    constexpr std::int64_t kDraws = 100'000;
    SUBCASE("ranges") {
        Rng rng(9);
        for (const int n : {1, 2, 3, 5, 7, 10, 1000, std::numeric_limits<int>::max()}) {
            CAPTURE(n);
            for (int i = 0; i < 10'000; ++i) {
                const int v = rng.below(n);
                REQUIRE(v >= 0);
                REQUIRE(v < n);
            }
        }
    }
    SUBCASE("small n") {
        // 99.9% quantiles of chi-square: df 3: 16.27, df 6: 22.46, df 9: 27.88.
        const struct {
            int n;
            double bound;
        } cases[] = {{4, 16.27}, {7, 22.46}, {10, 27.88}};
        for (const auto& c : cases) {
            for (std::uint64_t seed : {1ull, 2ull, 3ull}) {
                CAPTURE(c.n);
                CAPTURE(seed);
                Rng rng(seed);
                std::vector<std::int64_t> counts(static_cast<std::size_t>(c.n), 0);
                for (std::int64_t i = 0; i < kDraws; ++i) {
                    ++counts[static_cast<std::size_t>(rng.below(c.n))];
                }
                const double chi = chiSquare(counts, kDraws);
                CAPTURE(chi);
                CHECK(chi < c.bound);
            }
        }
    }
    SUBCASE("a large n, where a plain modulo would be visibly biased") {
        // n = 3 * 2^29: `next() % n` would put twice as many draws in the lower two thirds of
        // [0, n) as in the top third. Three equal bins, df 2, 99.9% quantile 13.82.
        const int n = 3 * (1 << 29);
        Rng rng(5);
        std::vector<std::int64_t> counts(3, 0);
        for (std::int64_t i = 0; i < kDraws; ++i) {
            ++counts[static_cast<std::size_t>(rng.below(n) / (1 << 29))];
        }
        const double chi = chiSquare(counts, kDraws);
        CAPTURE(chi);
        CHECK(chi < 13.82);
    }
    SUBCASE("uniform() and chance()") {
        Rng rng(11);
        double sum = 0;
        int heads = 0;
        for (std::int64_t i = 0; i < kDraws; ++i) {
            const double u = rng.uniform();
            REQUIRE(u >= 0.0);
            REQUIRE(u < 1.0);
            sum += u;
            heads += rng.chance(0.3) ? 1 : 0;
            REQUIRE_FALSE(rng.chance(0.0));
            REQUIRE(rng.chance(1.0));
        }
        // Means: sd of the mean of U(0,1) over 1e5 is 0.0009; of a 0.3 coin 0.0014.
        CHECK(sum / static_cast<double>(kDraws) == doctest::Approx(0.5).epsilon(0.01));
        CHECK(static_cast<double>(heads) / static_cast<double>(kDraws) ==
              doctest::Approx(0.3).epsilon(0.03));
    }
}
