// The terminal replay's loop (`dodgeball replay FILE`) driven through the fake screen: the
// recorded game plays at its recorded rate, pauses, steps, seeks, ends and quits on scripted keys
// at fake times (tests/support/fake_screen.hpp), as the play loop's tests drive the game.
#include "dodge/app/recorder.hpp"
#include "dodge/app/replay.hpp"
#include "dodge/app/session.hpp"
#include "dodge/control/demonstrators.hpp"
#include "support/fake_screen.hpp"
#include "support/temp_dir.hpp"

#include <cctype>
#include <chrono>
#include <csignal>
#include <doctest/doctest.h>
#include <optional>
#include <string>

using namespace std::chrono_literals;
using dodge::test::FakeScreen;

namespace {

/** A 300-tick game of a kiter against the learning NPC at 10 ticks per second, recorded. */
dodge::app::Recording recorded(const dodge::test::TempDir& dir) {
    dodge::app::Session::Options so;
    so.game.seed = 5;
    so.trainTicks = 100;
    dodge::app::Session session(so);
    session.setPlayer(dodge::control::makeDemonstrator("kiter", 3));
    const std::string file = dir.file("game.rec");
    auto opened = dodge::app::Recorder::open(file, so.game, session.options().tps);
    REQUIRE(opened.ok());
    auto recorder = std::move(opened).value();
    session.setRecorder(recorder.get());
    REQUIRE(dodge::app::beginReplayRecording(*recorder, file, session, true, "").ok());
    for (int t = 0; t < 300; ++t) {
        if (session.world().matchOver) {
            session.startNextMatch();
        }
        session.tick();
    }
    REQUIRE(recorder->finish().ok());
    return dodge::app::loadRecording(file);
}

/** The world's tick in a frame's status line ("... | tick N | ..."), -1 when not shown (the
 *  replay's "replay N/300" item gives way to a long message, the session's tick does not). */
std::int64_t shownTick(const FakeScreen::Frame* f) {
    if (f == nullptr) {
        return -1;
    }
    for (const std::string& row : f->rows) {
        const std::size_t p = row.find("| tick ");
        if (p != std::string::npos && p + 7 < row.size() && std::isdigit(row[p + 7])) {
            return std::stoll(row.substr(p + 7));
        }
    }
    return -1;
}

struct Run {
    dodge::test::TempDir dir{"replay-loop"};
    dodge::app::Recording rec = recorded(dir);
    FakeScreen screen{100, 30};
    dodge::test::FakeSignals signals{screen};
    int code = -1;
    void play(std::optional<std::int64_t> seek = std::nullopt) {
        screen.setTimeLimit(10min);
        code = dodge::app::replayOn(rec, seek, screen, signals, [this] { return screen.now(); });
    }
};

} // namespace

TEST_CASE("replay loop: plays at the recorded rate, p pauses, o steps one tick, q quits") {
    Run r;
    REQUIRE(r.rec.ticks() == 300);
    r.screen.keyAt(5s + 50ms, 'p'); // between ticks 50 and 51
    r.screen.keyAt(7s, 'o');
    r.screen.keyAt(8s, 'o');
    r.screen.keyAt(9s, 'q');
    r.play();
    CHECK(r.code == 0);
    CHECK_FALSE(r.screen.ranOut());
    CHECK_FALSE(r.screen.spun());
    // 10 ticks per second: tick n at n * 100 ms.
    CHECK(shownTick(r.screen.frameAt(2s + 50ms)) == 20);
    const std::int64_t atPause = shownTick(r.screen.frameAt(5s + 50ms));
    CHECK(atPause == 50);
    CHECK(shownTick(r.screen.frameAt(7s - 1ms)) == atPause); // paused: nothing plays
    CHECK(r.screen.frameAt(5s + 50ms)->contains("PAUSED"));
    CHECK(shownTick(r.screen.frameAt(7s)) == atPause + 1);
    CHECK(shownTick(r.screen.frameAt(8s)) == atPause + 2);
    REQUIRE_FALSE(r.screen.frames().empty());
    CHECK(shownTick(&r.screen.frames().back()) == atPause + 2); // q quits: no tick after
}

TEST_CASE("replay loop: the forward key seeks 100 ticks on, the end of the recording pauses, a "
          "signal ends it") {
    Run r;
    r.screen.keyAt(1s, ']');
    r.screen.keyAt(2s, 'p');
    r.screen.signalAt(40s, SIGTERM);
    r.play(200); // --seek 200: paused there
    CHECK(r.code == 0);
    CHECK(shownTick(r.screen.frameAt(500ms)) == 200);
    CHECK(r.screen.frameAt(500ms)->contains("at tick 200"));
    CHECK(shownTick(r.screen.frameAt(1s)) == 300); // 200 + 100: the end
    // p resumes, but the recording is over: it pauses again at the end and says so.
    CHECK(shownTick(r.screen.frameAt(30s)) == 300);
    CHECK(r.screen.frameAt(30s)->contains("end of the recording"));
    CHECK_FALSE(r.screen.ranOut());
}

TEST_CASE("replay loop: the input closing ends it with 0") {
    Run r;
    r.screen.closeAt(3s);
    r.play();
    CHECK(r.code == 0);
    CHECK_FALSE(r.screen.ranOut());
    CHECK(shownTick(r.screen.frameAt(3s - 1ms)) == 29);
}
