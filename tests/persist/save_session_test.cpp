/** @file SaveSession: fresh start, reload, --new keeps the backup, config checks, bad files left
 *  byte-identical, the lock across processes, background autosave, write errors, default path. */
#include "dodge/app/save_session.hpp"
#include "dodge/app/session.hpp"
#include "dodge/persist/atomic_file.hpp"
#include "dodge/persist/save_codec.hpp"
#include "dodge/persist/save_store.hpp"
#include "persist/persist_support.hpp"

#include <chrono>
#include <csignal>
#include <doctest/doctest.h>
#include <filesystem>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

using namespace dodge;
using app::SaveSession;
using persist::SaveProblem;

namespace {

std::int64_t fixedClock() {
    return 1700000000;
}

persist::SaveConfig smallConfig() {
    persist::SaveConfig c;
    c.game = test::smallGame();
    c.agent.state = agent::StateKind::Paper;
    c.agent.zones = 3;
    return c;
}

/** Train the session's NPC for a while, as a game would. */
void playSome(agent::LearningNpc& npc, const core::GameConfig& game, std::int64_t ticks) {
    core::World world = core::makeWorld(game);
    auto player = control::makeDemonstrator("kiter", 5);
    npc.setMode(agent::Mode::Fsm);
    agent::play(world, *player, npc, &npc, ticks);
    npc.computePolicy(world.tick);
    npc.setMode(agent::Mode::Mdp);
}

/** Run `body` in a child process; returns its exit code (or 128 + signal). */
template <typename F>
int inChild(F body) {
    const pid_t pid = ::fork();
    if (pid == 0) {
        int code = 1;
        try {
            code = body();
        } catch (...) {
            code = 99;
        }
        ::_exit(code);
    }
    int status = 0;
    ::waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

} // namespace

TEST_CASE("first run starts fresh and creates the save, the next run picks up where it left off") {
    test::ScratchDir dir("session_reload");
    const std::string path = dir.file("saves/default.dbsave"); // the folder is created
    const persist::SaveConfig config = smallConfig();
    std::uint64_t observations = 0;
    std::vector<std::size_t> policy;
    {
        auto opened = SaveSession::open(path, config, false, fixedClock);
        REQUIRE_MESSAGE(opened.ok(), opened.error->message());
        CHECK_FALSE(opened.loaded);
        CHECK(opened.npc->observations() == 0);
        playSome(*opened.npc, config.game, 1500);
        observations = opened.npc->observations();
        policy = opened.npc->zoneLevel().solved()->policy;
        REQUIRE(opened.session->saveNow(*opened.npc, 1500).ok());
        CHECK(opened.session->writes() == 1);
    }
    auto again = SaveSession::open(path, config, false, [] { return std::int64_t{1700000999}; });
    REQUIRE_MESSAGE(again.ok(), again.error->message());
    CHECK(again.loaded);
    CHECK(again.notes.empty());
    CHECK(again.npc->observations() == observations);
    CHECK(again.npc->ticksObserved() == 1500);
    REQUIRE(again.npc->hasPolicy());
    CHECK(again.npc->zoneLevel().solved()->policy == policy);
    REQUIRE(again.session->saveNow(*again.npc, 3).ok());
    const auto reread = persist::loadSave(path);
    REQUIRE(std::holds_alternative<persist::LoadedSave>(reread));
    const persist::SaveMeta& meta = std::get<persist::LoadedSave>(reread).data.meta;
    CHECK(meta.created == 1700000000); // kept from the first save
    CHECK(meta.updated == 1700000999);
    CHECK(meta.sessionTick == 3);
}

TEST_CASE("every write keeps the previous save as PATH.bak, --new keeps the old save as backup") {
    test::ScratchDir dir("session_backup");
    const std::string path = dir.file("s.dbsave");
    const persist::SaveConfig config = smallConfig();
    {
        auto a = SaveSession::open(path, config, false, fixedClock);
        REQUIRE(a.ok());
        playSome(*a.npc, config.game, 400);
        REQUIRE(a.session->saveNow(*a.npc, 1).ok());
        CHECK_FALSE(std::filesystem::exists(persist::backupPath(path)));
        playSome(*a.npc, config.game, 400);
        REQUIRE(a.session->saveNow(*a.npc, 2).ok());
        REQUIRE(std::filesystem::exists(persist::backupPath(path)));
        const auto bak = persist::decodeFile(test::readBytes(persist::backupPath(path)));
        REQUIRE(bak.ok());
        CHECK(bak.data->meta.sessionTick == 1);
    }
    const std::string before = test::readBytes(path);
    auto fresh = SaveSession::open(path, config, true, fixedClock);
    REQUIRE(fresh.ok());
    CHECK_FALSE(fresh.loaded);
    CHECK(fresh.npc->observations() == 0);
    REQUIRE(fresh.notes.size() == 1);
    CHECK(fresh.notes[0].find("starting fresh (--new)") == 0);
    CHECK(test::readBytes(path) == before); // nothing written until the first save
    REQUIRE(fresh.session->saveNow(*fresh.npc, 0).ok());
    CHECK(test::readBytes(persist::backupPath(path)) == before);
    const auto now = persist::decodeFile(test::readBytes(path));
    REQUIRE(now.ok());
    CHECK(now.data->observations() == 0);
}

TEST_CASE("a save made for other zones, state or arena: Mismatch naming both, file untouched") {
    test::ScratchDir dir("session_mismatch");
    const std::string path = dir.file("m.dbsave");
    persist::SaveConfig config = smallConfig();
    {
        auto a = SaveSession::open(path, config, false, fixedClock);
        REQUIRE(a.ok());
        REQUIRE(a.session->saveNow(*a.npc, 0).ok());
    }
    const std::string before = test::readBytes(path);
    const auto files = dir.list();

    persist::SaveConfig zones = config;
    zones.agent.zones = 4;
    auto r = SaveSession::open(path, zones, false, fixedClock);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error->kind == SaveProblem::Mismatch);
    CHECK(r.error->message() ==
          path + ": made for zones 3, this game asks for --zones 4. Run with the save's settings "
                 "(--arena 12x8 --obstacles 2 --seed 3 --state paper --zones 3), start fresh with "
                 "--new, or pick another file with --save PATH.");
    CHECK(r.npc == nullptr);

    persist::SaveConfig arena = config;
    arena.game.width = 14;
    r = SaveSession::open(path, arena, false, fixedClock);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error->problem ==
          "made for another arena (12x8, 2 obstacles, seed 3; this game has 14x8, 2 obstacles, "
          "seed 3)");

    persist::SaveConfig seed = config;
    seed.game.seed = 4; // other obstacle cells
    r = SaveSession::open(path, seed, false, fixedClock);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error->kind == SaveProblem::Mismatch);

    persist::SaveConfig state = config;
    state.agent.state = agent::StateKind::Ego;
    r = SaveSession::open(path, state, false, fixedClock);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error->problem == "made for state paper, this game asks for --state ego");

    CHECK(test::readBytes(path) == before);
    CHECK(dir.list() == files);

    // The rules and the learner settings may differ: the save's settings are kept, with a note.
    persist::SaveConfig knobs = config;
    knobs.game.ballSpeed = 3;
    knobs.agent.replan = 7;
    knobs.agent.gamma = 0.9; // a free setting, not given explicitly: the save's, silently
    auto ok = SaveSession::open(path, knobs, false, fixedClock);
    REQUIRE_MESSAGE(ok.ok(), ok.error->message());
    CHECK(ok.npc->config().replan == 20);
    CHECK(ok.npc->config().gamma == 0.95);
    REQUIRE(ok.notes.size() == 1);
    CHECK(ok.notes[0] == "keeping the save's learner settings: replan 20 (asked 7) (start with "
                         "--new to learn with the new ones)");
}

TEST_CASE("a save made with other hold ticks keeps its own and says so (the option counts)") {
    // The option zone level's segments (and its OptionStats' duration bins) were recorded with
    // the save's --hold-ticks: the save's value is kept, and the note names it.
    test::ScratchDir dir("session_hold");
    const std::string path = dir.file("h.dbsave");
    persist::SaveConfig config = smallConfig();
    config.agent.state = agent::StateKind::Ego; // the option zone level (record option)
    config.agent.holdTicks = 5;
    {
        auto a = SaveSession::open(path, config, false, fixedClock);
        REQUIRE_MESSAGE(a.ok(), a.error->message());
        playSome(*a.npc, config.game, 300);
        REQUIRE(a.session->saveNow(*a.npc, 300).ok());
    }
    {
        persist::SaveConfig asked = config;
        asked.agent.holdTicks = 9;
        auto r = SaveSession::open(path, asked, false, fixedClock);
        REQUIRE_MESSAGE(r.ok(), r.error->message());
        CHECK(r.npc->config().holdTicks == 5);
        CHECK(r.npc->zoneLevel().optionStats().maxTicks() == 5U);
        REQUIRE(r.notes.size() == 1);
        CHECK(r.notes[0] ==
              "keeping the save's learner settings: hold-ticks 5 (asked 9) (start with "
              "--new to learn with the new ones)");
    } // (the save is free again)
    // The same value: no note.
    auto same = SaveSession::open(path, config, false, fixedClock);
    REQUIRE_MESSAGE(same.ok(), same.error->message());
    CHECK(same.notes.empty());
}

TEST_CASE("without obstacles the seed does not change the arena, so the save still fits") {
    test::ScratchDir dir("session_seed");
    const std::string path = dir.file("o.dbsave");
    persist::SaveConfig config = smallConfig();
    config.game.obstacles = 0;
    {
        auto a = SaveSession::open(path, config, false, fixedClock);
        REQUIRE(a.ok());
        REQUIRE(a.session->saveNow(*a.npc, 0).ok());
    }
    config.game.seed = 77;
    auto b = SaveSession::open(path, config, false, fixedClock);
    CHECK(b.ok());
}

TEST_CASE("bad files through SaveSession::open: the typed error, and the file byte-identical") {
    test::ScratchDir dir("session_bad");
    const std::string path = dir.file("bad.dbsave");
    const persist::SaveConfig config = smallConfig();
    std::string good;
    {
        auto a = SaveSession::open(path, config, false, fixedClock);
        REQUIRE(a.ok());
        playSome(*a.npc, config.game, 300);
        REQUIRE(a.session->saveNow(*a.npc, 0).ok());
        good = test::readBytes(path);
    }
    std::filesystem::remove(path);
    struct Bad {
        const char* name;
        std::string bytes;
        SaveProblem kind;
    };
    std::string flipped = good;
    flipped[good.size() / 2] ^= 0x10;
    const std::vector<Bad> bads{
        {"empty", "", SaveProblem::Empty},
        {"text", "just some notes\n", SaveProblem::NotASave},
        {"truncated", good.substr(0, good.size() - 9), SaveProblem::Truncated},
        {"header only", good.substr(0, 30), SaveProblem::Truncated},
        {"bit flip", flipped, SaveProblem::Corrupt},
        {"trailing", good + "\n", SaveProblem::Corrupt},
    };
    for (const Bad& bad : bads) {
        CAPTURE(bad.name);
        test::writeBytes(path, bad.bytes);
        const auto files = dir.list();
        auto r = SaveSession::open(path, config, false, fixedClock);
        REQUIRE_FALSE(r.ok());
        CHECK(r.error->kind == bad.kind);
        CHECK(r.error->path == path);
        CHECK(r.error->message().find(path + ": ") == 0);
        if (bad.kind == SaveProblem::NotASave) {
            // Not ours: --new is not offered (it refuses such a file).
            CHECK(r.error->hint == persist::notASaveHint());
        } else {
            CHECK(r.error->message().find("Start fresh with --new, or pick another file with "
                                          "--save PATH.") != std::string::npos);
        }
        CHECK(r.session == nullptr);
        CHECK(test::readBytes(path) == bad.bytes);
        CHECK(dir.list() == files);
    }
    test::writeBytes(path, flipped);
    CHECK(SaveSession::open(path, config, false, fixedClock).error->message() ==
          path + ": bad checksum (the file is corrupt). Start fresh with --new, or pick another "
                 "file with --save PATH.");

    // A sample of single-bit flips, through the whole open path.
    for (std::size_t bit = 3; bit < good.size() * 8; bit += 97) {
        std::string bytes = good;
        bytes[bit / 8] ^= static_cast<char>(1u << (bit % 8));
        test::writeBytes(path, bytes);
        auto r = SaveSession::open(path, config, false, fixedClock);
        REQUIRE_FALSE(r.ok());
        CHECK(test::readBytes(path) == bytes);
    }
    // The lock is released after a failed open: a good file opens right away.
    test::writeBytes(path, good);
    CHECK(SaveSession::open(path, config, false, fixedClock).ok());
}

TEST_CASE("a corrupt save with a good backup: the hint names the backup, a missing save falls "
          "back to the backup") {
    test::ScratchDir dir("session_fallback");
    const std::string path = dir.file("f.dbsave");
    const persist::SaveConfig config = smallConfig();
    std::uint64_t observations = 0;
    {
        auto a = SaveSession::open(path, config, false, fixedClock);
        REQUIRE(a.ok());
        playSome(*a.npc, config.game, 300);
        observations = a.npc->observations();
        REQUIRE(a.session->saveNow(*a.npc, 0).ok());
        REQUIRE(a.session->saveNow(*a.npc, 1).ok()); // now PATH.bak exists too
    }
    const std::string good = test::readBytes(path);
    test::writeBytes(path, good.substr(0, 100));
    auto r = SaveSession::open(path, config, false, fixedClock);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error->hint.find("The backup " + persist::backupPath(path) + " looks good") == 0);

    std::filesystem::remove(path);
    auto b = SaveSession::open(path, config, false, fixedClock);
    REQUIRE_MESSAGE(b.ok(), b.error->message());
    CHECK(b.loaded);
    CHECK(b.npc->observations() == observations);
    REQUIRE(b.notes.size() == 1);
    CHECK(b.notes[0] == path + " is missing (a save was interrupted): loaded the backup " +
                            persist::backupPath(path));
}

TEST_CASE("a second game on the same save is told it is in use, with the holder's pid") {
    test::ScratchDir dir("session_lock");
    const std::string path = dir.file("locked.dbsave");
    const persist::SaveConfig config = smallConfig();
    auto holder = SaveSession::open(path, config, false, fixedClock);
    REQUIRE(holder.ok());
    const std::string expected =
        path + " is in use by another dodgeball (pid " + std::to_string(::getpid()) + ")";
    const int code = inChild([&] {
        auto second = SaveSession::open(path, config, false, fixedClock);
        if (second.ok()) {
            return 10;
        }
        if (second.error->kind != SaveProblem::InUse) {
            return 11;
        }
        return second.error->message().find(expected + ". Quit that game first") == 0 ? 0 : 12;
    });
    CHECK(code == 0);
    // Released with the session (or the process): a child can take it now.
    holder.session.reset();
    CHECK(inChild([&] {
              return SaveSession::open(path, config, false, fixedClock).ok() ? 0 : 1;
          }) == 0);
    // A lock held by a killed process is free again (flock dies with its holder).
    int ready[2];
    REQUIRE(::pipe(ready) == 0);
    const pid_t pid = ::fork();
    if (pid == 0) {
        auto s = SaveSession::open(path, config, false, fixedClock);
        const char byte = s.ok() ? 'y' : 'n';
        [[maybe_unused]] const auto n = ::write(ready[1], &byte, 1);
        ::pause();
        ::_exit(0);
    }
    char byte = 0;
    REQUIRE(::read(ready[0], &byte, 1) == 1);
    ::close(ready[0]);
    ::close(ready[1]);
    REQUIRE(byte == 'y');
    auto blocked = SaveSession::open(path, config, false, fixedClock);
    CHECK_FALSE(blocked.ok());
    ::kill(pid, SIGKILL);
    ::waitpid(pid, nullptr, 0);
    CHECK(SaveSession::open(path, config, false, fixedClock).ok());
}

TEST_CASE("autosave writes in the background, the latest snapshot wins, finish() waits") {
    test::ScratchDir dir("session_autosave");
    const std::string path = dir.file("auto.dbsave");
    const persist::SaveConfig config = smallConfig();
    auto s = SaveSession::open(path, config, false, fixedClock);
    REQUIRE(s.ok());
    for (std::int64_t tick = 1; tick <= 20; ++tick) {
        playSome(*s.npc, config.game, 20);
        s.session->autosave(*s.npc, tick);
    }
    CHECK(s.session->finish().ok());
    const std::uint64_t writes = s.session->writes();
    CHECK(writes >= 1);
    CHECK(writes <= 20);
    const auto saved = persist::decodeFile(test::readBytes(path));
    REQUIRE(saved.ok());
    CHECK(saved.data->meta.sessionTick == 20);
    CHECK(saved.data->observations() == s.npc->observations());
    // A synchronous save after autosaves is never overtaken by an older background write.
    s.session->autosave(*s.npc, 21);
    REQUIRE(s.session->saveNow(*s.npc, 22).ok());
    CHECK(s.session->finish().ok());
    CHECK(persist::decodeFile(test::readBytes(path)).data->meta.sessionTick == 22);
    CHECK(std::filesystem::exists(persist::backupPath(path)));
    // autosaveIfDue: not before the interval, and not when nothing changed.
    s.session->setAutosaveInterval(3600);
    CHECK_FALSE(s.session->autosaveIfDue(*s.npc, 23));
    s.session->setAutosaveInterval(1e-9);
    CHECK_FALSE(s.session->autosaveIfDue(*s.npc, 24)); // unchanged since the last snapshot
    playSome(*s.npc, config.game, 5);
    CHECK(s.session->autosaveIfDue(*s.npc, 25));
    CHECK(s.session->finish().ok());
    CHECK(persist::decodeFile(test::readBytes(path)).data->meta.sessionTick == 25);
}

TEST_CASE("a write error leaves the old save, is reported, and the session goes on") {
    test::ScratchDir dir("session_write_error");
    const std::string folder = dir.file("sub");
    const std::string path = folder + "/w.dbsave";
    const persist::SaveConfig config = smallConfig();
    auto s = SaveSession::open(path, config, false, fixedClock);
    REQUIRE(s.ok());
    REQUIRE(s.session->saveNow(*s.npc, 1).ok());
    const std::string before = test::readBytes(path);
    // Make the folder unusable for new files even for root: swap it for a plain file.
    std::filesystem::rename(folder, dir.file("moved"));
    test::writeBytes(folder, "not a folder");
    const auto e = s.session->saveNow(*s.npc, 2);
    REQUIRE_FALSE(e.ok());
    CHECK(e.message().find(path + ": saving failed: cannot create a temporary file in " + folder) ==
          0);
    CHECK(e.message().find("the previous save is untouched") != std::string::npos);
    s.session->autosave(*s.npc, 3);
    const auto background = s.session->finish();
    REQUIRE_FALSE(background.ok());
    CHECK(background.message().find("saving failed") != std::string::npos);
    CHECK(s.session->takeError().ok()); // reported once
    std::filesystem::remove(folder);
    std::filesystem::rename(dir.file("moved"), folder);
    CHECK(test::readBytes(path) == before);
    REQUIRE(s.session->saveNow(*s.npc, 4).ok());
}

TEST_CASE("orphaned temp files of the save are swept at open, others are left alone") {
    test::ScratchDir dir("session_sweep");
    const std::string path = dir.file("x.dbsave");
    test::writeBytes(path + ".tmp.abc123", "half a save");
    test::writeBytes(path + ".tmp.zzzzzz", "another");
    test::writeBytes(dir.file("y.dbsave.tmp.abc123"), "someone else's");
    test::writeBytes(path + ".tmp.notmine", "7 chars");
    auto s = SaveSession::open(path, smallConfig(), false, fixedClock);
    REQUIRE(s.ok());
    REQUIRE(s.notes.size() == 1);
    CHECK(s.notes[0].find("removed 2 unfinished temporary file(s)") == 0);
    CHECK(dir.list() ==
          std::vector<std::string>{"x.dbsave.lock", "x.dbsave.tmp.notmine", "y.dbsave.tmp.abc123"});
}

TEST_CASE("defaultSavePath: the project's saves/ from the build tree, else XDG, else ~/.local") {
    test::ScratchDir dir("default_path");
    std::filesystem::create_directories(dir.file("project/saves"));
    CHECK(app::defaultSavePathFor(dir.file("project"), "/xdg", "/home/u") ==
          dir.file("project/saves/default.dbsave"));
    CHECK(app::defaultSavePathFor(dir.file("gone"), "/xdg", "/home/u") ==
          "/xdg/dodgeball/default.dbsave");
    CHECK(app::defaultSavePathFor("", "relative/xdg", "/home/u") ==
          "/home/u/.local/share/dodgeball/default.dbsave");
    CHECK(app::defaultSavePathFor("", nullptr, "/home/u") ==
          "/home/u/.local/share/dodgeball/default.dbsave");
    CHECK(app::defaultSavePathFor("", nullptr, nullptr) == "default.dbsave");
    // Built from this tree, which has saves/.
    CHECK(app::defaultSavePath().find("/saves/default.dbsave") != std::string::npos);
}

TEST_CASE("a symlinked save is written where it points, a folder in its place is refused") {
    test::ScratchDir dir("session_symlink");
    std::filesystem::create_directories(dir.file("real"));
    const std::string target = dir.file("real/target.dbsave");
    const std::string link = dir.file("link.dbsave");
    std::filesystem::create_symlink(target, link);
    {
        auto s = SaveSession::open(link, smallConfig(), false, fixedClock);
        REQUIRE(s.ok());
        CHECK(s.session->path() == target);
        REQUIRE(s.session->saveNow(*s.npc, 1).ok());
        REQUIRE(s.session->saveNow(*s.npc, 2).ok());
    }
    CHECK(std::filesystem::is_symlink(link));
    CHECK(persist::decodeFile(test::readBytes(link)).ok());
    CHECK(std::filesystem::exists(target + ".bak"));

    const std::string folder = dir.file("folder.dbsave");
    std::filesystem::create_directories(folder);
    auto r = SaveSession::open(folder, smallConfig(), false, fixedClock);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error->message() == folder + ": cannot read: is a folder. Start fresh with --new, or "
                                         "pick another file with --save PATH.");
    auto fresh = SaveSession::open(folder, smallConfig(), true, fixedClock);
    REQUIRE(fresh.ok());
    const auto e = fresh.session->saveNow(*fresh.npc, 0);
    REQUIRE_FALSE(e.ok());
    CHECK(e.message().find("is not a regular file; nothing was written") != std::string::npos);
    CHECK(std::filesystem::is_directory(folder));
}

TEST_CASE("quitting asks to confirm only when learning would be lost: no save, or a failing one") {
    test::ScratchDir dir("session_quit_confirm");
    const std::string folder = dir.file("sub");
    const std::string path = folder + "/q.dbsave";
    const persist::SaveConfig config = smallConfig();
    auto s = SaveSession::open(path, config, false, fixedClock);
    REQUIRE(s.ok());
    app::Session::Options so;
    so.game = config.game;
    so.agent = config.agent;
    so.mode = agent::Mode::Fsm;
    app::Session session(so, std::move(s.npc));
    for (int i = 0; i < 50; ++i) {
        session.tick();
    }
    REQUIRE(session.npc()->observations() > 0);
    CHECK(session.unsavedLearning()); // no save attached: quitting loses it
    session.setSaves(s.session.get());
    CHECK_FALSE(session.unsavedLearning()); // the game saves on the way out
    // A failing save (its folder replaced by a file): the next autosave reports an error, and
    // from then on quitting would lose the learning again.
    std::filesystem::rename(folder, dir.file("moved"));
    test::writeBytes(folder, "not a folder");
    s.session->setAutosaveInterval(1e-6);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (!session.unsavedLearning() && std::chrono::steady_clock::now() < deadline) {
        if (session.world().matchOver) {
            session.startNextMatch(); // the idle player loses quickly; keep the NPC learning
        }
        session.tick();
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    CHECK(session.unsavedLearning());
    s.session->setAutosaveInterval(0);
    (void)s.session->finish();
    std::filesystem::remove(folder);
    std::filesystem::rename(dir.file("moved"), folder);
}
