// The one tick protocol (agent/tick_driver.hpp): its order, the match restart, the training
// trigger, and edits between ticks.
#include "dodge/agent/tick_driver.hpp"
#include "dodge/control/demonstrators.hpp"
#include "dodge/control/simple_controllers.hpp"

#include <doctest/doctest.h>
#include <string>
#include <vector>

using namespace dodge;

namespace {

/** Stands still; logs each decide with the tick of the world it was shown, and each reset. */
class Probe final : public control::Controller {
public:
    Probe(std::vector<std::string>& log, std::string name) : log_(log), name_(std::move(name)) {}
    core::Command decide(const core::World& world, int) override {
        log_.push_back(name_ + " decides at " + std::to_string(world.tick));
        return {};
    }
    std::string_view name() const override { return name_; }
    void reset() override { ++resets; }
    int resets = 0;

private:
    std::vector<std::string>& log_;
    std::string name_;
};

/** Moves north every tick (the zone level records a move only). */
class North final : public control::Controller {
public:
    core::Command decide(const core::World&, int) override {
        return {core::Dir::N, core::Dir::None};
    }
    std::string_view name() const override { return "north"; }
};

core::World openWorld() {
    core::GameConfig c;
    c.width = 25;
    c.height = 15;
    c.obstacles = 0;
    return core::makeWorld(c);
}

agent::AgentConfig paperConfig(int zones) {
    agent::AgentConfig cfg;
    cfg.state = agent::StateKind::Paper;
    cfg.zones = zones;
    return cfg;
}

} // namespace

TEST_CASE("tick driver: decide, observe, observer, then the training trigger, in that order") {
    std::vector<std::string> log;
    core::World w = openWorld();
    Probe player(log, "player");
    Probe npc(log, "npc");
    agent::LearningNpc learner(paperConfig(3), w.arena, 7); // watches; does not drive
    agent::TickDriver driver(w, player, npc, &learner);
    driver.setObserver(
        [&](const core::World& after, const agent::Commands&, const core::TickEvents&) {
            log.push_back("observed " + std::to_string(after.tick) + " ticks " +
                          std::to_string(learner.ticksObserved()));
        });
    driver.setTraining(3, [&] {
        log.push_back("solve");
        learner.computePolicy(w.tick);
    });
    std::vector<bool> trained;
    for (int t = 0; t < 5; ++t) {
        trained.push_back(driver.tick().trained);
    }
    CHECK(log == std::vector<std::string>{"player decides at 0",
                                          "npc decides at 0",
                                          "observed 1 ticks 1",
                                          "player decides at 1",
                                          "npc decides at 1",
                                          "observed 2 ticks 2",
                                          "player decides at 2",
                                          "npc decides at 2",
                                          "observed 3 ticks 3",
                                          "solve",
                                          "player decides at 3",
                                          "npc decides at 3",
                                          "observed 4 ticks 4",
                                          "player decides at 4",
                                          "npc decides at 4",
                                          "observed 5 ticks 5"});
    CHECK(trained == std::vector<bool>{false, false, true, false, false});
    CHECK(learner.hasPolicy());
    CHECK(w.tick == 5);
}

TEST_CASE("tick driver: without a training length, or without a learner, nothing is solved") {
    core::World w = openWorld();
    control::IdleController idle;
    North north;
    agent::LearningNpc learner(paperConfig(3), w.arena, 7);
    agent::TickDriver driver(w, idle, north, &learner);
    agent::TickDriver none(w, idle, north, nullptr);
    none.setTraining(1);
    for (int t = 0; t < 20; ++t) {
        CHECK_FALSE(driver.tick().trained);
        CHECK_FALSE(none.tick().trained);
    }
    CHECK_FALSE(learner.hasPolicy());
    CHECK(learner.ticksObserved() == 20); // only the driver with the learner fed it
    // The default trigger solves with computePolicy at the tick it fires.
    driver.setTraining(25);
    int firedAt = -1;
    for (int t = 0; t < 10; ++t) {
        firedAt = driver.tick().trained ? static_cast<int>(w.tick) : firedAt;
    }
    CHECK(firedAt == 45); // the world ticked 40 times (20 by each driver), then 5 more
    REQUIRE(learner.hasPolicy());
    CHECK(learner.zoneLevel().solved()->tickAtSolve == 45);
}

TEST_CASE("tick driver: the next match resets each controller once, the world's match moves on") {
    std::vector<std::string> log;
    core::World w = openWorld();
    Probe player(log, "player");
    Probe npc(log, "npc");
    agent::TickDriver driver(w, player, npc, nullptr);
    driver.tick();
    w.matchOver = true;
    const int match = w.match;
    driver.startNextMatch();
    CHECK(w.match == match + 1);
    CHECK_FALSE(w.matchOver);
    CHECK(w.matchTick == 0);
    CHECK(player.resets == 1);
    CHECK(npc.resets == 1);
}

TEST_CASE("tick driver: with auto-restart a tick that finds the match over starts the next one "
          "first, and without it the match stays over") {
    std::vector<std::string> log;
    core::World w = openWorld();
    Probe player(log, "player");
    Probe npc(log, "npc");
    agent::TickDriver driver(w, player, npc, nullptr);
    driver.tick();
    w.matchOver = true;
    const int match = w.match;
    driver.tick(); // off (the default): the caller restarts
    CHECK(w.match == match);
    CHECK(w.matchOver);
    CHECK(player.resets == 0);
    driver.setAutoRestart(true);
    driver.tick();
    CHECK(w.match == match + 1);
    CHECK_FALSE(w.matchOver);
    CHECK(w.matchTick == 1); // restarted, then this tick played in the new match
    CHECK(player.resets == 1);
    CHECK(npc.resets == 1);
    driver.tick(); // not over: no restart
    CHECK(w.match == match + 1);
    CHECK(player.resets == 1);
}

TEST_CASE("tick driver: a state edited between ticks is encoded afresh") {
    // The learner reuses the state it encoded after a tick as the next tick's state before,
    // guarded by a fingerprint (tick, positions, ball count) that cannot see a ball moved by an
    // edit: the edit goes through the driver, which has the state encoded again.
    core::World w = openWorld();
    w.chars[0].pos = {20, 2};
    w.chars[1].pos = {10, 9};
    w.balls.push_back(core::Ball{{22, 13}, core::Dir::N, core::kPlayer, 0});
    agent::AgentConfig cfg = paperConfig(5);
    cfg.zoneRecord = agent::RecordRule::Tick;
    cfg.source = agent::Source::Own;
    agent::LearningNpc learner(cfg, w.arena, 7);
    control::IdleController idle;
    North north;
    agent::TickDriver driver(w, idle, north, &learner);
    driver.tick();
    REQUIRE(w.balls.size() == 1);
    const agent::MdpLevel& level = learner.zoneLevel();
    CHECK_FALSE(level.encoder().threatened(level.encoder().encode(w, core::kNpc)));
    driver.edit([](core::World& world) {
        // A player ball two cells east of the NPC, flying away: the threat bit is set.
        world.balls[0].pos = {world.chars[1].pos.x + 2, world.chars[1].pos.y};
        world.balls[0].dir = core::Dir::E;
    });
    const int s0 = level.encoder().encode(w, core::kNpc);
    REQUIRE(level.encoder().threatened(s0));
    driver.tick();
    const int s1 = level.encoder().encode(w, core::kNpc);
    CHECK(level.experience().count(static_cast<std::size_t>(s0),
                                   core::index(core::Dir::N),
                                   static_cast<std::size_t>(s1)) == 1.0);
    CHECK(level.experience().recordCount() == 2);
}

TEST_CASE("tick driver: a trained game plays as the protocol written out by hand") {
    // decide (player first), beginTick, step, endTick, the trigger; restart at a match end.
    struct Game {
        core::World w;
        std::unique_ptr<control::Controller> player;
        agent::LearningNpc npc;
        explicit Game(const agent::AgentConfig& cfg)
            : w(core::makeWorld(core::GameConfig{})), player(control::makeDemonstrator("kiter", 3)),
              npc(cfg, w.arena, 11) {}
    };
    const agent::AgentConfig cfg = paperConfig(5);
    constexpr std::int64_t kTrain = 600;
    constexpr int kTicks = 3000;
    Game a(cfg);
    Game b(cfg);
    agent::TickDriver driver(a.w, *a.player, a.npc, &a.npc);
    driver.setTraining(kTrain);
    int matches = 0;
    for (int t = 0; t < kTicks; ++t) {
        if (a.w.matchOver) {
            driver.startNextMatch();
            ++matches;
        }
        driver.tick();
        if (b.w.matchOver) {
            core::startNextMatch(b.w);
            b.player->reset();
            b.npc.reset();
        }
        const agent::Commands cmds{b.player->decide(b.w, core::kPlayer),
                                   b.npc.decide(b.w, core::kNpc)};
        b.npc.beginTick(b.w);
        const core::TickEvents ev = core::step(b.w, cmds);
        b.npc.endTick(b.w, cmds, ev);
        if (!b.npc.hasPolicy() && b.npc.ticksObserved() >= kTrain) {
            b.npc.computePolicy(b.w.tick);
        }
        REQUIRE(a.w.rng.state() == b.w.rng.state());
        REQUIRE(a.w.chars[0].pos == b.w.chars[0].pos);
        REQUIRE(a.w.chars[1].pos == b.w.chars[1].pos);
    }
    CHECK(matches > 0); // the restart ran
    CHECK(a.npc.hasPolicy());
    CHECK(a.npc.observations() == b.npc.observations());
    CHECK(a.npc.policyMoves() == b.npc.policyMoves());
    CHECK(a.npc.policyMoves() > 0);
    CHECK(a.w.chars[0].score == b.w.chars[0].score);
    CHECK(a.w.chars[1].score == b.w.chars[1].score);
}
