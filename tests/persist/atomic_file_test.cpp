/** @file Atomic writes: the backup, a full disk, and SIGKILL at random moments of a save loop. */
#include "dodge/core/result.hpp"
#include "dodge/persist/atomic_file.hpp"
#include "dodge/persist/save_codec.hpp"
#include "dodge/persist/save_store.hpp"
#include "persist/persist_support.hpp"

#include <csignal>
#include <doctest/doctest.h>
#include <filesystem>
#include <set>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

using namespace dodge;
using persist::BackupMode;

namespace {

/** Saves of one trained NPC that differ in sessionTick (and, every other one, in size). */
std::vector<std::string> saveVariants(int n) {
    const core::GameConfig game = test::smallGame();
    auto npc = test::trainNpc(game, agent::AgentConfig{}, 1200);
    persist::SaveData d = test::snapshotOf(*npc, game);
    std::vector<std::string> out;
    for (int i = 0; i < n; ++i) {
        d.meta.sessionTick = i;
        // Uncompressed ones are ~150 kB: a wider window for the kill to land mid-write.
        out.push_back(persist::encodeFile(d, persist::kFormatMinor, i % 2 == 0));
    }
    return out;
}

std::vector<std::string> tempsOf(const test::ScratchDir& dir, const std::string& name) {
    std::vector<std::string> out;
    for (const std::string& f : dir.list()) {
        if (f.rfind(name + ".tmp.", 0) == 0) {
            out.push_back(f);
        }
    }
    return out;
}

} // namespace

TEST_CASE("writeFileAtomic replaces the file and keeps the previous one as PATH.bak") {
    test::ScratchDir dir("atomic_backup");
    const std::string path = dir.file("a.dbsave");
    for (const BackupMode mode : {BackupMode::Link, BackupMode::Rename}) {
        std::filesystem::remove(path);
        std::filesystem::remove(persist::backupPath(path));
        REQUIRE(persist::writeFileAtomic(path, "one", mode).ok());
        CHECK(test::readBytes(path) == "one");
        CHECK_FALSE(std::filesystem::exists(persist::backupPath(path)));
        REQUIRE(persist::writeFileAtomic(path, "two", mode).ok());
        REQUIRE(persist::writeFileAtomic(path, "three", mode).ok());
        CHECK(test::readBytes(path) == "three");
        CHECK(test::readBytes(persist::backupPath(path)) == "two");
        CHECK(tempsOf(dir, "a.dbsave").empty());
    }
    REQUIRE(persist::writeFileAtomic(path, "four", BackupMode::None).ok());
    CHECK(test::readBytes(persist::backupPath(path)) == "two");
}

TEST_CASE("a full disk (file size limit) leaves the old save and its backup intact") {
    test::ScratchDir dir("atomic_full");
    const std::string path = dir.file("full.dbsave");
    REQUIRE(persist::writeFileAtomic(path, "old backup").ok());
    REQUIRE(persist::writeFileAtomic(path, "old save").ok());
    const pid_t pid = ::fork();
    if (pid == 0) {
        // A child, so the limit does not leak into the test binary: writes past 4 kB fail EFBIG.
        ::signal(SIGXFSZ, SIG_IGN);
        const rlimit limit{4096, 4096};
        ::setrlimit(RLIMIT_FSIZE, &limit);
        const core::Status w = persist::writeFileAtomic(path, std::string(100000, 'x'));
        const bool good = !w && w.message().find("cannot write " + path + ".tmp.") == 0 &&
                          w.message().find("the previous save is untouched") != std::string::npos;
        ::_exit(good ? 0 : 1);
    }
    int status = 0;
    ::waitpid(pid, &status, 0);
    REQUIRE(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 0);
    CHECK(test::readBytes(path) == "old save");
    CHECK(test::readBytes(persist::backupPath(path)) == "old backup");
    CHECK(tempsOf(dir, "full.dbsave").empty());
}

TEST_CASE("SIGKILL at random moments of a save loop: PATH (or PATH.bak) always loads") {
    const std::vector<std::string> variants = saveVariants(6);
    std::set<std::int64_t> valid;
    for (const std::string& v : variants) {
        valid.insert(persist::decodeFile(v).data->meta.sessionTick);
    }
    test::ScratchDir dir("atomic_kill");
    const std::string path = dir.file("k.dbsave");
    core::Rng rng(20240601); // fixed seed: the same kill times every run
    int orphans = 0;
    int fromBackup = 0;
    for (const BackupMode mode : {BackupMode::Link, BackupMode::Rename}) {
        REQUIRE(persist::writeFileAtomic(path, variants[0], mode).ok());
        for (int round = 0; round < 25; ++round) {
            CAPTURE(round);
            int ready[2];
            REQUIRE(::pipe(ready) == 0);
            const pid_t pid = ::fork();
            if (pid == 0) {
                ::close(ready[0]);
                [[maybe_unused]] const auto n = ::write(ready[1], "g", 1);
                for (std::size_t i = 1;; ++i) {
                    if (!persist::writeFileAtomic(path, variants[i % variants.size()], mode).ok()) {
                        ::_exit(3);
                    }
                }
            }
            ::close(ready[1]);
            char go = 0;
            REQUIRE(::read(ready[0], &go, 1) == 1);
            ::close(ready[0]);
            ::usleep(static_cast<useconds_t>(rng.below(40000))); // 0..40 ms into the loop
            ::kill(pid, SIGKILL);
            int status = 0;
            ::waitpid(pid, &status, 0);
            REQUIRE(WIFSIGNALED(status)); // killed mid-loop, not failed

            const auto loaded = persist::loadSave(path);
            REQUIRE_MESSAGE(std::holds_alternative<persist::LoadedSave>(loaded),
                            std::get<persist::SaveError>(loaded).message());
            const persist::LoadedSave& save = std::get<persist::LoadedSave>(loaded);
            CHECK(valid.count(save.data.meta.sessionTick) == 1);
            if (save.fromBackup) {
                CHECK(mode == BackupMode::Rename); // with links PATH is never missing
                ++fromBackup;
                // What the next session's first write does: PATH comes back.
                REQUIRE(persist::writeFileAtomic(path, variants[1], mode).ok());
            }
            orphans += persist::sweepTempFiles(path);
            CHECK(tempsOf(dir, "k.dbsave").empty());
        }
    }
    MESSAGE("50 kills: " << orphans << " left a temp file, " << fromBackup
                         << " hit the window where only PATH.bak existed");
}
