// Issue 12: the newcomer's first seconds. The interactive loop ticks the world only when the
// StartGate lets it: not before the player's first key, and not for 3 s after it (nor after a
// match restart or a pause). Driven here with a fake clock, a Session and scripted keys, the way
// the loop drives it (tests/e2e/fair_start.sh checks the real loop in tmux).
#include "dodge/agent/learning_npc.hpp"
#include "dodge/app/options.hpp"
#include "dodge/app/play.hpp"
#include "dodge/app/session.hpp"
#include "persist/persist_support.hpp"

#include <chrono>
#include <doctest/doctest.h>
#include <optional>

using namespace dodge;
using app::StartGate;
using Clock = StartGate::Clock;
using std::chrono::milliseconds;

namespace {

constexpr Clock::duration kThree = std::chrono::seconds(3);

/** The loop's decision each wake, at 10 tps: a fake clock in 100 ms steps. */
struct Driver {
    Driver(app::Session& s, StartGate g) : session(s), gate(g) {}
    app::Session& session;
    StartGate gate;
    Clock::time_point now{};
    bool paused = false;
    std::optional<Clock::time_point> firstTick; ///< of the current match

    /** Run `ms` of fake time; the world ticks at 10 tps whenever nothing holds it. */
    void run(int ms) {
        for (int t = 0; t < ms; t += 100) {
            gate.update(paused || session.world().matchOver, now);
            if (!paused && !gate.holding() && !session.world().matchOver) {
                if (!firstTick) {
                    firstTick = now;
                }
                session.tick();
            }
            now += milliseconds(100);
        }
    }
    void key() { gate.keyPressed(); }
};

app::Session::Options sessionOptions() {
    app::GameOptions o;
    o.game = test::smallGame();
    o.game.timeLimit = 50; // 5 s matches
    o.agent.state = agent::StateKind::Paper;
    o.agent.zones = 3;
    o.trainTicks = 100;
    app::Session::Options so = app::playSessionOptions(o);
    so.background = false;
    return so;
}

} // namespace

TEST_CASE("start gate: nothing ticks before the first key, then 3 s counted down 3-2-1") {
    app::Session session(sessionOptions());
    Driver d(session, StartGate(kThree, true));
    REQUIRE(d.gate.enabled());
    d.run(20'000); // a newcomer reading the screen for 20 s
    CHECK(session.world().tick == 0);
    CHECK(d.gate.awaitingKey());
    CHECK(d.gate.holding());

    const Clock::time_point keyAt = d.now;
    d.key();
    d.gate.update(false, d.now);
    CHECK(d.gate.secondsLeft(d.now) == 3);
    CHECK(d.gate.secondsLeft(d.now + milliseconds(1500)) == 2);
    CHECK(d.gate.secondsLeft(d.now + milliseconds(2900)) == 1);
    REQUIRE(d.gate.nextChange(d.now).has_value());
    CHECK(*d.gate.nextChange(d.now) == d.now + std::chrono::seconds(1));
    d.run(2900);
    CHECK(session.world().tick == 0); // still counting down
    d.run(400);
    REQUIRE(d.firstTick.has_value());
    CHECK(*d.firstTick == keyAt + kThree); // the first tick comes exactly 3 s after the key
    CHECK(session.world().tick > 0);
    CHECK(d.gate.secondsLeft(d.now) == 0);
    CHECK_FALSE(d.gate.nextChange(d.now).has_value());
}

TEST_CASE("start gate: a match restart and a pause count down again, and disabled it never holds") {
    app::Session session(sessionOptions());
    Driver d(session, StartGate(kThree, true));
    d.key();
    d.run(3000 + 5000); // countdown, then the whole 5 s match
    REQUIRE(session.world().matchOver);
    d.run(2000); // the match-over banner
    session.startNextMatch();
    d.firstTick.reset();
    const Clock::time_point restartAt = d.now;
    const std::int64_t before = session.world().tick;
    d.run(2900);
    CHECK(session.world().tick == before);
    d.run(200);
    REQUIRE(d.firstTick.has_value());
    CHECK(*d.firstTick == restartAt + kThree);

    // p during play, then p again: 3 s before the world moves on.
    d.paused = true;
    d.run(1000);
    d.paused = false;
    const std::int64_t atResume = session.world().tick;
    d.run(1500);
    // ... and p in the middle of that countdown starts it over when play resumes.
    d.paused = true;
    d.run(500);
    d.paused = false;
    d.run(2900);
    CHECK(session.world().tick == atResume);
    d.run(200);
    CHECK(session.world().tick > atResume);

    // Watch mode and --no-intro: no gate, the world ticks from the first wake.
    app::Session other(sessionOptions());
    Driver off(other, StartGate{});
    CHECK_FALSE(off.gate.enabled());
    off.run(1000);
    CHECK(other.world().tick == 10);
    // An intro card waits for the key itself: the gate then only counts down.
    StartGate afterCard(kThree, false);
    CHECK_FALSE(afterCard.awaitingKey());
    afterCard.update(true, Clock::time_point{}); // the card holds the world
    afterCard.update(false, Clock::time_point{} + milliseconds(100));
    CHECK(afterCard.holding());
    CHECK(afterCard.secondsLeft(Clock::time_point{} + milliseconds(100)) == 3);
}
