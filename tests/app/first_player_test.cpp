// Issue 12: a fair game for a first-time player, and learning never lost by accident.
#include "dodge/app/save_session.hpp"
#include "dodge/app/session.hpp"
#include "dodge/persist/atomic_file.hpp"
#include "dodge/persist/save_store.hpp"
#include "persist/persist_support.hpp"

#include <doctest/doctest.h>
#include <filesystem>

using namespace dodge;
using app::SaveSession;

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

/** Tick a session `n` times, starting the next match whenever one ends. */
void tickSome(app::Session& s, int n) {
    for (int i = 0; i < n; ++i) {
        if (s.world().matchOver) {
            s.startNextMatch();
        }
        s.tick();
    }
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
        REQUIRE_FALSE(opened.session->saveNow(*s.npc(), s.world().tick).has_value());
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
        CHECK(r.error->hint == persist::notASaveHint()); // does not offer --new
        CHECK(dir.list() == std::vector<std::string>{"passwd"}); // no passwd.lock, no .bak
        CHECK(test::readBytes(path) == text);
    }
    // A real save still gets its lock while open.
    const std::string save = dir.file("s.dbsave");
    auto ok = SaveSession::open(save, smallOptions(), false, fixedClock);
    REQUIRE(ok.ok());
    CHECK(std::filesystem::exists(persist::lockPath(save)));
}
