// The keyboard-model bot (a human's reaction and the space bar's facing rule), and fairness: it
// wins about half of its first matches against the game's default NPC.
#include "dodge/agent/learning_npc.hpp"
#include "dodge/agent/tick_driver.hpp"
#include "dodge/app/options.hpp"
#include "dodge/control/demonstrators.hpp"
#include "dodge/control/keyboard_model.hpp"
#include "dodge/core/world.hpp"
#include "support/board.hpp"

#include <doctest/doctest.h>
#include <memory>

namespace {

using dodge::control::KeyboardModel;
using dodge::core::Command;
using dodge::core::Dir;
using dodge::core::kNpc;
using dodge::core::kPlayer;
using dodge::core::World;
using dodge::test::worldFromAscii;

KeyboardModel::Params steady() {
    KeyboardModel::Params p;
    p.slipRate = 0.0;
    return p;
}

} // namespace

TEST_CASE("keyboard model: throws only the way it faces, 3 ticks after the chance appears") {
    for (std::uint64_t seed = 0; seed < 30; ++seed) {
        CAPTURE(seed);
        // The player 6 cells west of the NPC, facing E (its start facing): away from it.
        World w = worldFromAscii({"...............", "..N.....@......", "..............."}, {});
        REQUIRE(w.chars[kPlayer].facing == Dir::E);
        w.chars[kPlayer].facing = Dir::W;
        KeyboardModel bot(seed, steady());
        for (int t = 0; t < 3; ++t) {
            CHECK(bot.decide(w, kPlayer).throwDir == Dir::None); // still reacting
        }
        const Command c = bot.decide(w, kPlayer);
        CHECK(c.throwDir == Dir::W);
        CHECK(c.move == Dir::None); // already facing: it just presses space
        // Facing away, it must turn first: the throw goes with a step that way.
        World away = w;
        away.chars[kPlayer].facing = Dir::E;
        KeyboardModel turner(seed, steady());
        for (int t = 0; t < 3; ++t) {
            (void)turner.decide(away, kPlayer);
        }
        const Command turn = turner.decide(away, kPlayer);
        CHECK(turn.move == Dir::W);
        CHECK(turn.throwDir == Dir::W);
    }
}

TEST_CASE("keyboard model: made by name, over many ticks every throw goes the way it faces") {
    auto bot = dodge::control::makeDemonstrator("keyboard", 7);
    REQUIRE(bot != nullptr);
    CHECK(bot->name() == "keyboard");
    dodge::app::GameOptions o;
    World w = dodge::core::makeWorld(o.game);
    dodge::agent::LearningNpc npc(o.agent, w.arena, 7);
    int throws = 0;
    for (int t = 0; t < 3000; ++t) {
        if (w.matchOver) {
            dodge::core::startNextMatch(w);
            bot->reset();
            npc.reset();
        }
        const Dir before = w.chars[kPlayer].facing;
        const std::array<Command, 2> cmds{bot->decide(w, kPlayer), npc.decide(w, kNpc)};
        for (int side = 0; side < 2; ++side) {
            const Dir facing = side == kPlayer ? before : w.chars[kNpc].facing;
            const Command& c = cmds[static_cast<std::size_t>(side)];
            if (c.throwDir != Dir::None) {
                // Both sides under one rule: the move's direction, or the facing when standing.
                CHECK(c.throwDir == (c.move != Dir::None ? c.move : facing));
                throws += 1;
            }
        }
        (void)dodge::core::step(w, cmds);
    }
    CHECK(throws > 50);
}

TEST_CASE("keyboard model: wins 35-65% of first matches against the default NPC (fair throwing)" *
          doctest::test_suite("slow")) {
    // One match per seed, as `dodgeball --headless --player keyboard --seed S` plays it: the
    // default settings, FSM training for trainTicks, then the learned policy.
    constexpr int kMatches = 100;
    int won = 0;
    int lost = 0;
    for (int s = 1; s <= kMatches; ++s) {
        dodge::app::GameOptions o;
        o.game.seed = static_cast<std::uint64_t>(s);
        World w = dodge::core::makeWorld(o.game);
        auto player = dodge::control::makeDemonstrator("keyboard",
                                                       dodge::core::deriveSeed(o.game.seed, 0xbe));
        dodge::agent::LearningNpc npc(o.agent, w.arena, o.game.seed);
        npc.setMode(o.mode);
        dodge::agent::TickDriver driver(w, *player, npc, &npc);
        driver.setTraining(o.trainTicks);
        while (!w.matchOver) {
            driver.tick();
        }
        won += w.winner == kPlayer ? 1 : 0;
        lost += w.winner == kNpc ? 1 : 0;
    }
    const double share = static_cast<double>(won) / kMatches;
    MESSAGE("keyboard model won ", won, " lost ", lost, " of ", kMatches, " (", share, ")");
    CHECK(share >= 0.35);
    CHECK(share <= 0.65);
}

TEST_CASE("fair throwing: the learning NPC's reaction delay grows with its difficulty (mistakes)") {
    // One tick per full 10%: (share, expected reaction).
    for (const auto& [mistakes, expected] : {std::pair{0.0, 3},
                                             std::pair{0.085, 3},
                                             std::pair{0.099, 3},
                                             std::pair{0.1, 4},
                                             std::pair{0.2, 5},
                                             std::pair{0.5, 8}}) {
        CAPTURE(mistakes);
        dodge::agent::AgentConfig config;
        config.mistakes = mistakes;
        const int reaction = config.reactionTicks();
        CHECK(reaction == expected);
        // A corridor, the world held still: the NPC (training, FSM) throws on the first tick after
        // its reaction delay, towards the player it faces.
        const World w = worldFromAscii({"...............",
                                        "...............",
                                        "@......N.......",
                                        "...............",
                                        "..............."},
                                       {});
        config.zones = 2;
        dodge::agent::LearningNpc npc(config, w.arena, 3);
        int first = 0;
        for (int t = 1; t <= 20 && first == 0; ++t) {
            const Command c = npc.decide(w, kNpc);
            if (c.throwDir != Dir::None) {
                CHECK(c.throwDir == Dir::W);
                first = t;
            }
        }
        CHECK(first == reaction + 1);
    }
}

TEST_CASE("dynamic difficulty: the learned NPC's mistakes double per point of lead, halve per "
          "point behind") {
    dodge::agent::AgentConfig config;
    config.mistakes = 0.2;
    World w = dodge::core::makeWorld({});
    dodge::agent::LearningNpc npc(config, w.arena, 3);
    npc.computePolicy(0);
    npc.setMode(dodge::agent::Mode::Mdp);
    constexpr int kDecisions = 2000;
    const auto share = [&](int npcScore, int playerScore) {
        w.chars[kNpc].score = npcScore;
        w.chars[kPlayer].score = playerScore;
        int n = 0;
        for (int t = 0; t < kDecisions; ++t) {
            (void)npc.decide(w, kNpc);
            n += npc.lastSource() == dodge::agent::LearningNpc::MoveSource::Mistake ? 1 : 0;
        }
        return static_cast<double>(n) / kDecisions;
    };
    // Binomial standard errors at 2000 decisions: 0.009 at 0.2, 0.005 at 0.05.
    CHECK(share(0, 0) == doctest::Approx(0.2).epsilon(0.2));  // level: the difficulty's share
    CHECK(share(2, 1) == doctest::Approx(0.4).epsilon(0.15)); // one point up: twice
    CHECK(share(1, 3) == doctest::Approx(0.05).epsilon(0.4)); // two behind: a quarter
    // Nine up: capped at kMaxEaseLead points (4x), not every move.
    CHECK(share(9, 0) ==
          doctest::Approx(0.2 * (1 << dodge::agent::LearningNpc::kMaxEaseLead)).epsilon(0.1));
    npc.setMode(dodge::agent::Mode::Fsm);
    CHECK(share(0, 0) == 0.0); // the FSM has its own mistake rate, not the difficulty's
}

TEST_CASE("difficulty: a mistake is a late reaction, last tick's move again, never a random "
          "step") {
    // Every move a mistake (share 1 at a level score): whatever it decides, the NPC does what
    // it did the tick before. Moved east, it steps east again; stood, it stands.
    dodge::agent::AgentConfig config;
    config.mistakes = 1;
    World w = worldFromAscii({".............",
                              ".............",
                              "..@..........",
                              ".............",
                              "......N......",
                              ".............",
                              "............."},
                             {});
    dodge::agent::LearningNpc npc(config, w.arena, 9);
    npc.computePolicy(0);
    npc.setMode(dodge::agent::Mode::Mdp);
    (void)npc.decide(w, kNpc); // the first tick: nothing done before, so it stands
    CHECK(npc.lastSource() == dodge::agent::LearningNpc::MoveSource::Mistake);
    for (const Dir d : {Dir::E, Dir::S, Dir::W, Dir::N}) {
        CAPTURE(d);
        w.chars[kNpc].pos = dodge::core::stepFrom(w.chars[kNpc].pos, d); // what it did
        const Command c = npc.decide(w, kNpc);
        CHECK(npc.lastSource() == dodge::agent::LearningNpc::MoveSource::Mistake);
        CHECK(c.move == d);
    }
    for (int t = 0; t < 5; ++t) { // it stood: it stands
        CHECK(npc.decide(w, kNpc).move == Dir::None);
    }
    // --random-mistakes, the rule before: a random step, standing still or not.
    npc.mutableConfig().randomMistakes = true;
    std::array<int, 5> seen{};
    for (int t = 0; t < 200; ++t) {
        seen[dodge::core::index(npc.decide(w, kNpc).move)] += 1;
    }
    CHECK(seen[dodge::core::index(Dir::None)] == 0);
    for (const Dir d : dodge::core::kDirs) {
        CHECK(seen[dodge::core::index(d)] > 20);
    }
}

TEST_CASE("dynamic difficulty: a lead of the learned NPC delays its throws a tick per point") {
    // The player stands 6 cells west on the NPC's row, the NPC faces it with a ball ready: the
    // first throw comes once the chance has been in sight for more than the reaction delay.
    const auto firstThrow = [](int npcScore, int playerScore) {
        dodge::agent::AgentConfig config;
        config.mistakes = 1e-9; // the difficulty on (0 is none), without a mistake in 30 ticks
        World w = worldFromAscii(
            {"............", "............", ".@.....N....", "............", "............"});
        w.chars[kNpc].facing = Dir::W;
        w.chars[kNpc].score = npcScore;
        w.chars[kPlayer].score = playerScore;
        dodge::agent::LearningNpc npc(config, w.arena, 5);
        npc.computePolicy(0);
        npc.setMode(dodge::agent::Mode::Mdp);
        for (int t = 1; t <= 30; ++t) {
            const Command c = npc.decide(w, kNpc); // the world is not stepped: the chance stays
            if (c.throwDir != Dir::None) {
                CHECK(c.throwDir == Dir::W);
                return t;
            }
        }
        return -1;
    };
    const int reaction = dodge::agent::AgentConfig{}.fsm.reactionTicks; // + round(10 * 1e-9)
    CHECK(firstThrow(0, 0) == reaction + 1);
    CHECK(firstThrow(1, 4) == reaction + 1); // behind: no delay added
    CHECK(firstThrow(3, 1) == reaction + 3); // two points up: two ticks later
    CHECK(firstThrow(9, 0) == reaction + 1 + dodge::agent::LearningNpc::kMaxEaseLead); // capped
}
