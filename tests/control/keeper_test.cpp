// The keepers (keeperN, issue 16's distance demonstrators): the distance they keep from the FSM
// and from an opponent that does not chase, that they throw and dodge, that they do not stick in a
// corner, determinism, and their names (also on the command line).
#include "dodge/agent/agent_config.hpp"
#include "dodge/agent/learning_npc.hpp"
#include "dodge/agent/simulation.hpp"
#include "dodge/control/demonstrators.hpp"
#include "dodge/control/simple_controllers.hpp"
#include "dodge/core/query.hpp"
#include "dodge/core/world.hpp"
#include "support/run_binary.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <doctest/doctest.h>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace {

using dodge::control::Controller;
using dodge::control::Keeper;
using dodge::core::Command;
using dodge::core::Dir;
using dodge::core::kNpc;
using dodge::core::kPlayer;
using dodge::core::Vec2;
using dodge::core::World;

/** What a demonstrator did as the player over one run. */
struct Play {
    double meanDistance = 0;
    std::int64_t ticks = 0;
    std::int64_t thrown = 0;    ///< balls it threw
    std::int64_t ballsAtIt = 0; ///< balls the opponent threw
    std::int64_t hitsTaken = 0; ///< hits it took
    int longestCornerStay = 0;  ///< most consecutive ticks in one corner cell of the arena
    std::int64_t badThrows = 0; ///< throws not the way it faces after its move
    std::int64_t intoPath = 0;  ///< moves into an approaching ball's path (inBallPath, 1 tick)
    std::vector<Vec2> path;     ///< its cell after each tick
};

enum class Opponent {
    Fsm,     ///< the NPC of `dodgeball experiment`'s training: LearningNpc in Fsm mode
    Walker,  ///< RandomController that never throws: wanders, does not chase
    Thrower, ///< the sidestepper: keeps 5..10 cells and throws whenever in line (many balls)
};

/** `demo` as the player against `opponent` on the default arena (25 x 15, 6 obstacles, seed
 *  `seed`), matches restarted as they end (agent::play), `ticks` ticks. */
Play play(Controller& demo, Opponent opponent, std::uint64_t seed, int ticks) {
    dodge::core::GameConfig c;
    c.seed = seed;
    World w = dodge::core::makeWorld(c);
    const dodge::agent::AgentConfig cfg;
    dodge::agent::LearningNpc fsm(cfg, w.arena, seed + 1000);
    fsm.setMode(dodge::agent::Mode::Fsm);
    dodge::control::RandomController walker(seed + 100, false);
    dodge::control::Sidestepper thrower(seed + 7);
    Controller& npc = opponent == Opponent::Fsm      ? static_cast<Controller&>(fsm)
                      : opponent == Opponent::Walker ? static_cast<Controller&>(walker)
                                                     : static_cast<Controller&>(thrower);
    // Each of the player's commands is checked against the world it was decided on.
    struct Checked final : Controller {
        Controller& inner;
        Play& p;
        Checked(Controller& c, Play& out) : inner(c), p(out) {}
        Command decide(const World& w, int self) override {
            const Command cmd = inner.decide(w, self);
            const auto& me = w.chars[static_cast<std::size_t>(self)];
            if (cmd.throwDir != Dir::None) {
                p.badThrows += cmd.throwDir != (cmd.move != Dir::None ? cmd.move : me.facing);
            }
            if (cmd.move != Dir::None && dodge::core::canMove(w, self, cmd.move) &&
                dodge::core::inBallPath(w, self, dodge::core::stepFrom(me.pos, cmd.move), 1)) {
                ++p.intoPath;
            }
            return cmd;
        }
        std::string_view name() const override { return inner.name(); }
        void reset() override { inner.reset(); }
    };
    Play p;
    Checked checked(demo, p);
    const int right = w.arena.width() - 1;
    const int bottom = w.arena.height() - 1;
    std::int64_t distance = 0;
    int stay = 0;
    const auto stats = dodge::agent::play(
        w,
        checked,
        npc,
        nullptr,
        ticks,
        [&](const World& after, const std::array<Command, 2>&, const dodge::core::TickEvents&) {
            const Vec2 q = after.chars[kPlayer].pos;
            distance += dodge::core::manhattan(q, after.chars[kNpc].pos);
            const bool corner = (q.x == 0 || q.x == right) && (q.y == 0 || q.y == bottom);
            stay = !corner ? 0 : (!p.path.empty() && p.path.back() == q ? stay + 1 : 1);
            p.longestCornerStay = std::max(p.longestCornerStay, stay);
            p.path.push_back(q);
        });
    p.ticks = stats.ticks;
    p.meanDistance = static_cast<double>(distance) / static_cast<double>(stats.ticks);
    p.thrown = stats.thrown[kPlayer];
    p.ballsAtIt = stats.thrown[kNpc];
    p.hitsTaken = stats.hitsTaken[kPlayer];
    return p;
}

constexpr int kTicks = 3000;
constexpr std::uint64_t kSeeds = 5; // seeds 1..5

/** Pooled over seeds 1..5 for one demonstrator name against one opponent. */
struct Pooled {
    double meanDistance = 0; ///< mean over seeds of the per-run mean distance
    double minDistance = 1e9;
    double maxDistance = 0;
    double throwsPer1000 = 0;
    std::int64_t balls = 0;
    std::int64_t hits = 0;
    int longestCornerStay = 0;
    std::int64_t badThrows = 0;
    std::int64_t intoPath = 0;
    double hitRate() const {
        return balls == 0 ? 0.0 : static_cast<double>(hits) / static_cast<double>(balls);
    }
};

Pooled pooled(const std::string& name, Opponent opponent) {
    Pooled r;
    std::int64_t thrown = 0;
    for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
        auto d = dodge::control::makeDemonstrator(name, seed);
        REQUIRE(d);
        const Play p = play(*d, opponent, seed, kTicks);
        r.meanDistance += p.meanDistance / static_cast<double>(kSeeds);
        r.minDistance = std::min(r.minDistance, p.meanDistance);
        r.maxDistance = std::max(r.maxDistance, p.meanDistance);
        thrown += p.thrown;
        r.balls += p.ballsAtIt;
        r.hits += p.hitsTaken;
        r.longestCornerStay = std::max(r.longestCornerStay, p.longestCornerStay);
        r.badThrows += p.badThrows;
        r.intoPath += p.intoPath;
    }
    r.throwsPer1000 = static_cast<double>(thrown) * 1000.0 / static_cast<double>(kSeeds * kTicks);
    MESSAGE(name << ": distance " << r.meanDistance << " (seeds " << r.minDistance << ".."
                 << r.maxDistance << "), throws per 1000 ticks " << r.throwsPer1000
                 << ", hit per ball " << r.hitRate() << " (" << r.hits << "/" << r.balls
                 << "), longest corner stay " << r.longestCornerStay);
    return r;
}

using Run = dodge::test::BinaryRun;

Run runBinary(const std::string& args) {
    return dodge::test::runBinary(args, "keeper_test");
}

/** `text` with every `name` replaced by `NAME`. */
std::string masked(std::string text, const std::string& name) {
    for (std::size_t at = text.find(name); at != std::string::npos; at = text.find(name, at + 4)) {
        text.replace(at, name.size(), "NAME");
    }
    return text;
}

} // namespace

TEST_CASE("keeper: keeperN names 1..40, nothing else, not in the fixed list") {
    using dodge::control::keeperCells;
    CHECK(keeperCells("keeper1") == 1);
    CHECK(keeperCells("keeper4") == 4);
    CHECK(keeperCells("keeper10") == 10);
    CHECK(keeperCells("keeper14") == 14);
    CHECK(keeperCells("keeper40") == 40);
    for (const char* bad : {"keeper0",
                            "keeper41",
                            "keeperx",
                            "keeper",
                            "keeper04",
                            "keeper-4",
                            "keeper+4",
                            "keeper4x",
                            "keeper 4",
                            " keeper4",
                            "keeper4 ",
                            "Keeper4",
                            "kiter4",
                            "keeper99999999999999999999"}) {
        CAPTURE(bad);
        CHECK_FALSE(keeperCells(bad).has_value());
        CHECK(dodge::control::makeDemonstrator(bad, 1) == nullptr);
        CHECK_FALSE(dodge::control::isDemonstratorName(bad));
    }
    for (int n = Keeper::kMinCells; n <= Keeper::kMaxCells; ++n) {
        const std::string name = "keeper" + std::to_string(n);
        CAPTURE(name);
        auto d = dodge::control::makeDemonstrator(name, 3);
        REQUIRE(d);
        CHECK(d->name() == name);
        CHECK(dodge::control::isDemonstratorName(name));
        const auto* k = dynamic_cast<const Keeper*>(d.get());
        REQUIRE(k != nullptr);
        CHECK(k->cells() == n);
        CHECK(k->throwRange() == std::max(12, n + 2));
    }
    // The fixed names (the default set of `dodgeball experiment`) stay as they were, and every
    // one of them is still known; the help text names the family.
    for (const std::string_view n : dodge::control::demonstratorNames()) {
        CHECK(n.substr(0, 6) != "keeper");
        CHECK(dodge::control::isDemonstratorName(n));
    }
    CHECK_FALSE(dodge::control::isDemonstratorName("nobody"));
    const std::string text = dodge::control::demonstratorNamesText();
    CHECK(text.find("wallrunner, keyboard, keeperN (N = 1..40)") != std::string::npos);
}

TEST_CASE("keeper: an unknown keeper name gets the same error as any unknown demonstrator") {
    const Run known = runBinary("--headless --player keeper4 --ticks 5");
    CHECK(known.code == 0);
    for (const std::string bad : {"keeper0", "keeper41", "keeperx"}) {
        CAPTURE(bad);
        const Run nobodyPlayer = runBinary("--headless --player nobody --ticks 5");
        const Run player = runBinary("--headless --player " + bad + " --ticks 5");
        CHECK(player.code == 2);
        CHECK(player.code == nobodyPlayer.code);
        CHECK(player.err.find("'" + bad + "' is neither a demonstrator") != std::string::npos);
        CHECK(player.err.find("keeperN (N = 1..40)") != std::string::npos);
        CHECK(masked(player.err, bad) == masked(nobodyPlayer.err, "nobody"));
        const Run npc = runBinary("--headless --npc " + bad + " --ticks 5");
        CHECK(npc.code == 2);
        CHECK(masked(npc.err, bad) ==
              masked(runBinary("--headless --npc nobody --ticks 5").err, "nobody"));
        const std::string out = std::filesystem::temp_directory_path() / "dodge_keeper_exp";
        const Run nobodyExp =
            runBinary("experiment -q --demonstrator nobody --seeds 1 -o '" + out + "'");
        const Run exp =
            runBinary("experiment -q --demonstrator " + bad + " --seeds 1 -o '" + out + "'");
        CHECK(exp.code == 2);
        CHECK(exp.err == "dodgeball: --demonstrator: unknown demonstrator '" + bad + "'\n");
        CHECK(masked(exp.err, bad) == masked(nobodyExp.err, "nobody"));
    }
}

TEST_CASE("keeper: against the FSM, keeper4 and keeper10 keep their distance, keeper14 as far as "
          "the FSM lets anyone") {
    // 3000 ticks per seed, seeds 1..5, the NPC of the experiment's training (LearningNpc in Fsm
    // mode). Measured (Release, this commit): keeper4 4.39 (4.34..4.47), keeper10 9.06
    // (9.02..9.11), keeper14 9.96 (9.70..10.6), keeper40 (flees whenever closer than 39) 10.2.
    //
    // 14 cannot be kept from the FSM on the default arena: the FSM approaches whenever it is more
    // than 9 cells away (FsmController::Params::farDistance), one cell a tick, as fast as the
    // keeper can back off, so the distance stays above 10 only while the keeper has room to run
    // straight away; in a 25 x 15 arena it soon reaches a wall or corner and has to slide past
    // the FSM. Fleeing harder does not help (keeper40 keeps no more than keeper14), so the
    // honest target for keeper14 is the FSM's ceiling: at least 9.5, more than keeper10.
    // Against an opponent that does not chase, it keeps 14 (the next test).
    const Pooled k4 = pooled("keeper4", Opponent::Fsm);
    const Pooled k10 = pooled("keeper10", Opponent::Fsm);
    const Pooled k14 = pooled("keeper14", Opponent::Fsm);
    const Pooled k40 = pooled("keeper40", Opponent::Fsm);
    CHECK(std::abs(k4.meanDistance - 4) <= 1.5);
    CHECK(std::abs(k10.meanDistance - 10) <= 1.5);
    CHECK(k14.meanDistance >= 9.5);
    CHECK(k14.meanDistance > k10.meanDistance + 0.4);
    CHECK(k4.meanDistance + 3 < k10.meanDistance);
    // The ceiling: no keeper gets within 1.5 cells of 14 against the FSM.
    CHECK(k40.meanDistance < 14 - 1.5);
    for (const Pooled* k : {&k4, &k10, &k14}) {
        // It plays: it throws (measured 56, 9 and 15 per 1000 ticks), only the way it faces,
        // never steps into a ball's path, and does not stand in a corner: a cornered keeper
        // slides along the wall (measured: at most 1, 7 and 5 ticks in one corner cell).
        CHECK(k->throwsPer1000 > 1.0);
        CHECK(k->badThrows == 0);
        CHECK(k->intoPath == 0);
        CHECK(k->longestCornerStay <= 30);
    }
    // Dodging against the FSM, which throws little at them (49, 11 and 9 balls over the 5 runs):
    // keeper4 0.245 per ball. At 4 cells some balls come from 1-2 cells and cannot be dodged;
    // the brawler, which plays at 4 cells and reacts late, is hit by 0.68 of the FSM's balls and
    // the charger by all of them, the keyboard model (the fair yardstick) by 0.30.
    CHECK(k4.balls > 20);
    CHECK(k4.hitRate() <= 0.4);
}

TEST_CASE("keeper: against an opponent that does not chase, each keeps its N") {
    // A walker that wanders at random and never throws. Measured: keeper4 4.62, keeper10 9.87,
    // keeper14 13.75 (seeds 1..5).
    for (const int n : {4, 10, 14}) {
        CAPTURE(n);
        const Pooled k = pooled("keeper" + std::to_string(n), Opponent::Walker);
        CHECK(std::abs(k.meanDistance - n) <= 1.0);
        CHECK(k.longestCornerStay <= 30);
    }
}

TEST_CASE("keeper: dodges as well as the others that play at its distance") {
    // The sidestepper as the opponent: it throws whenever in line (no reaction delay, any facing),
    // so there are hundreds of balls to count. Measured over seeds 1..5 (hits / balls): keeper4
    // 33/529 = 0.062, keeper10 0/274, keeper14 0/540; in the same setup the sidestepper 2/420 =
    // 0.005, the kiter 0/800, the lefty 6/652, the keyboard model 40/935 = 0.043, the brawler
    // (4 cells, late reaction) 324/744 = 0.435. The bounds: keeper10 and keeper14 as good as the
    // middle-distance styles (<= 0.02, four times the sidestepper's rate); keeper4, which stands
    // where some balls come from 1-2 cells, <= 0.15, a third of the brawler's rate at the same
    // distance.
    const Pooled k4 = pooled("keeper4", Opponent::Thrower);
    const Pooled k10 = pooled("keeper10", Opponent::Thrower);
    const Pooled k14 = pooled("keeper14", Opponent::Thrower);
    const Pooled brawler = pooled("brawler", Opponent::Thrower);
    for (const Pooled* k : {&k4, &k10, &k14}) {
        CHECK(k->balls > 200);
        CHECK(k->intoPath == 0);
    }
    CHECK(k4.hitRate() <= 0.15);
    CHECK(k4.hitRate() < brawler.hitRate() / 3);
    CHECK(k10.hitRate() <= 0.02);
    CHECK(k14.hitRate() <= 0.02);
}

TEST_CASE("keeper: cornered by an opponent, it slides along the wall and gets away") {
    // An open arena, the keeper in the top-left corner, an idle opponent 7 cells away: no step
    // gains distance there, so it must pass the opponent along a wall to reach 14.
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
        CAPTURE(seed);
        dodge::core::GameConfig c;
        c.seed = seed;
        c.obstacles = 0;
        c.timeLimit = 0;
        c.scoreLimit = 0;
        World w = dodge::core::makeWorld(c);
        w.chars[kPlayer].pos = {0, 0};
        w.chars[kNpc].pos = {4, 3};
        Keeper k(14, seed);
        dodge::control::IdleController idle;
        int inCorner = 0;
        double late = 0;
        for (int t = 0; t < 300; ++t) {
            dodge::core::step(w, {k.decide(w, kPlayer), idle.decide(w, kNpc)});
            inCorner += w.chars[kPlayer].pos == Vec2{0, 0} ? 1 : 0;
            if (t >= 200) {
                late += dodge::core::manhattan(w.chars[kPlayer].pos, w.chars[kNpc].pos) / 100.0;
            }
        }
        CAPTURE(late);
        CHECK(inCorner <= 5);
        CHECK(std::abs(late - 14) <= 1.5);
    }
}

TEST_CASE("keeper: deterministic given the seed, and another seed plays another game") {
    for (const int n : {4, 10, 14}) {
        CAPTURE(n);
        Keeper a(n, 17);
        Keeper b(n, 17);
        Keeper other(n, 18);
        const Play pa = play(a, Opponent::Fsm, 9, 1000);
        const Play pb = play(b, Opponent::Fsm, 9, 1000);
        const Play po = play(other, Opponent::Fsm, 9, 1000);
        CHECK(pa.path == pb.path);
        CHECK(pa.path != po.path);
        // Not a fixed cycle: against a standing opponent it visits many cells.
        dodge::core::GameConfig c;
        c.seed = 9;
        c.obstacles = 0;
        c.timeLimit = 0;
        c.scoreLimit = 0;
        World w = dodge::core::makeWorld(c);
        Keeper k(n, 5);
        dodge::control::IdleController idle;
        std::vector<std::pair<int, int>> cells;
        for (int t = 0; t < 1000; ++t) {
            dodge::core::step(w, {k.decide(w, kPlayer), idle.decide(w, kNpc)});
            cells.emplace_back(w.chars[kPlayer].pos.x, w.chars[kPlayer].pos.y);
        }
        std::sort(cells.begin(), cells.end());
        cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
        CAPTURE(cells.size());
        CHECK(cells.size() >= 15);
    }
}
