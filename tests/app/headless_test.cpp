// The real binary's --headless runs: JSON summary, determinism, errors, --record and replay.
#include "support/temp_dir.hpp"

#include <atomic>
#include <cstdlib>
#include <doctest/doctest.h>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const std::string kBinary = DODGE_BINARY;
const std::string kData = std::string(DODGE_TEST_DATA) + "/headless/";

/** Every test's files in a fresh directory of its own. */
struct TempDir : dodge::test::TempDir {
    TempDir() : dodge::test::TempDir("headless_test") {}
};

std::string quote(const std::string& s) {
    std::string q = "'";
    for (const char c : s) {
        if (c == '\'') {
            q += "'\\''";
        } else {
            q += c;
        }
    }
    return q + "'";
}

std::string readFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

struct Result {
    int code = -1;
    std::string out;
    std::string err;
    std::string command;
};

/** Runs the binary with `args` (already shell-quoted where needed); stdin from `input` if set. */
Result run(const TempDir& dir, const std::string& args, const std::string& input = "") {
    static std::atomic<int> counter{0};
    const int n = counter++;
    const std::string out = dir.file("stdout" + std::to_string(n));
    const std::string err = dir.file("stderr" + std::to_string(n));
    Result r;
    r.command = quote(kBinary) + " " + args;
    const std::string cmd = r.command + " > " + quote(out) + " 2> " + quote(err) + " < " +
                            quote(input.empty() ? std::string("/dev/null") : input);
    const int status = std::system(cmd.c_str());
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = readFile(out);
    r.err = readFile(err);
    return r;
}

json parseSummary(const Result& r) {
    INFO(r.command);
    INFO("stderr: " << r.err);
    REQUIRE(r.code == 0);
    json j = json::parse(r.out, nullptr, false);
    REQUIRE_FALSE(j.is_discarded());
    REQUIRE(j.is_object());
    return j;
}

} // namespace

TEST_CASE("headless: a script run prints the documented JSON summary") {
    TempDir dir;
    const Result r =
        run(dir, "--headless --script " + quote(kData + "walk_and_throw.txt") + " --ticks 50");
    const json j = parseSummary(r);
    INFO(r.out);
    for (const char* key : {"program",
                            "version",
                            "seed",
                            "config",
                            "ticks",
                            "matches_finished",
                            "match",
                            "match_over",
                            "winner",
                            "score",
                            "thrown",
                            "hits",
                            "hits_taken",
                            "npc",
                            "final"}) {
        CAPTURE(key);
        CHECK(j.contains(key));
    }
    CHECK(j["program"] == "dodgeball");
    CHECK(j["seed"] == 42); // from the script's @seed
    CHECK(j["ticks"] == 50);
    const json& config = j["config"];
    CHECK(config["arena"] == json::array({25, 15}));
    CHECK(config["obstacles"] == 4);
    for (const char* key : {"ball_speed",
                            "cooldown",
                            "max_balls",
                            "score_limit",
                            "time_limit",
                            "state",
                            "zones",
                            "mode",
                            "train_ticks"}) {
        CAPTURE(key);
        CHECK(config.contains(key));
    }
    for (const char* group : {"score", "thrown", "hits", "hits_taken"}) {
        CAPTURE(group);
        REQUIRE(j[group].is_object());
        CHECK(j[group]["player"].is_number_integer());
        CHECK(j[group]["npc"].is_number_integer());
    }
    // The script throws twice (east at tick 5, south at tick 15); the cooldown allows both.
    CHECK(j["thrown"]["player"] == 2);
    CHECK(j["hits"]["player"] == j["hits_taken"]["npc"]);
    CHECK(j["hits"]["npc"] == j["hits_taken"]["player"]);
    CHECK(j["npc"]["driver"] == "learner");
    // After the script's 20 ticks the player stands; obstacles and the NPC may have blocked some
    // of its steps, so only ask for a cell inside the arena.
    const json& fin = j["final"];
    REQUIRE(fin["player"].is_array());
    REQUIRE(fin["npc"].is_array());
    CHECK(fin["player"][0].get<int>() >= 0);
    CHECK(fin["player"][0].get<int>() < 25);
    CHECK(fin["player"][1].get<int>() >= 0);
    CHECK(fin["player"][1].get<int>() < 15);
    CHECK(fin.contains("balls"));
    CHECK(fin.contains("rng"));
}

TEST_CASE("headless: a both-sides script: the player hits the standing NPC") {
    TempDir dir;
    const Result r = run(dir, "--headless --script " + quote(kData + "hit_standing_npc.txt"));
    const json j = parseSummary(r);
    INFO(r.out);
    CHECK(j["ticks"] == 15); // a script with an NPC column lasts its length
    CHECK(j["npc"]["driver"] == "script");
    CHECK(j["score"]["player"] == 1);
    CHECK(j["score"]["npc"] == 0);
    CHECK(j["hits"]["player"] == 1);
    CHECK(j["hits_taken"]["npc"] == 1);
    CHECK(j["thrown"]["player"] == 1);
    CHECK(j["thrown"]["npc"] == 0);
    CHECK(j["final"]["player"] == json::array({2, 7}));
    CHECK(j["final"]["npc"] == json::array({22, 7}));
    CHECK(j["final"]["balls"] == 0);
    CHECK(j["match_over"] == false);
}

TEST_CASE("headless: without --ticks the run lasts one match") {
    TempDir dir;
    const Result r = run(dir, "--headless --script " + quote(kData + "short_match.txt"));
    const json j = parseSummary(r);
    INFO(r.out);
    CHECK(j["ticks"] == 30);
    CHECK(j["match_over"] == true);
    CHECK(j["matches_finished"] == 1);
    CHECK(j["config"]["time_limit"] == 30);
}

TEST_CASE("headless: script directives set the run, explicit flags beat them") {
    TempDir dir;
    const std::string script = quote(kData + "small_arena.txt");
    const Result r = run(dir, "--headless --script " + script);
    const json j = parseSummary(r);
    INFO(r.out);
    CHECK(j["seed"] == 11);
    CHECK(j["ticks"] == 20); // @ticks
    CHECK(j["config"]["cooldown"] == 4);
    CHECK(j["config"]["obstacles"] == 0);
    CHECK(j["config"]["arena"] == json::array({12, 6}));
    // Walking east for 20 ticks ends at the east wall of a 12-wide arena, unless the NPC is in
    // the way; either way inside it.
    CHECK(j["final"]["player"][0].get<int>() < 12);
    CHECK(j["final"]["player"][1].get<int>() < 6);
    // Flags given on the command line win.
    const Result f = run(
        dir, "--headless --script " + script + " --cooldown 3 --seed 12 --ticks 7 --arena 20x10");
    const json k = parseSummary(f);
    INFO(f.out);
    CHECK(k["seed"] == 12);
    CHECK(k["ticks"] == 7);
    CHECK(k["config"]["cooldown"] == 3);
    CHECK(k["config"]["arena"] == json::array({20, 10}));
}

TEST_CASE("headless: same seed and script give byte-identical output, another seed does not") {
    TempDir dir;
    const std::string args =
        "--headless --script " + quote(kData + "walk_and_throw.txt") + " --ticks 3000";
    const Result a = run(dir, args);
    const Result b = run(dir, args);
    INFO(a.err << b.err);
    REQUIRE(a.code == 0);
    REQUIRE(b.code == 0);
    REQUIRE_FALSE(a.out.empty());
    CHECK(a.out == b.out);
    // --seed beats the script's @seed, and changes the game.
    const Result c = run(dir, args + " --seed 43");
    const json jc = parseSummary(c);
    CHECK(jc["seed"] == 43);
    CHECK(c.out != a.out);
    // stdin: the same script through --script - gives the same summary.
    const Result d = run(dir, "--headless --script - --ticks 3000", kData + "walk_and_throw.txt");
    INFO(d.err);
    CHECK(d.code == 0);
    CHECK(d.out == a.out);
}

TEST_CASE("headless: a malformed script exits 2 naming FILE:LINE: before any tick") {
    TempDir dir;
    const std::string script = kData + "malformed_line5.txt";
    const std::string record = dir.file("never.txt");
    const Result r =
        run(dir, "--headless --script " + quote(script) + " --ticks 10 --record " + quote(record));
    INFO(r.command);
    INFO("stderr: " << r.err);
    CHECK(r.code == 2);
    CHECK(r.err.find(script + ":5:") != std::string::npos);
    CHECK(r.err.find("jump") != std::string::npos);
    CHECK(r.out.empty());            // no summary: nothing ran
    CHECK_FALSE(fs::exists(record)); // not even the recorder was opened
    // A script that does not exist.
    const Result missing = run(dir, "--headless --script " + quote(dir.file("nope.txt")));
    CHECK(missing.code == 2);
    CHECK(missing.err.find("nope.txt") != std::string::npos);
    CHECK(missing.out.empty());
    // From stdin the name is <stdin>.
    const Result in = run(dir, "--headless --script -", script);
    CHECK(in.code == 2);
    CHECK(in.err.find("<stdin>:5:") != std::string::npos);
}

TEST_CASE("headless: unknown flags and bad values exit 2 naming the flag") {
    TempDir dir;
    const Result unknown = run(dir, "--headless --frobnicate 3");
    INFO(unknown.err);
    CHECK(unknown.code == 2);
    CHECK(unknown.err.find("--frobnicate") != std::string::npos);
    const Result badTicks = run(dir, "--headless --ticks many");
    INFO(badTicks.err);
    CHECK(badTicks.code == 2);
    CHECK(badTicks.err.find("--ticks") != std::string::npos);
    const Result badPlayer = run(dir, "--headless --player nobody --ticks 5");
    INFO(badPlayer.err);
    CHECK(badPlayer.code == 2);
    CHECK(badPlayer.err.find("--player") != std::string::npos);
    const Result badArena = run(dir, "--headless --arena 25by15 --ticks 5");
    INFO(badArena.err);
    CHECK(badArena.code == 2);
    CHECK(badArena.err.find("--arena") != std::string::npos);
    CHECK(badArena.out.empty());
}

TEST_CASE("headless: an output or script that cannot be opened or written is one line and its "
          "exit code") {
    // The core::Result and core::Status paths of --record, --trace and --script, end to end.
    TempDir dir;
    const std::string missing = dir.file("no-such-folder") + "/f";
    const auto check = [](const Result& r, int code, const std::string& line) {
        INFO(r.command);
        CHECK(r.code == code);
        CHECK(r.err == line);
        CHECK(r.out.empty());
    };
    check(run(dir, "--headless --ticks 5 --record " + quote(missing)),
          2,
          "dodgeball: --record: cannot write '" + missing + "': No such file or directory\n");
    check(run(dir, "--headless --ticks 5 --trace " + quote(missing)),
          2,
          "dodgeball: --trace: cannot write '" + missing + "': No such file or directory\n");
    check(run(dir, "--headless --script " + quote(missing)),
          2,
          "dodgeball: --script '" + missing + "': cannot read: No such file or directory\n");
    // Written, but the disk is full: reported at the end, an I/O error (exit 1).
    check(run(dir, "--headless --ticks 5 --record /dev/full"),
          1,
          "dodgeball: --record: writing '/dev/full' failed\n");
}

TEST_CASE("headless: --version and --help exit 0") {
    TempDir dir;
    const Result v = run(dir, "--version");
    CHECK(v.code == 0);
    CHECK(v.out.find("dodgeball") != std::string::npos);
    const Result h = run(dir, "--help");
    CHECK(h.code == 0);
    CHECK(h.out.find("--headless") != std::string::npos);
    CHECK(h.out.find("--script") != std::string::npos);
    // The version --version prints is the one the summary reports.
    const Result r = run(dir, "--headless --ticks 1");
    const json j = parseSummary(r);
    CHECK(v.out.find(j["version"].get<std::string>()) != std::string::npos);
}

TEST_CASE("headless: --record then --script of the recording reproduces the final state") {
    TempDir dir;
    for (const char* player : {"sidestepper", "charger"}) {
        CAPTURE(player);
        const std::string record = dir.file(std::string(player) + ".txt");
        const Result original = run(dir,
                                    std::string("--headless --player ") + player +
                                        " --ticks 2000 --seed 7 --record " + quote(record));
        const json a = parseSummary(original);
        REQUIRE(fs::exists(record));
        const std::string text = readFile(record);
        CHECK(text.rfind("# dodgeball script 1\n", 0) == 0);
        const Result replay = run(dir, "--headless --script " + quote(record));
        const json b = parseSummary(replay);
        INFO(original.out);
        INFO(replay.out);
        CHECK(b["ticks"] == 2000);
        CHECK(b["seed"] == a["seed"]);
        CHECK(b["config"]["arena"] == a["config"]["arena"]);
        CHECK(b["final"] == a["final"]);
        CHECK(b["score"] == a["score"]);
        CHECK(b["match"] == a["match"]);
        CHECK(b["thrown"] == a["thrown"]);
        CHECK(b["hits"] == a["hits"]);
        CHECK(b["npc"]["driver"] == "script");
        // Something happened in those 2000 ticks.
        CHECK(a["thrown"]["player"].get<int>() > 0);
        CHECK(a["matches_finished"].get<int>() >= 1);
        // Recording the replay gives the same text back (the commands, tick for tick).
        CAPTURE(text.substr(0, 200));
        const std::string again = dir.file(std::string(player) + "_again.txt");
        const Result rerecord =
            run(dir, "--headless --script " + quote(record) + " --record " + quote(again));
        REQUIRE(rerecord.code == 0);
        CHECK(readFile(again) == text);
    }
}

TEST_CASE("headless: a recording made in a non-default arena replays to the same final state") {
    // The recording says @arena 30x20; replaying it without --arena must use that arena.
    TempDir dir;
    const std::string record = dir.file("arena30x20.txt");
    const Result original = run(dir,
                                "--headless --player sidestepper --ticks 2000 --seed 3 "
                                "--arena 30x20 --record " +
                                    quote(record));
    const json a = parseSummary(original);
    REQUIRE(a["config"]["arena"] == json::array({30, 20}));
    REQUIRE(readFile(record).find("@arena 30x20\n") != std::string::npos);
    const Result replay = run(dir, "--headless --script " + quote(record));
    const json b = parseSummary(replay);
    INFO(original.out);
    INFO(replay.out);
    CHECK(b["config"]["arena"] == a["config"]["arena"]);
    CHECK(b["final"] == a["final"]);
    CHECK(b["score"] == a["score"]);
    CHECK(b["hits"] == a["hits"]);
}
