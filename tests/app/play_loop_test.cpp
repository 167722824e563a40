// Issue 14: the interactive loop (app::playOn, the loop of playInteractive) through a fake screen.
// test::FakeScreen feeds scripted keys, resizes, signals and a closing input at fake times and
// records the text of every frame; the loop's clock is the screen's, which moves only inside
// wait(), so a minute of play runs in milliseconds and no test sleeps or times anything. The
// tmux tests in tests/e2e/ check the same loop on the real terminal.
#include "dodge/app/options.hpp"
#include "dodge/app/play.hpp"
#include "dodge/app/session.hpp"
#include "dodge/control/demonstrators.hpp"
#include "dodge/ui/key_map.hpp"
#include "persist/persist_support.hpp"
#include "support/fake_screen.hpp"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <doctest/doctest.h>
#include <functional>
#include <string>
#include <vector>

using namespace dodge;
using namespace std::chrono_literals;
using app::PlayResult;
using Duration = test::FakeScreen::Clock::duration;

namespace {

app::Session::Options sessionOptions() {
    app::GameOptions o;
    o.game = test::smallGame(); // 12 x 8: fits 80 x 24 with room to spare
    o.game.timeLimit = 0;
    o.game.scoreLimit = 0;
    o.agent.state = agent::StateKind::Paper;
    o.agent.zones = 3;
    o.trainTicks = 100;
    app::Session::Options so = app::playSessionOptions(o);
    so.background = false;
    return so;
}

/** A session, a fake screen and its signals; play() runs the loop until it returns. */
struct Run {
    explicit Run(app::Session::Options so = sessionOptions(), int width = 80, int height = 24)
        : session(std::move(so)), screen(width, height), signals(screen) {
        screen.setProbe([this] { return session.world().tick; });
    }
    app::Session session;
    test::FakeScreen screen;
    test::FakeSignals signals;
    app::PlayOptions options;

    /** Run the loop; it must end by the script (not by busy-waiting or outliving it). */
    PlayResult play() {
        const PlayResult res =
            app::playOn(session, options, screen, signals, [this] { return screen.now(); });
        CHECK_FALSE(screen.spun());
        CHECK_FALSE(screen.ranOut());
        CHECK_FALSE(screen.blockedForever());
        return res;
    }
    const std::vector<test::FakeScreen::Frame>& frames() const { return screen.frames(); }
    /** The world's tick in the last frame drawn at or before `t`. */
    std::int64_t tickAt(Duration t) const {
        const test::FakeScreen::Frame* f = screen.frameAt(t);
        REQUIRE(f != nullptr);
        return f->probe;
    }
    /** When the first frame with `probe >= tick` was drawn (the tick's own frame). */
    Duration whenTick(std::int64_t tick) const {
        for (const auto& f : frames()) {
            if (f.probe >= tick) {
                return f.at;
            }
        }
        FAIL("tick " << tick << " never drawn");
        return {};
    }
    /** When the first frame at or after `from` that shows `text` was drawn; -1 s when none. */
    Duration whenShown(std::string_view text, Duration from = 0s) const {
        for (const auto& f : frames()) {
            if (f.at >= from && f.contains(text)) {
                return f.at;
            }
        }
        return -1s;
    }
    /** Every frame drawn in [from, to) shows `text` (and there is at least one). */
    bool allShow(std::string_view text, Duration from, Duration to) const {
        int n = 0;
        for (const auto& f : frames()) {
            if (f.at >= from && f.at < to) {
                ++n;
                if (!f.contains(text)) {
                    return false;
                }
            }
        }
        return n > 0;
    }
};

} // namespace

TEST_CASE("play loop: q before any tick quits at once with exit 0 and Reason::Quit") {
    Run r;
    r.screen.keyAt(2s, 'q');
    const PlayResult res = r.play();
    CHECK(res.exitCode == 0);
    CHECK(res.reason == PlayResult::Reason::Quit);
    CHECK(res.message.empty());
    CHECK(r.screen.restored());
    CHECK(r.screen.elapsed() == 2s);
    CHECK(r.session.world().tick == 0);
    REQUIRE_FALSE(r.frames().empty());
    // Before the key: the start card of match 1 and the status line at tick 0.
    CHECK(r.frames().front().contains("Press any key to start"));
    CHECK(r.frames().front().contains("tick 0"));
    CHECK(r.frames().front().width == 80);
    CHECK(r.frames().front().height == 24);
    // Nothing changes on the screen while nobody presses a key: the loop sleeps (no timeout).
    CHECK(r.screen.timeouts().front() == -1);
}

TEST_CASE("play loop: q after learning asks first, n cancels, y quits") {
    Run r;
    r.screen.keyAt(0s, ' ');
    r.screen.keyAt(10s, 'q');
    r.screen.keyAt(12s, 'n');
    r.screen.keyAt(20s, 'q');
    r.screen.keyAt(21s, 'y');
    const PlayResult res = r.play();
    CHECK(res.reason == PlayResult::Reason::Quit);
    CHECK(res.exitCode == 0);
    CHECK(r.screen.elapsed() == 21s);
    const Duration asked = r.whenShown("Quit? Unsaved learning will be lost");
    CHECK(asked == 10s);
    CHECK(r.allShow("there is no save file", 10s, 12s));
    // The prompt holds the world; n cancels it and play resumes after a countdown.
    CHECK(r.tickAt(12s - 1ms) == r.tickAt(10s));
    CHECK(r.whenShown("get ready: 3", 12s) == 12s);
    CHECK(r.tickAt(20s - 1ms) > r.tickAt(12s));
    CHECK(r.session.world().tick == r.tickAt(21s));
}

TEST_CASE("play loop: the input closing ends the game with Reason::InputClosed") {
    Run r;
    r.screen.keyAt(0s, 'd');
    r.screen.closeAt(7s);
    const PlayResult res = r.play();
    CHECK(res.exitCode == 0);
    CHECK(res.reason == PlayResult::Reason::InputClosed);
    CHECK(r.screen.restored());
    CHECK(r.screen.elapsed() == 7s);
    // Ticks from 3.1 s (after the countdown) to 6.9 s: 39 (7.0 s is the wake that saw the close).
    CHECK(r.session.world().tick == 39);
}

TEST_CASE("play loop: a signal ends it with Reason::Signal, ^Z suspends, resumes paused") {
    Run r;
    r.screen.keyAt(0s, ' ');
    r.screen.signalAt(5s, SIGTSTP);
    r.screen.signalAt(9s, SIGTERM);
    const PlayResult res = r.play();
    CHECK(res.exitCode == 0);
    CHECK(res.reason == PlayResult::Reason::Signal);
    CHECK(res.signal == SIGTERM);
    CHECK(r.screen.restored());
    CHECK(r.screen.elapsed() == 9s);
    CHECK(r.signals.stopped == 1);
    CHECK(r.screen.suspends() == 1);
    CHECK(r.screen.resumes() == 1);
    // After fg the game stays paused: no tick from 5 s on.
    CHECK(r.allShow("PAUSED", 5s, 9s));
    CHECK(r.session.world().tick == r.tickAt(5s));
    CHECK(r.tickAt(5s) == 19); // 3.1 s .. 4.9 s
}

TEST_CASE("play loop: without a countdown the world ticks at --tps from the first wake") {
    Run r;
    r.options.countdownSeconds = 0;
    SUBCASE("10 tps: 100 ticks in 10 s") {
        r.screen.keysAt(10s + 50ms, "qy"); // y: the learning of those ticks is not saved
        const PlayResult res = r.play();
        CHECK(res.reason == PlayResult::Reason::Quit);
        CHECK(r.session.world().tick == 100);
        CHECK(r.whenTick(1) == 100ms);
        CHECK(r.whenTick(100) == 10s);
    }
    SUBCASE("25 tps: 250 ticks in 10 s") {
        r.options.tps = 25;
        r.screen.keysAt(10s + 10ms, "qy");
        const PlayResult res = r.play();
        CHECK(res.reason == PlayResult::Reason::Quit);
        CHECK(r.session.world().tick == 250);
        CHECK(r.whenTick(1) == 40ms);
    }
    SUBCASE("keys never speed the game up") {
        for (int i = 0; i < 200; ++i) {
            r.screen.keyAt(std::chrono::milliseconds(10 + 25 * i), i % 2 == 0 ? 'd' : 'a');
        }
        r.screen.keysAt(5s + 10ms, "qy");
        r.play();
        CHECK(r.session.world().tick == 50);
    }
}

TEST_CASE("play loop: a move key moves the player on the next tick") {
    Run r;
    r.options.countdownSeconds = 0;
    const int x0 = r.session.world().chars[core::kPlayer].pos.x;
    const int y0 = r.session.world().chars[core::kPlayer].pos.y;
    // Step east once (the NPC starts east of the player, so the first step is free), then quit.
    r.screen.keyAt(150ms, 'd');
    r.screen.keysAt(250ms, "qy");
    r.play();
    CHECK(r.session.world().tick == 2);
    CHECK(r.session.world().chars[core::kPlayer].pos.x == x0 + 1);
    CHECK(r.session.world().chars[core::kPlayer].pos.y == y0);
    CHECK(r.session.world().chars[core::kPlayer].facing == core::Dir::E);
}

TEST_CASE("play loop: the first key, then 3-2-1, then the first tick") {
    Run r;
    r.screen.keyAt(20s, 'x'); // a newcomer reads the card for 20 s; any key starts
    r.screen.keysAt(40s, "qy");
    r.play();
    // 20 s of the start card: no tick, one frame (nothing changes, the loop sleeps).
    CHECK(r.allShow("Press any key to start", 0s, 20s));
    CHECK(std::count_if(
              r.frames().begin(), r.frames().end(), [](const auto& f) { return f.at < 20s; }) == 1);
    CHECK(r.tickAt(20s - 1ms) == 0);
    // The key: 3, 2, 1, a second each, nothing ticks, and the first tick 100 ms after "1" ends.
    CHECK(r.whenShown("get ready: 3") == 20s);
    CHECK(r.whenShown("get ready: 2") == 21s);
    CHECK(r.whenShown("get ready: 1") == 22s);
    CHECK(r.whenShown("get ready") == 20s);
    CHECK(r.tickAt(23s) == 0);
    CHECK(r.whenShown("get ready", 23s) == -1s);
    CHECK(r.whenTick(1) == 23s + 100ms);
    CHECK(r.session.world().tick == 169); // 23.1 s .. 39.9 s
    // The key that started the game was not also a move.
    CHECK_FALSE(r.frames().back().contains("Press any key"));
}

TEST_CASE("play loop: p pauses: no tick while paused however long, then a countdown") {
    Run r;
    r.screen.keyAt(0s, ' ');
    r.screen.keyAt(10s, 'p');
    r.screen.keyAt(50s, 'p'); // 40 s paused (under the 60 s idle pause: it counts keys)
    r.screen.keysAt(60s, "qy");
    r.play();
    const std::int64_t atPause = r.tickAt(10s);
    CHECK(atPause == 69); // 3.1 s .. 9.9 s: p at 10.0 s comes before that wake's tick
    CHECK(r.allShow("PAUSED", 10s, 50s));
    CHECK(r.tickAt(50s - 1ms) == atPause);
    // Paused, the loop sleeps until the next key: no wake between 10 s and 50 s.
    for (const auto& f : r.frames()) {
        CHECK_FALSE((f.at > 10s && f.at < 50s));
    }
    CHECK(r.whenShown("get ready: 3", 50s) == 50s);
    CHECK(r.tickAt(53s) == atPause);
    CHECK(r.whenTick(atPause + 1) == 53s + 100ms);
    CHECK(r.session.world().tick == atPause + 69);
}

TEST_CASE("play loop: ? shows the help, ? turns its page and closes it, ESC closes it") {
    Run r;
    r.screen.keyAt(0s, ' ');
    r.screen.keyAt(10s, '?');
    r.screen.keyAt(12s, 'd'); // a move while the help is up: not played, the help stays
    r.screen.keyAt(14s, '?'); // 80 x 24 holds the keys on two pages: the second
    r.screen.keyAt(16s, '?'); // closes
    r.screen.keyAt(30s, '?');
    r.screen.keyAt(32s, ui::key::kEscape);
    r.screen.keysAt(40s, "qy");
    r.play();
    const std::int64_t atHelp = r.tickAt(10s);
    CHECK(r.allShow("Keys", 10s, 16s));
    CHECK(r.allShow("? more keys, ESC closes (1/2)", 10s, 14s));
    CHECK(r.allShow("? or ESC closes this help (2/2)", 14s, 16s));
    CHECK(r.tickAt(16s - 1ms) == atHelp);
    CHECK(r.whenShown("get ready: 3", 16s) == 16s);
    CHECK(r.whenTick(atHelp + 1) == 19s + 100ms);
    CHECK(r.whenShown("(1/2)", 16s) == 30s);
    CHECK(r.tickAt(32s) == r.tickAt(30s));
    CHECK(r.whenShown("get ready: 3", 30s) == 32s);
    CHECK_FALSE(r.frames().back().contains("Keys"));
}

TEST_CASE("play loop: a resize below the minimum says so and holds, back the game returns") {
    Run r;
    r.screen.keyAt(0s, ' ');
    r.screen.resizeAt(10s, 30, 8);
    r.screen.keyAt(12s, 'd'); // ignored while too small
    r.screen.resizeAt(20s, 100, 30);
    r.screen.keysAt(30s, "qy");
    r.play();
    const test::FakeScreen::Frame* small = r.screen.frameAt(10s);
    REQUIRE(small != nullptr);
    CHECK(small->width == 30);
    CHECK(small->height == 8);
    CHECK(r.allShow("terminal too small:", 10s, 20s));
    CHECK(r.allShow("game paused; q quits", 10s, 20s));
    CHECK(r.tickAt(20s - 1ms) == r.tickAt(10s));
    const test::FakeScreen::Frame* big = r.screen.frameAt(20s);
    REQUIRE(big != nullptr);
    CHECK(big->width == 100);
    CHECK(big->height == 30);
    CHECK_FALSE(big->contains("too small"));
    CHECK(big->contains("get ready: 3"));
    CHECK(r.whenTick(r.tickAt(10s) + 1) == 23s + 100ms);
}

TEST_CASE("play loop: a match over starts the next match after nextMatchDelay") {
    app::Session::Options so = sessionOptions();
    so.game.timeLimit = 50; // 5 s matches
    Run r(so);
    r.options.nextMatchDelay = 5;
    r.screen.keyAt(0s, ' ');
    r.screen.keysAt(20s, "qy");
    r.play();
    // Match 1: ticks 3.1 s .. 8.0 s; the 50th ends it.
    CHECK(r.whenTick(50) == 8s);
    CHECK(r.whenShown("Match 1 over") == 8s);
    CHECK(r.whenShown("(starts in 5 s)") == 8s);
    CHECK(r.whenShown("(starts in 1 s)") == 12s + 1ms);
    CHECK(r.allShow("Match 1 over", 8s, 13s));
    CHECK(r.tickAt(13s - 1ms) == 50);
    // 5 s later match 2, counted down like the first, then ticking from 16.1 s.
    CHECK(r.whenShown("Match 2") == 13s);
    CHECK(r.whenShown("get ready: 3", 13s) == 13s);
    CHECK(r.tickAt(16s) == 50);
    CHECK(r.whenTick(51) == 16s + 100ms);
    CHECK(r.session.world().match == 2);
    CHECK(r.session.world().matchTick == 39); // 16.1 s .. 19.9 s
}

TEST_CASE("play loop: Enter starts the next match at once") {
    app::Session::Options so = sessionOptions();
    so.game.timeLimit = 50;
    Run r(so);
    r.options.nextMatchDelay = 5;
    r.screen.keyAt(0s, ' ');
    r.screen.keyAt(9s, '\r');
    r.screen.keysAt(20s, "qy");
    r.play();
    CHECK(r.whenShown("Match 1 over") == 8s);
    CHECK(r.whenShown("Match 2") == 9s);
    CHECK(r.whenTick(51) == 12s + 100ms);
}

TEST_CASE("play loop: the idle pause after idlePauseSeconds without a key") {
    Run r;
    r.options.idlePauseSeconds = 20;
    SUBCASE("nobody at the keyboard: paused at 20 s, a key resumes") {
        r.screen.keyAt(0s, ' ');
        r.screen.keyAt(100s, 'p');
        r.screen.keysAt(110s, "qy");
        r.play();
        CHECK(r.tickAt(20s) == 169); // 3.1 s .. 19.9 s
        CHECK(r.whenShown("paused: no key for 20 s (p resumes)") == 20s);
        CHECK(r.allShow("PAUSED", 20s, 100s));
        CHECK(r.tickAt(100s - 1ms) == 169);
        // The key clears the message and resumes after a countdown.
        CHECK_FALSE(r.screen.frameAt(100s)->contains("no key for"));
        CHECK(r.whenTick(170) == 103s + 100ms);
    }
    SUBCASE("a key every 15 s keeps it playing") {
        for (int i = 0; i <= 6; ++i) {
            r.screen.keyAt(std::chrono::seconds(15 * i), 'd');
        }
        r.screen.keysAt(100s, "qy");
        r.play();
        CHECK(r.whenShown("no key for") == -1s);
        CHECK(r.whenShown("PAUSED") == -1s);
        // 3.1 s .. 99.9 s, less nothing: no key ever held the world after the first.
        CHECK(r.session.world().tick == 969);
    }
}

TEST_CASE("play loop: watch mode never pauses itself for want of a key") {
    Run r;
    r.session.setPlayer(control::makeDemonstrator("kiter", 7));
    REQUIRE(r.session.watching());
    r.options.idlePauseSeconds = 20;
    r.screen.keysAt(100s, "qy");
    r.play();
    CHECK(r.whenShown("no key for") == -1s);
    CHECK(r.whenShown("PAUSED") == -1s);
    // 0.1 s .. 99.9 s at 1x (no start card, no countdown), matches restarting in between: more
    // than 20 s of ticks, the idle pause's time.
    CHECK(r.tickAt(99s) > 200);
}

TEST_CASE("play loop: watch mode starts at once, > doubles the speed, o steps one tick paused") {
    Run r;
    r.session.setPlayer(control::makeDemonstrator("kiter", 7));
    REQUIRE(r.session.watching());
    r.options.idlePauseSeconds = 0; // nobody needs to press a key while a bot plays
    r.screen.keyAt(5s, '>');
    r.screen.keyAt(10s, 'p');
    r.screen.keyAt(12s, 'o');
    r.screen.keyAt(13s, 'o');
    r.screen.keysAt(15s, "qy");
    r.play();
    // No start card and no countdown: 1x from the first wake, 0.1 s .. 4.9 s.
    CHECK(r.whenShown("Press any key") == -1s);
    CHECK(r.whenShown("get ready") == -1s);
    CHECK(r.whenTick(1) == 100ms);
    CHECK(r.tickAt(5s) == 49);
    CHECK(r.screen.frameAt(5s)->contains("watch speed: 2x"));
    CHECK(r.screen.frameAt(5s)->contains("watch 2x"));
    // 2x: every 50 ms from 5.05 s to 9.95 s; p at 10 s; then o, o: one tick each.
    CHECK(r.whenTick(50) == 5s + 50ms);
    CHECK(r.tickAt(12s - 1ms) == 49 + 99);
    CHECK(r.tickAt(12s) == 49 + 99 + 1);
    CHECK(r.session.world().tick == 49 + 99 + 2);
}
