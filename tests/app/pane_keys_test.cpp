// The debug pane's view keys, shared by the game and the replay (app/pane_keys.hpp).
#include "dodge/app/pane_keys.hpp"

#include <doctest/doctest.h>

using dodge::ui::PaneCommand;

namespace {

struct Fixture {
    dodge::core::World world = dodge::core::makeWorld(dodge::core::GameConfig{});
    dodge::agent::AgentConfig cfg;
    std::unique_ptr<dodge::agent::LearningNpc> npc;
    dodge::agent::DebugView view;
    explicit Fixture(dodge::agent::StateKind state) {
        cfg.state = state;
        npc = std::make_unique<dodge::agent::LearningNpc>(cfg, world.arena, 1);
    }
    /** The flashed message ("" when none), or nullopt when the command was not applied. */
    std::optional<std::string> apply(PaneCommand c) {
        std::string flashed;
        int flashes = 0;
        const bool applied =
            dodge::app::applyPaneViewCommand(c, view, *npc, world, [&](std::string m) {
                flashed = std::move(m);
                ++flashes;
            });
        CHECK(flashes <= 1);
        CHECK((flashes == 0 || !flashed.empty())); // nothing to say: no flash at all
        return applied ? std::optional<std::string>(flashed) : std::nullopt;
    }
};

} // namespace

TEST_CASE("pane view keys: the view's commands are applied, the others left to the caller") {
    Fixture f(dodge::agent::StateKind::Ego);
    for (const PaneCommand c : {PaneCommand::None,
                                PaneCommand::Toggle,
                                PaneCommand::Step,
                                PaneCommand::Sweep,
                                PaneCommand::Converge,
                                PaneCommand::ResetValues}) {
        CHECK_FALSE(f.apply(c).has_value());
    }
    CHECK(f.apply(PaneCommand::Numbers) == std::string());
    CHECK(f.view.numbers());
    CHECK(f.apply(PaneCommand::Visits) == std::string());
    CHECK(f.view.showVisits());
    CHECK(f.apply(PaneCommand::Level) == std::string("pane: ego level (cells: how to dodge)"));
    CHECK(f.view.level() == dodge::agent::ViewLevel::Ego);
    CHECK(f.apply(PaneCommand::Level) ==
          std::string("pane: zone level (the paper's state: where to go)"));
    CHECK(f.apply(PaneCommand::Ball) == std::string("slice: no threat"));
    CHECK(f.view.snapshot(*f.npc, f.world).ball == dodge::agent::BallSlice::Off);
    CHECK(f.apply(PaneCommand::Follow) == std::string("pane follows the game"));
    CHECK(f.view.snapshot(*f.npc, f.world).ball == dodge::agent::BallSlice::Live);
}

TEST_CASE("pane view keys: the paper's state has no ego level to switch to") {
    Fixture f(dodge::agent::StateKind::Paper);
    CHECK(f.apply(PaneCommand::Level) == std::string("the paper's state has only the zone level"));
    CHECK(f.view.level() == dodge::agent::ViewLevel::Zone);
}

TEST_CASE("pane extras: the game shows the training progress, a replay the online status always") {
    dodge::app::Session::Options so;
    so.trainTicks = 100;
    so.klThreshold = 0; // no online trigger: the game hides the online status until a solve
    {
        const dodge::app::Session s(so);
        const dodge::ui::PaneExtras game = paneExtras(s, dodge::app::PaneOwner::Game);
        CHECK(game.training == "train 0/100");
        CHECK_FALSE(game.online);
        const dodge::ui::PaneExtras replay = paneExtras(s, dodge::app::PaneOwner::Replay);
        CHECK(replay.training.empty());
        CHECK(replay.online);
        CHECK(replay.curve == game.curve);
        CHECK(replay.threshold == 0);
    }
    so.trainTicks = 0;
    so.klThreshold = 0.5;
    const dodge::app::Session s(so);
    const dodge::ui::PaneExtras game = paneExtras(s, dodge::app::PaneOwner::Game);
    CHECK(game.training == "press c"); // no training deadline: only the key solves
    CHECK(game.online);
    CHECK(game.threshold == 0.5);
}

TEST_CASE("pane keys: o steps one tick only while paused, in the game and the replay") {
    bool stepOnce = false;
    std::string flashed;
    const auto flash = [&](std::string m) { flashed = std::move(m); };
    dodge::app::stepWhilePaused(false, stepOnce, flash);
    CHECK_FALSE(stepOnce);
    CHECK(flashed == "o steps one tick while paused: p pauses");
    flashed.clear();
    dodge::app::stepWhilePaused(true, stepOnce, flash);
    CHECK(stepOnce);
    CHECK(flashed.empty());
}
