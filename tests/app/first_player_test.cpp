// Issue 12: a fair game for a first-time player, and learning never lost by accident.
#include "dodge/app/cli.hpp"
#include "dodge/app/options.hpp"
#include "dodge/app/save_session.hpp"
#include "dodge/app/session.hpp"
#include "dodge/persist/atomic_file.hpp"
#include "dodge/persist/save_store.hpp"
#include "persist/persist_support.hpp"
#include "support/session_ticks.hpp"

#include <doctest/doctest.h>
#include <filesystem>
#include <sstream>

using namespace dodge;
using app::SaveSession;
using test::tickSome;

namespace {

std::int64_t fixedClock() {
    return 1700000000;
}

app::GameOptions smallOptions() {
    app::GameOptions o;
    o.game = test::smallGame();
    o.agent.state = agent::StateKind::Paper;
    o.agent.zones = 3;
    o.trainTicks = 100;
    return o;
}

} // namespace

TEST_CASE("issue 12.2: a save made during training trains on until its train ticks") {
    test::ScratchDir dir("first_train_resume");
    const std::string path = dir.file("t.dbsave");
    const app::GameOptions o = smallOptions();
    {
        auto opened = SaveSession::open(path, o, false, fixedClock);
        REQUIRE(opened.ok());
        app::Session s(app::playSessionOptions(o), std::move(opened.npc));
        tickSome(s, 40); // quit after 4 s of training
        REQUIRE_FALSE(s.npc()->hasPolicy());
        REQUIRE(opened.session->saveNow(*s.npc(), s.world().tick).ok());
    }
    auto again = SaveSession::open(path, o, false, fixedClock);
    REQUIRE(again.ok());
    REQUIRE(again.loaded);
    CHECK(again.npc->ticksObserved() == 40);
    app::Session s(app::playSessionOptions(o), std::move(again.npc));
    CHECK(s.options().trainTicks == 100); // not 0 ("no policy yet: press c" forever)
    tickSome(s, 59);
    CHECK_FALSE(s.npc()->hasPolicy());
    tickSome(s, 1);
    CHECK(s.npc()->hasPolicy()); // 40 + 60 = the train ticks
    // X in a session started from a save trains again too.
    s.npc()->clearLearning();
    tickSome(s, 100);
    CHECK(s.npc()->hasPolicy());
}

TEST_CASE("issue 12.5: no lock file beside a file that is not a save, with or without --new") {
    test::ScratchDir dir("first_no_litter");
    const std::string path = dir.file("passwd");
    const std::string text = "root:x:0:0:root:/root:/bin/bash\n";
    test::writeBytes(path, text);
    for (const bool fresh : {false, true}) {
        CAPTURE(fresh);
        auto r = SaveSession::open(path, smallOptions(), fresh, fixedClock);
        REQUIRE_FALSE(r.ok());
        CHECK(r.error->kind == persist::SaveProblem::NotASave);
        CHECK(r.error->hint == persist::notASaveHint());         // does not offer --new
        CHECK(dir.list() == std::vector<std::string>{"passwd"}); // no passwd.lock, no .bak
        CHECK(test::readBytes(path) == text);
    }
    // A real save still gets its lock while open.
    const std::string save = dir.file("s.dbsave");
    auto ok = SaveSession::open(save, smallOptions(), false, fixedClock);
    REQUIRE(ok.ok());
    CHECK(std::filesystem::exists(persist::lockPath(save)));
}

namespace {

/** A save at `path` with some learning in it; returns its bytes. */
std::string trainedSave(const std::string& path, std::int64_t ticks) {
    const app::GameOptions o = smallOptions();
    auto opened = SaveSession::open(path, o, false, fixedClock);
    REQUIRE(opened.ok());
    app::Session s(app::playSessionOptions(o), std::move(opened.npc));
    tickSome(s, static_cast<int>(ticks));
    REQUIRE(s.npc()->observations() > 0);
    REQUIRE(opened.session->saveNow(*s.npc(), s.world().tick).ok());
    return test::readBytes(path);
}

std::uint64_t observationsIn(const std::string& file) {
    const auto d = persist::decodeFile(test::readBytes(file));
    REQUIRE(d.ok());
    return d.data->observations();
}

} // namespace

TEST_CASE("issue 12.3: --new keeps the old save under a name autosave never rotates away") {
    test::ScratchDir dir("first_new_named");
    const std::string path = dir.file("t.dbsave");
    const std::string before = trainedSave(path, 150);
    const app::GameOptions o = smallOptions();
    auto fresh = SaveSession::open(path, o, true, fixedClock);
    REQUIRE(fresh.ok());
    const std::string named = dir.file("t.before-reset-20231114-221320.dbsave"); // fixedClock
    CHECK(test::readBytes(named) == before);
    REQUIRE(fresh.notes.size() == 1);
    CHECK(fresh.notes[0] == "starting fresh (--new): the old save is kept as " + named);
    // The reported case: --autosave rotates .bak twice; the named copy stays.
    for (int i = 0; i < 3; ++i) {
        REQUIRE(fresh.session->saveNow(*fresh.npc, i).ok());
    }
    CHECK(observationsIn(path) == 0);
    CHECK(observationsIn(persist::backupPath(path)) == 0); // the original is gone from .bak...
    CHECK(test::readBytes(named) == before);               // ...but not lost
}

TEST_CASE("issue 12.3 / 13: --new over a save that fails to load keeps the failed file and the "
          "good .bak, both named, only the last 3 resets are kept") {
    test::ScratchDir dir("first_new_corrupt");
    const std::string path = dir.file("c.dbsave");
    trainedSave(path, 150);
    trainedSave(path, 60); // now PATH.bak is a good older save
    const std::string bak = test::readBytes(persist::backupPath(path));
    const std::string corrupt = test::readBytes(path).substr(0, 100);
    test::writeBytes(path, corrupt);
    const app::GameOptions o = smallOptions();
    REQUIRE_FALSE(SaveSession::open(path, o, false, fixedClock).ok());
    std::int64_t t = 1700000000;
    {
        auto fresh = SaveSession::open(path, o, true, [&] { return t; });
        REQUIRE(fresh.ok());
        CHECK(test::readBytes(dir.file("c.before-reset-20231114-221320.dbsave")) == corrupt);
        CHECK(test::readBytes(dir.file("c.before-reset-20231114-221320.bak.dbsave")) == bak);
        REQUIRE(fresh.session->saveNow(*fresh.npc, 0).ok());
        REQUIRE(fresh.session->saveNow(*fresh.npc, 1).ok());
    }
    // Three more resets, one a second apart (and one twice in the same second): 3 kept.
    for (const std::int64_t dt : {1, 2, 2}) {
        t = 1700000000 + dt;
        auto again = SaveSession::open(path, o, true, [&] { return t; });
        REQUIRE(again.ok());
    }
    const auto kept = persist::resetBackups(path);
    CHECK(kept == std::vector<std::string>{dir.file("c.before-reset-20231114-221321.dbsave"),
                                           dir.file("c.before-reset-20231114-221322-2.dbsave"),
                                           dir.file("c.before-reset-20231114-221322.dbsave")});
}

TEST_CASE("issue 12.3: X (once confirmed) keeps the learning in a named backup, then clears it") {
    test::ScratchDir dir("first_x_backup");
    const std::string path = dir.file("x.dbsave");
    const app::GameOptions o = smallOptions();
    auto opened = SaveSession::open(path, o, false, fixedClock);
    REQUIRE(opened.ok());
    app::Session s(app::playSessionOptions(o), std::move(opened.npc));
    s.setSaves(opened.session.get());
    tickSome(s, 80);
    const std::uint64_t learned = s.npc()->observations();
    REQUIRE(learned > 0);
    CHECK_FALSE(s.handleKey('X').has_value()); // X alone does nothing: the loop asks first
    CHECK(s.npc()->observations() == learned);
    const std::string msg = s.resetLearning();
    const std::string named = dir.file("x.before-reset-20231114-221320.dbsave");
    CHECK(msg == "learning cleared: the FSM trains again; the old learning is kept in " + named);
    CHECK(s.npc()->observations() == 0);
    CHECK(observationsIn(named) == learned);
}

TEST_CASE("issue 12.3: --new in the game asks for a confirming key") {
    for (const auto& [answer, yes] : std::vector<std::pair<std::string, bool>>{{"y\n", true},
                                                                               {"Y\n", true},
                                                                               {"yes\n", true},
                                                                               {"\n", false},
                                                                               {"n\n", false},
                                                                               {"X\n", false},
                                                                               {"", false}}) {
        CAPTURE(answer);
        std::istringstream in(answer);
        std::ostringstream out;
        CHECK(app::confirmFresh("s/t.dbsave", in, out) == yes);
        CHECK(out.str().find("s/t.before-reset-<date>.dbsave") != std::string::npos);
    }
}

TEST_CASE("issue 12.6: q retries a failed save first, the learning is safe once it works") {
    test::ScratchDir dir("first_q_retry");
    const std::string folder = dir.file("sub");
    const std::string path = folder + "/q.dbsave";
    const app::GameOptions o = smallOptions();
    auto opened = SaveSession::open(path, o, false, fixedClock);
    REQUIRE(opened.ok());
    app::Session s(app::playSessionOptions(o), std::move(opened.npc));
    s.setSaves(opened.session.get());
    tickSome(s, 30);
    std::filesystem::rename(folder, dir.file("moved"));
    test::writeBytes(folder, "not a folder");
    const auto failed = s.retrySave();
    REQUIRE_FALSE(failed.ok());
    CHECK(failed.message().find("saving failed") !=
          std::string::npos); // the reason, for the prompt
    std::filesystem::remove(folder);
    std::filesystem::rename(dir.file("moved"), folder); // writable again
    CHECK(s.retrySave().ok());
    CHECK_FALSE(s.unsavedLearning());
    CHECK(observationsIn(path) == s.npc()->observations());
}

TEST_CASE("issue 12.4: gamma, the prior, imitation and difficulty change freely with a save") {
    test::ScratchDir dir("first_free_settings");
    const std::string path = dir.file("g.dbsave");
    {
        auto a = SaveSession::open(path, smallOptions(), false, fixedClock);
        REQUIRE(a.ok());
        a.npc->mutableConfig().mistakes = 0.05; // one '+' in the last game
        app::Session s(app::playSessionOptions(smallOptions()), std::move(a.npc));
        tickSome(s, 120); // trains (100 ticks) and solves
        REQUIRE(s.npc()->hasPolicy());
        REQUIRE(a.session->saveNow(*s.npc(), s.world().tick).ok());
    }
    auto parse = [](std::vector<std::string> args) {
        app::GameOptions o = smallOptions();
        CLI::App cli;
        app::addGameFlags(cli, o);
        app::addAgentFlags(cli, o);
        args.insert(args.begin(), "dodgeball");
        std::vector<const char*> argv;
        for (const auto& x : args) {
            argv.push_back(x.c_str());
        }
        cli.parse(static_cast<int>(argv.size()), argv.data());
        REQUIRE(app::finalize(o).ok()); // turns --alpha's text into the prior
        o.game = test::smallGame();
        o.agent.state = agent::StateKind::Paper;
        o.agent.zones = 3;
        return o;
    };
    {
        // No flags: the save's values, and no "mistakes 0.05 (asked 0)" note.
        auto r = SaveSession::open(path, parse({}), false, fixedClock);
        REQUIRE(r.ok());
        CHECK(r.notes.empty());
        CHECK(r.npc->config().mistakes == 0.05);
        CHECK(r.npc->config().gamma == 0.95);
    }
    auto r = SaveSession::open(
        path, parse({"--mistakes", "0.3", "--gamma", "0.9", "--alpha", "0.5"}), false, fixedClock);
    REQUIRE(r.ok());
    CHECK(r.npc->config().mistakes == 0.3);
    CHECK(r.npc->config().gamma == 0.9);
    CHECK(r.npc->config().alpha == std::optional<double>(0.5));
    REQUIRE(r.npc->hasPolicy());
    REQUIRE(r.notes.size() == 1);
    // In the order of agent/agent_settings.hpp (the save's order).
    CHECK(r.notes[0] == "with this save: prior (alpha), gamma, mistakes as asked; policy re-solved "
                        "from the saved counts");
    CHECK(r.npc->config().reactionTicks() == 6); // the difficulty's reaction follows
}
