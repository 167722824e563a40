// The interactive layer without a terminal: app::Session's keys (handleKey, through the key
// table), the X path (resetLearning without a save), the background re-solve (Session::online)
// and the keyboard controller that drives the player.
#include "dodge/app/options.hpp"
#include "dodge/app/session.hpp"
#include "dodge/control/simple_controllers.hpp"
#include "dodge/ui/key_table.hpp"
#include "support/board.hpp"
#include "support/session_ticks.hpp"

#include <doctest/doctest.h>
#include <string>

using namespace dodge;
using test::tickSome;

namespace {

app::Session::Options smallSession(bool background = false) {
    app::Session::Options o;
    o.game = test::BoardOptions::plainConfig();
    o.game.width = 12;
    o.game.height = 8;
    o.game.seed = 5;
    o.agent.state = agent::StateKind::Paper;
    o.agent.zones = 3;
    o.trainTicks = 100;
    o.background = background;
    return o;
}

} // namespace

TEST_CASE("session keys: each of the table's session keys does what its help line says") {
    app::Session s(smallSession());
    REQUIRE(s.npc() != nullptr);
    tickSome(s, 20); // some observations, no policy yet

    // The mode keys: before a policy, each says the FSM still plays.
    const std::pair<int, agent::Mode> modes[] = {{'1', agent::Mode::Fsm},
                                                 {'2', agent::Mode::Mdp},
                                                 {'3', agent::Mode::MdpFsm},
                                                 {'4', agent::Mode::Hybrid}};
    for (const auto& [key, mode] : modes) {
        CAPTURE(static_cast<char>(key));
        const std::optional<std::string> msg = s.handleKey(key);
        REQUIRE(msg.has_value());
        CHECK(s.npc()->mode() == mode);
        CHECK(msg->find(std::string(agent::modeName(mode))) != std::string::npos);
        CHECK(msg->find("no policy yet") != std::string::npos);
    }
    // m cycles: hybrid -> fsm -> mdp.
    CHECK(s.handleKey('m').has_value());
    CHECK(s.npc()->mode() == agent::Mode::Fsm);
    CHECK(s.handleKey('m').has_value());
    CHECK(s.npc()->mode() == agent::Mode::Mdp);

    // c: a policy now, from the observations so far.
    REQUIRE_FALSE(s.npc()->hasPolicy());
    const std::uint64_t seen = s.npc()->observations();
    const std::optional<std::string> solved = s.handleKey('c');
    REQUIRE(solved.has_value());
    CHECK(s.npc()->hasPolicy());
    CHECK(*solved == "policy computed from " + std::to_string(seen) + " observations");
    CHECK(s.onlineStatus().solves == 1);
    const std::optional<std::string> mdp = s.handleKey('2');
    REQUIRE(mdp.has_value());
    CHECK(*mdp == "mode mdp"); // a policy exists now

    // + and -: mistakes up and down by 5 points, clamped at 0.
    const double m0 = s.npc()->config().mistakes;
    CHECK(s.handleKey('+').value_or("").find("easier") != std::string::npos);
    CHECK(s.npc()->config().mistakes == doctest::Approx(m0 + 0.05));
    CHECK(s.handleKey('-').value_or("").find("harder") != std::string::npos);
    CHECK(s.npc()->config().mistakes == doctest::Approx(m0));
    for (int i = 0; i < 40; ++i) {
        s.handleKey('-');
    }
    CHECK(s.npc()->config().mistakes == 0.0);
    CHECK(*s.handleKey('-') == "NPC mistakes 0% (harder)");

    // X alone does nothing (the loop asks y/n first); keys that are not the session's neither.
    const std::uint64_t before = s.npc()->observations();
    CHECK_FALSE(s.handleKey('X').has_value());
    CHECK(s.npc()->observations() == before);
    for (const int k : {int{'w'}, int{' '}, int{'v'}, int{'q'}, int{'g'}, int{'>'}}) {
        CHECK_FALSE(s.handleKey(k).has_value());
    }
    // Every key the table gives the session is consumed (X aside), and is in the help.
    for (const ui::KeyBinding& b : ui::keyTable()) {
        if (b.context == ui::KeyContext::Session && b.session != ui::SessionCommand::Reset) {
            CAPTURE(static_cast<char>(b.key));
            CHECK(s.handleKey(b.key).has_value());
        }
    }
    CHECK(s.keyHelp().size() == ui::keyHelp(ui::KeyContext::Session).size());
}

TEST_CASE("session: X, once confirmed and without a save, clears the learning and trains again") {
    app::Session s(smallSession());
    tickSome(s, 150); // past training: a policy
    REQUIRE(s.npc()->hasPolicy());
    REQUIRE(s.npc()->observations() > 0);
    CHECK(s.resetLearning() == "learning cleared: the FSM trains again");
    CHECK(s.npc()->observations() == 0);
    CHECK_FALSE(s.npc()->hasPolicy());
    CHECK(s.modeName().find("fsm") != std::string::npos);
    // The FSM trains for trainTicks again, then a policy is solved.
    tickSome(s, 40);
    CHECK_FALSE(s.npc()->hasPolicy());
    CHECK(s.npc()->observations() > 0);
    tickSome(s, 100);
    CHECK(s.npc()->hasPolicy());
}

TEST_CASE("session: the background re-solve submits when D reaches the threshold, and installs") {
    app::Session::Options o = smallSession(true);
    o.klThreshold = 1e-4; // any movement of the model is enough
    o.minSolveInterval = 10;
    app::Session s(o);
    tickSome(s, 101); // training ends: the first policy, on the game thread
    REQUIRE(s.npc()->hasPolicy());
    CHECK(s.onlineStatus().solves == 1);
    REQUIRE(s.npc()->zoneLevel().solved());
    CHECK(s.npc()->zoneLevel().solved()->stopRule == learning::StopRule::MaxNorm); // the paper's
    const std::int64_t firstTick = s.npc()->zoneLevel().solved()->tickAtSolve;

    // Keep playing (the player walks about): D grows, a solve is submitted, then installed.
    bool installed = false;
    for (int i = 0; i < 600 && !installed; ++i) {
        s.keyboard().pressMove(i % 40 < 20 ? core::Dir::E : core::Dir::W);
        tickSome(s, 1);
        s.waitForSolver();
        installed = s.onlineStatus().solves > 1;
    }
    REQUIRE(installed);
    tickSome(s, 1);
    const app::OnlineStatus st = s.onlineStatus();
    CHECK(st.threshold == o.klThreshold);
    CHECK(st.policyTick > firstTick);
    REQUIRE(s.npc()->zoneLevel().solved());
    // The worker's solve: solvePolicy, stopped by the span rule, with the policy's bound.
    const agent::SolvedPolicy& p = *s.npc()->zoneLevel().solved();
    CHECK(p.stopRule == learning::StopRule::Span);
    CHECK(p.bound == o.agent.epsilon);
    CHECK(p.tickAtSolve > firstTick);
}

TEST_CASE("keyboard controller: the last key before a tick, once, a throw goes the way it faces") {
    core::World w = core::makeWorld(test::BoardOptions::plainConfig());
    control::KeyboardController k;
    CHECK(k.name() == "keyboard");
    CHECK(k.decide(w, core::kPlayer).move == core::Dir::None); // nothing pressed: stand
    k.pressMove(core::Dir::N);
    k.pressMove(core::Dir::E); // the last press wins
    core::Command c = k.decide(w, core::kPlayer);
    CHECK(c.move == core::Dir::E);
    CHECK(c.throwDir == core::Dir::None);
    c = k.decide(w, core::kPlayer); // taken once
    CHECK(c.move == core::Dir::None);
    // A throw while moving goes the way of the move; standing, the way it faces.
    k.pressMove(core::Dir::S);
    k.pressThrow();
    c = k.decide(w, core::kPlayer);
    CHECK(c.move == core::Dir::S);
    CHECK(c.throwDir == core::Dir::S);
    w.chars[core::kPlayer].facing = core::Dir::W;
    k.pressThrow();
    c = k.decide(w, core::kPlayer);
    CHECK(c.move == core::Dir::None);
    CHECK(c.throwDir == core::Dir::W);
    // clear() drops what was pressed (the loop clears on pause and on a match end).
    k.pressMove(core::Dir::N);
    k.pressThrow();
    k.clear();
    c = k.decide(w, core::kPlayer);
    CHECK(c.move == core::Dir::None);
    CHECK(c.throwDir == core::Dir::None);
}
