/** @file A save written in format 1.0 (before imitation learning) still loads, and is upgraded
 *  to the current minor by the next write. The fixture is tests/data/saves/format_1_0.dbsave;
 *  regenerate it with DODGE_WRITE_FIXTURES=1 ./dodge_tests -tc="*previous minor*". */
#include "dodge/app/save_session.hpp"
#include "dodge/persist/atomic_file.hpp"
#include "dodge/persist/save_codec.hpp"
#include "persist/persist_support.hpp"

#include <cstdlib>
#include <doctest/doctest.h>
#include <filesystem>

using namespace dodge;

namespace {

const std::string kFixture = std::string(DODGE_TEST_DATA) + "/saves/format_1_0.dbsave";

persist::SaveConfig fixtureConfig() {
    persist::SaveConfig c;
    c.game = test::smallGame(11);
    c.agent.state = agent::StateKind::Paper;
    c.agent.zones = 2;
    return c;
}

/** The fixture generator path: a short training, written by the 1.0 writer, uncompressed. */
std::string makeFixture() {
    const persist::SaveConfig c = fixtureConfig();
    auto npc = test::trainNpc(c.game, c.agent, 500);
    persist::SaveData d = test::snapshotOf(*npc, c.game);
    d.meta.program = "0.1.0";
    d.levels[0].solved->solveMs = 0; // wall-clock: keep the fixture reproducible
    return persist::encodeFile(d, 0, false);
}

} // namespace

TEST_CASE("a save of the previous minor format (1.0) loads") {
    if (std::getenv("DODGE_WRITE_FIXTURES") != nullptr) {
        std::filesystem::create_directories(std::filesystem::path(kFixture).parent_path());
        test::writeBytes(kFixture, makeFixture());
        MESSAGE("wrote " << kFixture);
    }
    const std::string bytes = test::readBytes(kFixture);
    REQUIRE_MESSAGE(!bytes.empty(), "missing fixture " << kFixture);
    const persist::DecodeResult r = persist::decodeFile(bytes);
    REQUIRE_MESSAGE(r.ok(), r.problem);
    const persist::SaveData& d = *r.data;
    CHECK(d.meta.major == 1);
    CHECK(d.meta.minor == 0);
    CHECK(r.frame.minor == 0);
    CHECK(d.meta.program == "0.1.0");
    CHECK(d.game == fixtureConfig().game);
    CHECK(d.agent.state == agent::StateKind::Paper);
    CHECK(d.agent.zones == 2);
    CHECK(d.agent.imitation == 0.0); // not in 1.0: the default
    REQUIRE(d.levels.size() == 1);
    CHECK(d.levels[0].human.empty()); // not in 1.0
    CHECK(d.levels[0].records > 50);
    REQUIRE(d.levels[0].solved.has_value());

    // The 1.0 writer path reproduces the fixture byte for byte.
    CHECK(persist::encodeFile(d, 0, false) == bytes);

    // A game opens it, plays with its policy, and the next write upgrades it to 1.1.
    test::ScratchDir dir("previous_minor");
    const std::string path = dir.file("old.dbsave");
    test::writeBytes(path, bytes);
    auto opened =
        app::SaveSession::open(path, fixtureConfig(), false, [] { return std::int64_t{5}; });
    REQUIRE_MESSAGE(opened.ok(), opened.error->message());
    CHECK(opened.loaded);
    REQUIRE(opened.npc->hasPolicy());
    CHECK(opened.npc->observations() == d.levels[0].records);
    CHECK(opened.npc->zoneLevel().solved()->policy ==
          std::vector<std::size_t>(d.levels[0].solved->policy.begin(),
                                   d.levels[0].solved->policy.end()));
    CHECK(test::decisions(*opened.npc, fixtureConfig().game, 200).size() == 200);
    REQUIRE(opened.session->saveNow(*opened.npc, 200).ok());
    const persist::DecodeResult upgraded = persist::decodeFile(test::readBytes(path));
    REQUIRE(upgraded.ok());
    CHECK(upgraded.frame.minor == persist::kFormatMinor);
    CHECK(upgraded.data->meta.created == d.meta.created);
    CHECK(upgraded.data->levels[0].records > d.levels[0].records);
    CHECK(test::readBytes(persist::backupPath(path)) == bytes); // the 1.0 file is the backup
}

// tests/data/saves/format_1_2_ego.dbsave was written by dodgeball at commit 47e1ae8 (format 1.2,
// before the poised-opponent ego states): `dodgeball --headless --arena 12x8 --obstacles 2
// --seed 3 --ticks 700 --player sidestepper --save format_1_2_ego.dbsave`.
TEST_CASE("an ego save of format 1.2 loads with its counts kept and its policies re-solved") {
    const std::string old = std::string(DODGE_TEST_DATA) + "/saves/format_1_2_ego.dbsave";
    const std::string bytes = test::readBytes(old);
    REQUIRE_MESSAGE(!bytes.empty(), "missing fixture " << old);
    const persist::DecodeResult r = persist::decodeFile(bytes);
    REQUIRE_MESSAGE(r.ok(), r.problem);
    const persist::SaveData& d = *r.data;
    CHECK(r.frame.minor == 2);
    CHECK(d.meta.upgraded.find("re-solved") != std::string::npos);
    REQUIRE(d.levels.size() == 2);
    CHECK(d.levels[0].records == 555); // save info of the fixture, as written
    CHECK(d.levels[1].records == 1121);
    CHECK(d.levels[1].states == 1184); // the old 800 states, then the poised ones
    CHECK_FALSE(d.levels[0].solved.has_value());
    CHECK_FALSE(d.levels[1].solved.has_value());

    test::ScratchDir dir("previous_minor_ego");
    const std::string path = dir.file("old.dbsave");
    test::writeBytes(path, bytes);
    persist::SaveConfig c;
    c.game = d.game;
    c.agent = d.agent;
    auto opened = app::SaveSession::open(path, c, false, [] { return std::int64_t{5}; });
    REQUIRE_MESSAGE(opened.ok(), opened.error->message());
    CHECK(opened.loaded);
    CHECK(opened.npc->observations() == 555 + 1121);
    CHECK(opened.npc->hasPolicy()); // re-solved from the kept counts
    CHECK(test::decisions(*opened.npc, c.game, 200).size() == 200);
    REQUIRE(opened.session->saveNow(*opened.npc, 200).ok());
    const persist::DecodeResult upgraded = persist::decodeFile(test::readBytes(path));
    REQUIRE(upgraded.ok());
    CHECK(upgraded.frame.minor == persist::kFormatMinor);
    CHECK(upgraded.data->meta.upgraded.empty());
    CHECK(upgraded.data->levels[1].states == 1184);
    CHECK(test::readBytes(persist::backupPath(path)) == bytes); // the 1.2 file is the backup
}
