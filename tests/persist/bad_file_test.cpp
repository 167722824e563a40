/** @file Bad files: every truncation and bit flip, wrong magic, versions, NaN, trailing bytes. */
#include "dodge/persist/save_codec.hpp"
#include "dodge/persist/save_store.hpp"
#include "persist/persist_support.hpp"

#include <cmath>
#include <cstring>
#include <doctest/doctest.h>
#include <limits>

using namespace dodge;
using persist::SaveProblem;

namespace {

/** A small deflated save (paper state, zones 2: 32 states) with a policy. */
const std::string& smallSave() {
    static const std::string bytes = [] {
        core::GameConfig game = test::smallGame();
        agent::AgentConfig config;
        config.state = agent::StateKind::Paper;
        config.zones = 2;
        config.imitation = 0.25;
        auto npc = test::trainNpc(game, config, 600);
        return persist::encodeFile(test::snapshotOf(*npc, game));
    }();
    return bytes;
}

/** Rewrite header fields and fix both checksums, as a real (newer or odd) writer would. */
std::string withHeader(std::string bytes, std::uint16_t major, std::uint16_t minor) {
    auto put16 = [&bytes](std::size_t at, std::uint16_t v) {
        bytes[at] = static_cast<char>(v & 0xff);
        bytes[at + 1] = static_cast<char>(v >> 8);
    };
    put16(8, major);
    put16(10, minor);
    const std::string head = bytes.substr(0, 36);
    const std::uint32_t crc = [&head] {
        // CRC-32 (zlib polynomial), bitwise: independent of the code under test.
        std::uint32_t c = 0xffffffffu;
        for (const char ch : head) {
            c ^= static_cast<unsigned char>(ch);
            for (int k = 0; k < 8; ++k) {
                c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
            }
        }
        return ~c;
    }();
    for (std::size_t i = 0; i < 4; ++i) {
        bytes[36 + i] = static_cast<char>((crc >> (8 * i)) & 0xff);
    }
    return bytes;
}

bool isTyped(const persist::DecodeResult& r) {
    return !r.ok() && !r.problem.empty() && r.problem.back() != '.';
}

} // namespace

TEST_CASE("the small golden save decodes") {
    const persist::DecodeResult r = persist::decodeFile(smallSave());
    REQUIRE_MESSAGE(r.ok(), r.problem);
    CHECK(r.data->levels.size() == 1);
    CHECK(r.data->levels[0].solved.has_value());
    MESSAGE("small save: " << smallSave().size() << " bytes");
}

TEST_CASE("an empty file, a wrong magic, a text file: the typed error") {
    CHECK(persist::decodeFile("").kind == SaveProblem::Empty);
    CHECK(persist::decodeFile("").problem == "the file is empty (0 bytes)");
    for (const std::string& text : {std::string("hello"),
                                    std::string("dodgeball-mdp 1\nstates 2\n"),
                                    std::string(100, '\0')}) {
        const auto r = persist::decodeFile(text);
        CHECK(r.kind == SaveProblem::NotASave);
        CHECK(r.problem == "not a dodgeball save");
    }
    std::string mangled = smallSave();
    mangled[4] = '\n'; // a CR LF -> LF conversion shifts everything
    CHECK(persist::decodeFile(mangled).kind == SaveProblem::NotASave);
}

TEST_CASE("truncated at every length: a typed error, never a crash") {
    const std::string& full = smallSave();
    for (std::size_t n = 0; n < full.size(); ++n) {
        CAPTURE(n);
        const persist::DecodeResult r = persist::decodeFile(std::string_view(full).substr(0, n));
        REQUIRE(isTyped(r));
        CHECK((r.kind == SaveProblem::Truncated || (n == 0 && r.kind == SaveProblem::Empty)));
    }
}

TEST_CASE("every single-bit flip: a typed error, never a crash") {
    const std::string& full = smallSave();
    std::string bytes = full;
    std::size_t checksum = 0;
    std::size_t other = 0;
    for (std::size_t bit = 0; bit < bytes.size() * 8; ++bit) {
        const char mask = static_cast<char>(1u << (bit % 8));
        bytes[bit / 8] ^= mask;
        const persist::DecodeResult r = persist::decodeFile(bytes);
        bytes[bit / 8] ^= mask;
        if (!isTyped(r)) {
            FAIL("bit " << bit << " decoded: " << (r.ok() ? "ok" : r.problem));
        }
        (r.problem.find("checksum") != std::string::npos ? checksum : other) += 1;
    }
    CHECK(bytes == full);
    MESSAGE(checksum << " flips caught by a checksum, " << other << " by another check");
    CHECK(checksum > other);
}

TEST_CASE("bit flips behind valid checksums: the content checks hold (decoder robustness)") {
    // Decode the raw payload with every 7th bit flipped: each must decode or fail typed. Flips
    // of a count can decode fine; flips of an index or a length must be caught.
    const persist::DecodeResult good = persist::decodeFile(smallSave());
    REQUIRE(good.ok());
    std::string raw = persist::encodePayload(*good.data);
    std::size_t rejected = 0;
    std::size_t accepted = 0;
    for (std::size_t bit = 0; bit < raw.size() * 8; bit += 7) {
        const char mask = static_cast<char>(1u << (bit % 8));
        raw[bit / 8] ^= mask;
        const persist::DecodeResult r = persist::decodePayload(raw, persist::kFormatMinor);
        raw[bit / 8] ^= mask;
        if (r.ok()) {
            ++accepted;
            // Whatever decodes must encode back to exactly these bytes (a canonical format).
            raw[bit / 8] ^= mask;
            CHECK(persist::encodePayload(*r.data) == raw);
            raw[bit / 8] ^= mask;
        } else {
            REQUIRE(isTyped(r));
            ++rejected;
        }
    }
    MESSAGE(rejected << " rejected, " << accepted << " decoded to another valid save");
    CHECK(rejected > 0);
}

TEST_CASE("a bad checksum is reported as the file being corrupt") {
    std::string bytes = smallSave();
    bytes[bytes.size() - 1] ^= 0x40;
    const persist::DecodeResult r = persist::decodeFile(bytes);
    CHECK(r.kind == SaveProblem::Corrupt);
    CHECK(r.problem == "bad checksum (the file is corrupt)");
}

TEST_CASE("trailing bytes after the payload are corruption") {
    const persist::DecodeResult r = persist::decodeFile(smallSave() + "x");
    CHECK(r.kind == SaveProblem::Corrupt);
    CHECK(r.problem == "1 trailing bytes after the save (the file is corrupt)");
    // ...and inside the payload too.
    const persist::DecodeResult good = persist::decodeFile(smallSave());
    REQUIRE(good.ok());
    const std::string raw = persist::encodePayload(*good.data) + std::string(3, '\0');
    const persist::DecodeResult inner =
        persist::decodeFile(persist::framePayload(raw, persist::kFormatMinor, true));
    CHECK(inner.kind == SaveProblem::Corrupt);
    CHECK(inner.problem.find("3 trailing bytes after the content") != std::string::npos);
}

TEST_CASE("a newer format is refused naming both versions, an older major is unsupported") {
    const std::string& bytes = smallSave();
    const auto newerMinor = persist::decodeFile(withHeader(bytes, 1, persist::kFormatMinor + 1));
    CHECK(newerMinor.kind == SaveProblem::TooNew);
    const std::string current = "1." + std::to_string(persist::kFormatMinor);
    CHECK(newerMinor.problem == "save format 1." + std::to_string(persist::kFormatMinor + 1) +
                                    " was written by a newer dodgeball; this one reads formats "
                                    "1.0 to " +
                                    current);
    const auto newerMajor = persist::decodeFile(withHeader(bytes, 2, 0));
    CHECK(newerMajor.kind == SaveProblem::TooNew);
    CHECK(newerMajor.problem.find("save format 2.0") == 0);
    CHECK(newerMajor.problem.find(current) != std::string::npos);
    const auto older = persist::decodeFile(withHeader(bytes, 0, 9));
    CHECK(older.kind == SaveProblem::Unsupported);
    CHECK(older.problem.find("0.9") != std::string::npos);
    // Without the matching header checksum the same edit is plain corruption.
    std::string edited = bytes;
    edited[8] = 2;
    CHECK(persist::decodeFile(edited).problem == "bad header checksum (the file is corrupt)");
}

TEST_CASE("NaN and Inf are refused wherever a number is stored") {
    const core::GameConfig game = test::smallGame();
    agent::AgentConfig config;
    config.state = agent::StateKind::Paper;
    config.zones = 2;
    auto npc = test::trainNpc(game, config, 300);
    persist::SaveData base = test::snapshotOf(*npc, game);
    REQUIRE_FALSE(base.levels[0].pairs.empty());
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    auto rejects = [](const persist::SaveData& d, const char* what) {
        const auto r = persist::decodeFile(persist::encodeFile(d));
        CHECK_MESSAGE(r.kind == SaveProblem::Corrupt, what);
        CHECK_MESSAGE(r.problem.find(what) != std::string::npos, r.problem);
    };
    for (const double bad : {nan, inf, -inf}) {
        CAPTURE(bad);
        persist::SaveData d = base;
        d.agent.gamma = bad;
        rejects(d, "gamma");
        d = base;
        d.levels[0].pairs[0].successors[0].n = bad;
        rejects(d, "count");
        d = base;
        d.levels[0].pairs[0].rewardSum = bad;
        rejects(d, "reward sum");
        d = base;
        d.levels[0].solved->values[3] = bad;
        rejects(d, "value");
        d = base;
        d.levels[0].solved->q[5] = bad;
        rejects(d, "q");
        d = base;
        d.agent.rewards.hit = bad;
        rejects(d, "reward hit");
    }
}

TEST_CASE("indices and dimensions are checked against the stored configuration") {
    const core::GameConfig game = test::smallGame();
    agent::AgentConfig config;
    config.state = agent::StateKind::Paper;
    config.zones = 2;
    auto npc = test::trainNpc(game, config, 300);
    const persist::SaveData base = test::snapshotOf(*npc, game);
    auto problem = [](const persist::SaveData& d) {
        return persist::decodeFile(persist::encodeFile(d)).problem;
    };
    persist::SaveData d = base;
    d.levels[0].pairs.back().successors[0].s1 = 32;
    CHECK(problem(d).find("successor: state 32 out of range [0, 32)") != std::string::npos);
    d = base;
    d.levels[0].pairs.back().row = 128;
    CHECK(problem(d).find("out of range [0, 128)") != std::string::npos);
    d = base;
    d.agent.zones = 3; // 162 states, but the level says 32
    CHECK(problem(d).find("states: 32 where the configuration has 162") != std::string::npos);
    d = base;
    d.levels[0].solved->policy[0] = 4;
    CHECK(problem(d).find("policy action: 4 out of range [0, 4)") != std::string::npos);
    d = base;
    d.agent.zones = 13; // more zones than the 8 rows of the arena
    CHECK(problem(d).find("zones: 13 out of range [2, 8]") != std::string::npos);
    d = base;
    d.levels[0].pairs[0].successors.push_back(d.levels[0].pairs[0].successors[0]);
    CHECK(problem(d).find("listed twice") != std::string::npos);
    d = base;
    std::swap(d.levels[0].pairs[0], d.levels[0].pairs[1]);
    CHECK(problem(d).find("not after row") != std::string::npos);
    d = base;
    d.agent.state = agent::StateKind::Ego; // claims two levels, has one
    CHECK(problem(d).find("level count: 1 where state ego has 2") != std::string::npos);
}

TEST_CASE("a huge declared length fails before allocating") {
    const persist::DecodeResult good = persist::decodeFile(smallSave());
    REQUIRE(good.ok());
    std::string raw = persist::encodePayload(*good.data);
    // The zone level's pair count follows the configuration, the level count (1 byte) and the
    // level's kind, S, A and record count (17 bytes). Patch it to 2^32 - 1.
    persist::SaveData noLevels = *good.data;
    noLevels.levels.clear();
    noLevels.style.clear();
    // From 1.5 the calm style (an empty one: its u32 count) and the persistence (8 f64) follow
    // the levels.
    const std::size_t tail = 4 + 8 * 8;
    const std::size_t at =
        persist::encodePayload(noLevels, persist::kFormatMinor).size() - tail + 17;
    REQUIRE(at + 4 <= raw.size());
    raw.replace(at, 4, "\xff\xff\xff\xff");
    const auto r = persist::decodePayload(raw, persist::kFormatMinor);
    CHECK(r.kind == SaveProblem::Corrupt);
    CHECK(r.problem.find("do not fit") != std::string::npos);
}

TEST_CASE("loadSave on a newer save: the hint does not suggest --new, which would rotate it away") {
    test::ScratchDir dir("bad_newer");
    const std::string path = dir.file("newer.dbsave");
    const int newer = persist::kFormatMinor + 1;
    test::writeBytes(path, withHeader(smallSave(), 1, newer));
    const auto r = persist::loadSave(path);
    REQUIRE(std::holds_alternative<persist::SaveError>(r));
    const persist::SaveError& e = std::get<persist::SaveError>(r);
    CHECK(e.kind == SaveProblem::TooNew);
    CHECK(e.message() == path + ": save format 1." + std::to_string(newer) +
                             " was written by a newer dodgeball; this one reads formats 1.0 to "
                             "1." +
                             std::to_string(persist::kFormatMinor) +
                             ". Run the newer dodgeball that wrote it, or pick another file with "
                             "--save PATH.");
}

TEST_CASE("decoding is canonical: alpha auto must store +0.0, not -0.0 (found by the fuzzer)") {
    persist::SaveData d = *persist::decodeFile(smallSave()).data;
    d.agent.alpha.reset();
    std::string raw = persist::encodePayload(d);
    // alpha follows: program (u16 + text), 4 x i64, the game (40 bytes), and the agent's state,
    // zones, ego opponent, two rules, source and the "alpha given" flag (10 bytes).
    const std::size_t at = 2 + d.meta.program.size() + 32 + 40 + 10;
    REQUIRE(raw.substr(at, 8) == std::string(8, '\0'));
    CHECK(persist::decodePayload(raw, persist::kFormatMinor).ok());
    raw[at + 7] = static_cast<char>(0x80); // -0.0
    const auto r = persist::decodePayload(raw, persist::kFormatMinor);
    CHECK(r.kind == SaveProblem::Corrupt);
    CHECK(r.problem.find("alpha: a value is stored for alpha auto") != std::string::npos);
}
