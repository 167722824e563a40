// dodgeball replay: a Session run with keys, restarts and background solves, recorded and re-run.
#include "dodge/agent/learning_npc.hpp"
#include "dodge/app/recorder.hpp"
#include "dodge/app/replay.hpp"
#include "dodge/app/session.hpp"
#include "dodge/app/trace.hpp"
#include "dodge/control/demonstrators.hpp"
#include "support/temp_dir.hpp"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <doctest/doctest.h>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace {

using dodge::app::ReplayError;

std::string readFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::vector<std::string> lines(const std::string& text) {
    std::vector<std::string> out;
    std::istringstream in(text);
    for (std::string l; std::getline(in, l);) {
        out.push_back(l);
    }
    return out;
}

int count(const std::string& text, const std::string& what) {
    int n = 0;
    for (std::size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) {
        ++n;
    }
    return n;
}

dodge::app::Session::Options sessionOptions() {
    dodge::app::Session::Options so;
    so.game.seed = 11;
    so.game.timeLimit = 250; // several matches, so restarts happen
    so.trainTicks = 150;
    so.background = true; // as in play: solves on the worker, installed when they finish
    so.klThreshold = 0.002;
    so.minSolveInterval = 20;
    return so;
}

/** A game as the play loop drives it: a kiter on the player's side, the keys a player pressed
 *  (c, X, a mode, difficulty), matches restarted when over; recorded and traced. */
void playRecorded(const std::string& record, const std::string& trace) {
    dodge::app::Session session(sessionOptions());
    session.setPlayer(dodge::control::makeDemonstrator("kiter", 99));
    auto opened = dodge::app::Recorder::open(record, session.options().game, session.options().tps);
    REQUIRE(opened.ok());
    auto recorder = std::move(opened).value();
    auto openedTrace = dodge::app::Tracer::open(trace);
    REQUIRE(openedTrace.ok());
    auto tracer = std::move(openedTrace).value();
    session.setRecorder(recorder.get());
    session.setTracer(tracer.get());
    REQUIRE(dodge::app::beginReplayRecording(*recorder, record, session, true, "").ok());
    for (int t = 0; t < 1400; ++t) {
        if (session.world().matchOver) {
            session.startNextMatch();
        }
        switch (t) {
        case 100:
            CHECK(session.handleKey('c').has_value()); // a policy before training ends
            break;
        case 380:
            CHECK(session.handleKey('3').has_value()); // mdp-fsm
            break;
        case 420:
            CHECK(session.handleKey('+').has_value());
            break;
        case 700:
            session.resetLearning(); // X, confirmed
            break;
        case 1000:
            CHECK(session.handleKey('2').has_value());
            break;
        default:
            break;
        }
        session.tick();
        if (t % 250 == 200) {
            // Some solves surely finish, however loaded the machine: the recording then holds
            // installs to replay (without this, a loaded CI machine recorded one).
            session.waitForSolver();
        } else if (t % 3 == 0) {
            // Let the worker finish some solves between ticks and not others, as wall-clock does.
            std::this_thread::sleep_for(std::chrono::microseconds(300));
        }
    }
    CHECK(recorder->finish().ok());
    tracer->flush();
    CHECK(tracer->good());
}

} // namespace

TEST_CASE("replay: a recorded session with keys, restarts and background solves re-runs tick "
          "by tick, learner included") {
    const dodge::test::TempDir dir("replay");
    const std::string record = dir.file("game.rec");
    const std::string trace = dir.file("game.trace");
    playRecorded(record, trace);
    const std::string text = readFile(record);
    // The recording holds what shaped the learner.
    CHECK(count(text, "#% replay 2") == 1);
    CHECK(count(text, " solve\n") == 1);
    CHECK(count(text, " mode mdp-fsm\n") == 1);
    CHECK(count(text, " mistakes ") == 1);
    CHECK(count(text, " reset\n") == 1);
    CHECK(count(text, " restart\n") >= 4);
    CHECK(count(text, " submit\n") >= 2);
    CHECK(count(text, " install ") >= 2);
    MESSAGE("recorded: ",
            count(text, " submit\n"),
            " background solves submitted, ",
            count(text, " install "),
            " installed, ",
            count(text, " restart\n"),
            " restarts");
    if (const char* keep = std::getenv("DODGE_REPLAY_TEST_KEEP")) {
        std::ofstream(keep, std::ios::binary) << text; // to look at the recording
    }

    const dodge::app::Recording rec = dodge::app::loadRecording(record);
    CHECK(rec.ticks() == 1400);
    const std::string replayTrace = dir.file("replay.trace");
    {
        auto opened = dodge::app::Tracer::open(replayTrace);
        REQUIRE(opened.ok());
        auto tracer = std::move(opened).value();
        dodge::app::Replay replay(rec);
        replay.session().setTracer(tracer.get());
        while (replay.step()) {
        }
        CHECK(replay.played() == 1400);
        tracer->flush();
    }
    const std::vector<std::string> a = lines(readFile(trace));
    const std::vector<std::string> b = lines(readFile(replayTrace));
    REQUIRE(a.size() == 1400);
    REQUIRE(b.size() == a.size());
    std::size_t same = 0;
    std::size_t firstDiff = a.size();
    for (std::size_t i = 0; i < a.size(); ++i) {
        if (a[i] == b[i]) {
            ++same;
        } else if (firstDiff == a.size()) {
            firstDiff = i;
        }
    }
    CAPTURE(firstDiff);
    CHECK(same == a.size()); // positions, balls, score, counts and the policy hash, every tick
    // The policy changed over the game (the trace's hash is not constant), so the check bites.
    CHECK(a[200].substr(a[200].find("\"policy\"")) != a[1399].substr(a[1399].find("\"policy\"")));
}

TEST_CASE("replay: a start save that does not match, a commands-only recording, a bad line") {
    const dodge::test::TempDir dir("replay_bad");
    const std::string record = dir.file("game.rec");
    playRecorded(record, dir.file("t"));
    {
        std::ofstream other(dir.file("other.dbsave"), std::ios::binary);
        other << "not the start";
    }
    try {
        (void)dodge::app::loadRecording(record, dir.file("other.dbsave"));
        FAIL("a wrong start save was accepted");
    } catch (const ReplayError& e) {
        const std::string m = e.what();
        CHECK(m.find("other.dbsave") != std::string::npos);
        CHECK(m.find("game.rec.start.dbsave") != std::string::npos);
        CHECK(m.find("fnv1a64") != std::string::npos);
    }
    {
        std::ofstream v1(dir.file("v1.rec"));
        v1 << "# dodgeball script 1\n@seed 3\n. | . x5\n";
    }
    try {
        (void)dodge::app::loadRecording(dir.file("v1.rec"));
        FAIL("a commands-only recording was accepted");
    } catch (const ReplayError& e) {
        CHECK(std::string(e.what()).find("--headless --script") != std::string::npos);
    }
    {
        std::ofstream v3(dir.file("v3.rec"));
        v3 << "# dodgeball script 1\n#% replay 3\n. | . x5\n";
    }
    CHECK_THROWS_AS((void)dodge::app::loadRecording(dir.file("v3.rec")), ReplayError);
    // An install of a solve that was never submitted: the replay says it departs.
    std::string text = readFile(record);
    const std::size_t at = text.find(" install ");
    REQUIRE(at != std::string::npos);
    const std::size_t submit = text.find(" submit\n");
    REQUIRE(submit != std::string::npos);
    const std::size_t lineStart = text.rfind('\n', submit) + 1;
    text.erase(lineStart, text.find('\n', submit) + 1 - lineStart); // drop the first submit
    {
        std::ofstream out(dir.file("edited.rec"), std::ios::binary);
        out << text;
    }
    const dodge::app::Recording edited =
        dodge::app::loadRecording(dir.file("edited.rec"), record + ".start.dbsave");
    dodge::app::Replay replay(edited);
    CHECK_THROWS_AS(
        [&] {
            while (replay.step()) {
            }
        }(),
        ReplayError);
}

TEST_CASE("replay: a session line's value outside its flag's range is refused") {
    // Each number of the session line is read as its flag is (app::kRunSettings): train=,
    // tps=, kl= and interval= took any number before (tps=0, kl=-1, interval=0 loaded).
    const dodge::test::TempDir dir("replay_session_ranges");
    const std::string record = dir.file("game.rec");
    playRecorded(record, dir.file("t"));
    const std::string text = readFile(record);
    struct Case {
        std::string key;
        std::string value;
        bool ok;
    };
    const dodge::app::RunSetting& train = *dodge::app::findRunSetting("train-ticks");
    const dodge::app::RunSetting& interval = *dodge::app::findRunSetting("min-solve-interval");
    const std::vector<Case> cases{
        {"train", std::to_string(train.lo - 1), false},
        {"train", std::to_string(train.hi + 1), false},
        {"train", std::to_string(train.lo), true},
        {"train", std::to_string(train.hi), true},
        {"tps", "0", false},
        {"tps", "1001", false},
        {"tps", "1e3", false},
        {"tps", "1000", true},
        {"kl", "-1", false},
        {"kl", "nan", false},
        {"kl", "2000000000", false},
        {"kl", "0", true},
        {"interval", std::to_string(interval.lo - 1), false},
        {"interval", std::to_string(interval.hi + 1), false},
        {"interval", std::to_string(interval.hi), true},
        {"background", "2", false},
        {"mode", "nope", false},
        {"mode", "fsm", true},
    };
    for (const Case& c : cases) {
        CAPTURE(c.key);
        CAPTURE(c.value);
        const std::size_t at = text.find(" " + c.key + "=");
        REQUIRE(at != std::string::npos);
        const std::size_t end = text.find(' ', at + 1);
        std::string edited = text;
        edited.replace(at, end - at, " " + c.key + "=" + c.value);
        {
            std::ofstream out(dir.file("edited.rec"), std::ios::binary);
            out << edited;
        }
        if (c.ok) {
            const dodge::app::Recording r =
                dodge::app::loadRecording(dir.file("edited.rec"), record + ".start.dbsave");
            CHECK(r.options.trainTicks == (c.key == "train" ? std::stoll(c.value) : 150));
            // And the accepted value is the one stored: the row reads back as the text given.
            const auto row =
                std::find_if(dodge::app::kRunSettings.begin(),
                             dodge::app::kRunSettings.end(),
                             [&](const dodge::app::RunSetting& s) { return s.session == c.key; });
            REQUIRE(row != dodge::app::kRunSettings.end());
            CHECK(dodge::app::runSettingText(*row, r.options) == c.value);
            continue;
        }
        try {
            (void)dodge::app::loadRecording(dir.file("edited.rec"), record + ".start.dbsave");
            FAIL("a value outside the flag's range was accepted");
        } catch (const ReplayError& e) {
            CHECK(std::string(e.what()).find("bad value for '" + c.key + "'") != std::string::npos);
        }
    }
}
