// Scripts: parsing, errors with line numbers, directives, ScriptController, writer, replay.
#include "dodge/control/script.hpp"
#include "dodge/control/script_controller.hpp"
#include "dodge/control/simple_controllers.hpp"
#include "dodge/core/rng.hpp"
#include "dodge/core/world.hpp"

#include <doctest/doctest.h>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

namespace {

using dodge::control::ParseResult;
using dodge::control::parseScript;
using dodge::control::Script;
using dodge::control::ScriptCommand;
using dodge::control::ScriptController;
using dodge::control::ScriptTick;
using dodge::control::ScriptWriter;
using dodge::core::Command;
using dodge::core::Dir;
using dodge::core::kNpc;
using dodge::core::kPlayer;

Script parseOk(std::string_view text) {
    ParseResult r = parseScript(text, "test.txt");
    if (!r.ok()) {
        FAIL("unexpected parse error: " << r.error().message);
    }
    return std::move(r).script();
}

std::vector<ScriptTick> expand(const Script& s) {
    std::vector<ScriptTick> out;
    for (const ScriptTick& t : s.ticks()) {
        out.push_back(t);
    }
    return out;
}

std::string readFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    REQUIRE_MESSAGE(in.good(), "cannot open " << path);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

constexpr ScriptCommand cmd(Dir move, Dir throwDir = Dir::None, bool facing = false) {
    return ScriptCommand{move, throwDir, facing};
}

/** An open arena (no obstacles) for engine-level script tests. */
dodge::core::GameConfig openConfig() {
    dodge::core::GameConfig c;
    c.obstacles = 0;
    c.seed = 5;
    return c;
}

} // namespace

TEST_CASE("script: each move and throw word parses to its command") {
    const Script s = parseOk("n\ne\ns\nw\n.\nN\nE\nS\nW\n"
                             "t\ntn\nte\nts\ntw\n"
                             "e tn\n. tw\nts w\nS T\n");
    const std::vector<ScriptCommand> want{
        cmd(Dir::N),
        cmd(Dir::E),
        cmd(Dir::S),
        cmd(Dir::W),
        cmd(Dir::None),
        cmd(Dir::N),
        cmd(Dir::E),
        cmd(Dir::S),
        cmd(Dir::W),
        cmd(Dir::None, Dir::None, true),
        cmd(Dir::None, Dir::N),
        cmd(Dir::None, Dir::E),
        cmd(Dir::None, Dir::S),
        cmd(Dir::None, Dir::W),
        cmd(Dir::E, Dir::N),
        cmd(Dir::None, Dir::W),
        cmd(Dir::W, Dir::S),
        cmd(Dir::S, Dir::None, true),
    };
    const auto ticks = expand(s);
    REQUIRE(ticks.size() == want.size());
    for (std::size_t i = 0; i < want.size(); ++i) {
        CAPTURE(i);
        CHECK(ticks[i].player == want[i]);
        CHECK_FALSE(ticks[i].npc.has_value());
        CHECK(ticks[i].line == static_cast<int>(i) + 1);
    }
    CHECK_FALSE(s.hasNpc());
}

TEST_CASE("script: comments, blank lines, CRLF, tabs, BOM and the version line") {
    const Script one = parseOk("\xEF\xBB\xBF# dodgeball script 1\r\n"
                               "\r\n"
                               "   # just a comment\n"
                               "\te\t x2  # trailing comment, with | and @ and x9 inside\r\n"
                               "w");
    const auto ticks = expand(one);
    REQUIRE(ticks.size() == 3);
    CHECK(ticks[0].player == cmd(Dir::E));
    CHECK(ticks[0].line == 4);
    CHECK(ticks[1].line == 4);
    CHECK(ticks[2].player == cmd(Dir::W));
    CHECK(ticks[2].line == 5);
    CHECK(parseOk("# not a version line, just a comment\ne").tickCount() == 1);
    CHECK(parseOk("e # dodgeball script 2 (a trailing comment, not a version line)").tickCount() ==
          1);
    CHECK(parseOk("\n# dodgeball script 2 (only line 1 is a version line)\ne").tickCount() == 1);
    CHECK(parseOk("").tickCount() == 0);
    CHECK(parseOk("# only comments\n\n").runs().empty());
}

TEST_CASE("script: repeats and wait are runs, not expanded ticks") {
    const Script s = parseOk("e x3\nwait 2\n. tn x1\nw x10000000\n");
    REQUIRE(s.runs().size() == 4);
    CHECK(s.runs()[0].count == 3);
    CHECK(s.runs()[1].count == 2);
    CHECK(s.runs()[1].player == ScriptCommand{});
    CHECK(s.runs()[2].count == 1);
    CHECK(s.runs()[3].count == 10'000'000);
    CHECK(s.runs()[3].line == 4);
    CHECK(s.tickCount() == 3 + 2 + 1 + 10'000'000);

    // The first six ticks, one by one.
    std::vector<ScriptTick> first;
    for (auto it = s.ticks().begin(); first.size() < 7; ++it) {
        first.push_back(*it);
    }
    CHECK(first[0] == ScriptTick{cmd(Dir::E), std::nullopt, 1});
    CHECK(first[2] == ScriptTick{cmd(Dir::E), std::nullopt, 1});
    CHECK(first[3] == ScriptTick{cmd(Dir::None), std::nullopt, 2});
    CHECK(first[4] == ScriptTick{cmd(Dir::None), std::nullopt, 2});
    CHECK(first[5] == ScriptTick{cmd(Dir::None, Dir::N), std::nullopt, 3});
    CHECK(first[6] == ScriptTick{cmd(Dir::W), std::nullopt, 4});
}

TEST_CASE("script: the NPC column, and wait standing both sides") {
    const Script s = parseOk("n | s tw\ne|. x2\nwait 2\nt | t\n");
    CHECK(s.hasNpc());
    const auto ticks = expand(s);
    REQUIRE(ticks.size() == 6);
    CHECK(ticks[0] == ScriptTick{cmd(Dir::N), cmd(Dir::S, Dir::W), 1});
    CHECK(ticks[1] == ScriptTick{cmd(Dir::E), cmd(Dir::None), 2});
    CHECK(ticks[2] == ScriptTick{cmd(Dir::E), cmd(Dir::None), 2});
    CHECK(ticks[3] == ScriptTick{cmd(Dir::None), cmd(Dir::None), 3});
    CHECK(ticks[5] ==
          ScriptTick{cmd(Dir::None, Dir::None, true), cmd(Dir::None, Dir::None, true), 4});
    // A script of only waits has no NPC column.
    CHECK_FALSE(parseOk("wait 3\n").hasNpc());
}

TEST_CASE("script: directives parse and fill only what they set in a GameConfig") {
    const Script s = parseOk("# dodgeball script 1\n"
                             "@seed 18446744073709551615\n"
                             "@arena 30X12\n"
                             "@obstacles 0\n"
                             "@ticks 500\n"
                             "@cooldown 3\n"
                             "@ball-speed 4\n"
                             "@max-balls 2\n"
                             "@score-limit 0\n"
                             "@time-limit 900\n"
                             "@TPS 12.5\n"
                             "e\n");
    const auto& d = s.directives();
    for (const char* name : {"seed",
                             "arena",
                             "obstacles",
                             "cooldown",
                             "ball-speed",
                             "max-balls",
                             "score-limit",
                             "time-limit"}) {
        CAPTURE(name);
        CHECK(d.has(name));
    }
    CHECK(d.game.seed == 18446744073709551615ULL);
    CHECK(d.game.width == 30);
    CHECK(d.game.height == 12);
    CHECK(d.game.obstacles == 0);
    CHECK(d.ticks == 500);
    CHECK(d.game.throwCooldown == 3);
    CHECK(d.game.ballSpeed == 4);
    CHECK(d.game.maxBallsPerSide == 2);
    CHECK(d.game.scoreLimit == 0);
    CHECK(d.game.timeLimit == 900);
    CHECK(d.tps == 12.5);

    dodge::core::GameConfig c;
    dodge::control::applyDirectives(d, c);
    CHECK(c.seed == 18446744073709551615ULL);
    CHECK(c.width == 30);
    CHECK(c.height == 12);
    CHECK(c.obstacles == 0);
    CHECK(c.throwCooldown == 3);
    CHECK(c.ballSpeed == 4);
    CHECK(c.maxBallsPerSide == 2);
    CHECK(c.scoreLimit == 0);
    CHECK(c.timeLimit == 900);

    // Unset directives leave the config alone.
    const Script partial = parseOk("@seed 9\n@cooldown 1\n");
    dodge::core::GameConfig expected;
    expected.width = 40;
    dodge::core::GameConfig got = expected;
    dodge::control::applyDirectives(partial.directives(), got);
    expected.seed = 9;
    expected.throwCooldown = 1;
    CHECK(got == expected);

    // directivesFromConfig pins a config down completely.
    dodge::core::GameConfig custom;
    custom.width = 9;
    custom.height = 4;
    custom.seed = 77;
    custom.obstacles = 1;
    custom.throwCooldown = 2;
    custom.ballSpeed = 3;
    custom.maxBallsPerSide = 5;
    custom.scoreLimit = 4;
    custom.timeLimit = 60;
    dodge::core::GameConfig rebuilt;
    dodge::control::applyDirectives(dodge::control::directivesFromConfig(custom), rebuilt);
    CHECK(rebuilt == custom);
}

TEST_CASE("script: every error names its line and what was expected") {
    struct Case {
        std::string text;
        int line;
        std::string message; // the full message after "test.txt:LINE: "
    };
    const std::string limits = "a script gives the NPC's command on every command line or on none";
    const std::vector<Case> cases{
        {"e\n\n# c\nn\nq\n",
         5,
         "expected a move (n, e, s, w, .) or a throw (t, tn, te, ts, tw), got 'q'"},
        {"e | q\n",
         1,
         "expected a move (n, e, s, w, .) or a throw (t, tn, te, ts, tw) for the NPC, got 'q'"},
        {"e\nnorth\n",
         2,
         "expected a move (n, e, s, w, .) or a throw (t, tn, te, ts, tw), got 'north'"},
        {"e\ntq\n", 2, "expected a move (n, e, s, w, .) or a throw (t, tn, te, ts, tw), got 'tq'"},
        {"e n\n", 1, "expected at most one move, got a second one 'n'"},
        {"tn t\n", 1, "expected at most one throw, got a second one 't'"},
        {"@seed 1\n@colour red\n",
         2,
         "unknown directive '@colour' (known: @seed, @arena, @obstacles, @cooldown, "
         "@ball-speed, @max-balls, @score-limit, @time-limit, @ticks, @tps)"},
        {"@ seed\n",
         1,
         "expected a directive name after '@' (@seed, @arena, @obstacles, @cooldown, "
         "@ball-speed, @max-balls, @score-limit, @time-limit, @ticks, @tps)"},
        {"@seed 1\ne\n# c\n@arena 10x10\n",
         4,
         "directive @arena after the first command (line 2); directives go before the commands"},
        {"wait 2\n@seed 4\n",
         2,
         "directive @seed after the first command (line 1); directives go before the commands"},
        {"@seed 1\n\n@seed 2\n", 3, "directive @seed given twice (first on line 1)"},
        {"@seed\n", 1, "@seed expects an integer 0..18446744073709551615"},
        {"@seed -1\n", 1, "@seed expects an integer 0..18446744073709551615, got '-1'"},
        {"@seed 18446744073709551616\n",
         1,
         "@seed expects an integer 0..18446744073709551615, got '18446744073709551616'"},
        {"@seed 4 2\n", 1, "expected the end of the line after @seed 4, got '2'"},
        {"@arena 201x10\n", 1, "@arena expects WxH with W in 8..200 and H in 6..200, got '201x10'"},
        {"@arena 2x10\n", 1, "@arena expects WxH with W in 8..200 and H in 6..200, got '2x10'"},
        {"@arena 25\n", 1, "@arena expects WxH with W in 8..200 and H in 6..200, got '25'"},
        {"@arena 25x0\n", 1, "@arena expects WxH with W in 8..200 and H in 6..200, got '25x0'"},
        {"@obstacles 201\n", 1, "@obstacles expects an integer 0..200, got '201'"},
        {"@obstacles 300\n", 1, "@obstacles expects an integer 0..200, got '300'"},
        {"@ticks 1099511627777\n",
         1,
         "@ticks expects an integer 0..1099511627776, got '1099511627777'"},
        {"@ticks +5\n", 1, "@ticks expects an integer 0..1099511627776, got '+5'"},
        {"@cooldown +3\n", 1, "@cooldown expects an integer 1..1000 (ticks), got '+3'"},
        {"@cooldown 0\n", 1, "@cooldown expects an integer 1..1000 (ticks), got '0'"},
        {"@ball-speed 0\n", 1, "@ball-speed expects an integer 1..10 (cells per tick), got '0'"},
        {"@ball-speed 11\n", 1, "@ball-speed expects an integer 1..10 (cells per tick), got '11'"},
        {"@max-balls 0\n", 1, "@max-balls expects an integer 1..7, got '0'"},
        {"@max-balls 8\n", 1, "@max-balls expects an integer 1..7, got '8'"},
        {"@score-limit 1e3\n",
         1,
         "@score-limit expects an integer 0..1000000 (0 = none), got '1e3'"},
        {"@time-limit 1000000001\n",
         1,
         "@time-limit expects an integer 0..1000000000 (ticks, 0 = none), got '1000000001'"},
        {"@tps 0\n",
         1,
         "@tps expects a decimal number 1..1000 (digits and at most one '.'), got '0'"},
        {"@tps nan\n",
         1,
         "@tps expects a decimal number 1..1000 (digits and at most one '.'), got 'nan'"},
        {"@tps 1001\n",
         1,
         "@tps expects a decimal number 1..1000 (digits and at most one '.'), got '1001'"},
        {"@tps 1e3\n",
         1,
         "@tps expects a decimal number 1..1000 (digits and at most one '.'), got '1e3'"},
        {"@tps -5\n",
         1,
         "@tps expects a decimal number 1..1000 (digits and at most one '.'), got '-5'"},
        {"@tps 1.2.3\n",
         1,
         "@tps expects a decimal number 1..1000 (digits and at most one '.'), got '1.2.3'"},
        {"e\ne x0\n", 2, "expected a repeat count xN with N in 1..10000000, got 'x0'"},
        {"e x-3\n", 1, "expected a repeat count xN with N in 1..10000000, got 'x-3'"},
        {"e x10000001\n", 1, "expected a repeat count xN with N in 1..10000000, got 'x10000001'"},
        {"e x\n", 1, "expected a repeat count xN with N in 1..10000000, got 'x'"},
        {"x5\n",
         1,
         "expected a move (n, e, s, w, .) or a throw (t, tn, te, ts, tw) before the repeat 'x5'"},
        {"e x2 | s\n",
         1,
         "expected the end of the line after the repeat 'x2' (it repeats the whole line), got "
         "'|'"},
        {"e\nwait 0\n", 2, "expected a tick count 1..10000000 after 'wait', got '0'"},
        {"wait\n", 1, "expected a tick count 1..10000000 after 'wait'"},
        {"wait 3 | e\n",
         1,
         "expected the end of the line after 'wait 3' (wait stands both sides), got '|'"},
        {"| e\n", 1, "expected the player's command before '|'"},
        {"e |\n", 1, "expected the NPC's command after '|'"},
        {"e | x4\n", 1, "expected the NPC's command after '|', got 'x4'"},
        {"e | s | w\n", 1, "expected at most one '|' on a line (player | npc)"},
        {"e\nwait 5\nn | s\n",
         3,
         "unexpected NPC part ('|'): line 1 gives only the player's command; " + limits},
        {"wait 1\ne | s\n\nn\n",
         4,
         "expected '|' and the NPC's command: line 2 gives one; " + limits},
        {"# dodgeball script 2\ne\n",
         1,
         "script version 2 is not supported (this build reads version 1)"},
        {"# dodgeball script\n", 1, "expected a version number after '# dodgeball script'"},
        {"# dodgeball script one\n",
         1,
         "expected a version number after '# dodgeball script', got 'one'"},
        {"e\n" + std::string(4097, 'e') + "\n", 2, "line is 4097 bytes long; the limit is 4096"},
        {"e\nn\n" + std::string("e\0x", 3) + "\n",
         3,
         "unexpected control byte 0x00 at column 2 (a script is UTF-8 text)"},
        {"e\n# caf\xC3\xA9 ok\n# bad \xFF\n",
         3,
         "invalid UTF-8 byte 0xff at column 7 (a script is UTF-8 text)"},
        {"# overlong \xC0\xAF\n",
         1,
         "invalid UTF-8 byte 0xc0 at column 12 (a script is UTF-8 text)"},
        {"e\r\r\n", 1, "unexpected control byte 0x0d at column 2 (a script is UTF-8 text)"},
    };
    for (const Case& c : cases) {
        CAPTURE(c.text);
        const ParseResult r = parseScript(c.text, "test.txt");
        REQUIRE_FALSE(r.ok());
        CHECK(r.error().line == c.line);
        CHECK(r.error().message == "test.txt:" + std::to_string(c.line) + ": " + c.message);
    }
    // A line of exactly the limit is fine.
    CHECK(parseScript(std::string(4096, ' ') + "\ne", "x").ok());
}

TEST_CASE("script: the example files in tests/data/scripts") {
    const std::string dir = std::string(DODGE_TEST_DATA) + "/scripts/";
    SUBCASE("a player-only scenario") {
        const Script s = parseOk(readFile(dir + "dodge_and_throw.txt"));
        CHECK_FALSE(s.hasNpc());
        CHECK(s.tickCount() == 14);
        const auto& d = s.directives();
        CHECK(d.has("seed"));
        CHECK(d.game.seed == 42u);
        CHECK(d.has("arena"));
        CHECK(d.game.width == 25);
        CHECK(d.has("obstacles"));
        CHECK(d.game.obstacles == 0);
        CHECK(d.has("cooldown"));
        CHECK(d.game.throwCooldown == 4);
        CHECK_FALSE(d.has("ball-speed"));
        CHECK_FALSE(d.ticks.has_value());
    }
    SUBCASE("a two-column replay") {
        const Script s = parseOk(readFile(dir + "replay_both.txt"));
        CHECK(s.hasNpc());
        CHECK(s.tickCount() == 11);
        CHECK(s.directives().ticks == 20);
        CHECK(s.runs().back().npc == cmd(Dir::None, Dir::None, true));
    }
    SUBCASE("a malformed script names line 7") {
        const std::string name = "bad_word_line7.txt";
        const ParseResult r = parseScript(readFile(dir + name), name);
        REQUIRE_FALSE(r.ok());
        CHECK(r.error().line == 7);
        CHECK(r.error().message == "bad_word_line7.txt:7: expected a move (n, e, s, w, .) or a "
                                   "throw (t, tn, te, ts, tw), got 'q'");
    }
}

TEST_CASE("script: 't' throws where the character faces after this tick's move") {
    // Face north first, so a stale facing (north) and the starting facing (east) both differ
    // from the answer where it matters.
    const Script s = parseOk("n\ne\nt\nwait 8\nn t\n");
    ScriptController ctl(s);
    dodge::control::IdleController idle;
    dodge::core::World w = dodge::core::makeWorld(openConfig());
    w.chars[kPlayer].facing = Dir::N;
    std::vector<Dir> thrown;
    for (int i = 0; i < 12; ++i) {
        const Command c = ctl.decide(w, kPlayer);
        const auto ev = dodge::core::step(w, {c, idle.decide(w, kNpc)});
        if (ev.threw[kPlayer]) {
            REQUIRE(!w.balls.empty());
            thrown.push_back(w.balls.back().dir);
        }
    }
    // Tick 3: standing after "e" faces east; tick 12: moving north throws north.
    REQUIRE(thrown.size() == 2);
    CHECK(thrown[0] == Dir::E);
    CHECK(thrown[1] == Dir::N);
    CHECK(ctl.finished());
    CHECK(ctl.ticksDone() == 12);
}

TEST_CASE("script: ScriptController drives the NPC column and stands after the end") {
    const Script s = parseOk(". | n\n. | t\n. tw | . x2\n");
    auto shared = std::make_shared<const Script>(s);
    ScriptController player(shared);
    ScriptController npc(shared);
    CHECK(npc.drivesNpc());
    dodge::core::World w = dodge::core::makeWorld(openConfig());
    std::vector<Command> npcCmds;
    std::vector<Command> playerCmds;
    for (int i = 0; i < 6; ++i) {
        const Command p = player.decide(w, kPlayer);
        const Command n = npc.decide(w, kNpc);
        CHECK(player.line() == npc.line());
        playerCmds.push_back(p);
        npcCmds.push_back(n);
        dodge::core::step(w, {p, n});
    }
    CHECK(npcCmds[0] == Command{Dir::N, Dir::None});
    CHECK(npcCmds[1] == Command{Dir::None, Dir::N}); // resolved against the NPC's facing
    CHECK(playerCmds[2] == Command{Dir::None, Dir::W});
    CHECK(playerCmds[3] == Command{Dir::None, Dir::W});
    CHECK(playerCmds[4] == Command{});
    CHECK(npcCmds[5] == Command{});
    CHECK(player.finished());
    CHECK(player.line() == 0);

    // Without an NPC column the NPC side stands, and drivesNpc() says so.
    ScriptController noNpc(parseOk("e x3\n"));
    CHECK_FALSE(noNpc.drivesNpc());
    CHECK(noNpc.decide(w, kNpc) == Command{});
    CHECK_FALSE(noNpc.finished());
}

TEST_CASE("script: ScriptWriter writes compact lines") {
    std::ostringstream out;
    {
        ScriptWriter wr(out);
        dodge::control::ScriptDirectives d;
        dodge::core::GameConfig c;
        c.seed = 42;
        c.width = 25;
        c.height = 15;
        c.obstacles = 6;
        for (const char* name : {"seed", "arena", "obstacles"}) {
            d.set(*dodge::core::findGameSetting(name), c);
        }
        d.tps = 12.5;
        wr.header(d, "recorded by a test\nsecond line\x01");
        for (int i = 0; i < 3; ++i) {
            wr.add({Dir::E, Dir::None}, {});
        }
        wr.add({Dir::None, Dir::N}, {Dir::S, Dir::W});
        wr.add({}, {});
        wr.add({}, {});
        CHECK(wr.ticks() == 6);
    } // the destructor flushes the last run
    CHECK(out.str() == "# dodgeball script 1\n"
                       "# recorded by a test\n"
                       "# second line?\n"
                       "@seed 42\n"
                       "@arena 25x15\n"
                       "@obstacles 6\n"
                       "@tps 12.5\n"
                       "e | . x3\n"
                       ". tn | s tw\n"
                       ". | . x2\n");
    CHECK(parseOk(out.str()).directives().tps == 12.5);
}

TEST_CASE("script: a run longer than the repeat limit is split over lines") {
    std::ostringstream out;
    ScriptWriter wr(out);
    const std::int64_t n = dodge::control::kMaxRepeat + 3;
    for (std::int64_t i = 0; i < n; ++i) {
        wr.add({Dir::W, Dir::None}, {Dir::E, Dir::None});
    }
    wr.finish();
    CHECK(out.str() == "# dodgeball script 1\nw | e x10000000\nw | e x3\n");
    CHECK(parseOk(out.str()).tickCount() == n);
}

TEST_CASE("script: writer -> parser round trip of a random command sequence") {
    const std::uint64_t seed = 20240611;
    CAPTURE(seed);
    dodge::core::Rng rng(seed);
    auto randomCommand = [&rng] {
        return Command{dodge::core::dirFromIndex(rng.below(5)),
                       rng.chance(0.3) ? dodge::core::dirFromIndex(rng.below(4)) : Dir::None};
    };
    std::vector<std::array<Command, 2>> ticks;
    while (ticks.size() < 5000) {
        const std::array<Command, 2> t{randomCommand(), randomCommand()};
        const int repeat = rng.chance(0.2) ? 1 + rng.below(50) : 1;
        for (int i = 0; i < repeat; ++i) {
            ticks.push_back(t);
        }
    }
    std::ostringstream out;
    ScriptWriter wr(out);
    for (const auto& t : ticks) {
        wr.add(t[0], t[1]);
    }
    wr.finish();

    const Script s = parseOk(out.str());
    REQUIRE(s.hasNpc());
    REQUIRE(s.tickCount() == static_cast<std::int64_t>(ticks.size()));
    CHECK(s.runs().size() < ticks.size()); // runs were compressed
    std::size_t i = 0;
    for (const ScriptTick& t : s.ticks()) {
        REQUIRE(t.npc.has_value());
        CHECK_FALSE(t.player.throwFacing);
        if (t.player.resolve(Dir::N) != ticks[i][0] || t.npc->resolve(Dir::N) != ticks[i][1]) {
            FAIL("tick " << i << " differs (line " << t.line << ")");
        }
        ++i;
    }
    CHECK(i == ticks.size());
}

TEST_CASE("script: record 300 ticks, parse, replay both sides: the same world") {
    dodge::core::GameConfig config;
    config.seed = 1234;
    config.width = 15;
    config.height = 9;
    config.obstacles = 3;
    config.throwCooldown = 3;
    config.ballSpeed = 3;
    config.maxBallsPerSide = 2;
    config.scoreLimit = 3;
    config.timeLimit = 70; // several matches in 300 ticks
    dodge::control::RandomController playerBot(dodge::core::deriveSeed(config.seed, 1));
    dodge::control::RandomController npcBot(dodge::core::deriveSeed(config.seed, 2));

    std::ostringstream recording;
    ScriptWriter writer(recording);
    writer.header(dodge::control::directivesFromConfig(config));
    dodge::core::World live = dodge::core::makeWorld(config);
    std::vector<dodge::core::World> liveStates;
    int matches = 1;
    int throws = 0;
    for (int t = 0; t < 300; ++t) {
        if (live.matchOver) {
            dodge::core::startNextMatch(live);
            ++matches;
        }
        // Every few ticks the "player" stands still for a while, so runs get compressed.
        Command p = (t / 10) % 3 == 2 ? Command{} : playerBot.decide(live, kPlayer);
        const Command n = npcBot.decide(live, kNpc);
        writer.add(p, n);
        throws += dodge::core::step(live, {p, n}).threw[kPlayer] ? 1 : 0;
        liveStates.push_back(live);
    }
    writer.finish();
    CHECK(matches >= 3);
    CHECK(throws > 0);

    // Replay from the text alone: a default config plus the script's directives.
    const Script script = parseOk(recording.str());
    CHECK(script.tickCount() == 300);
    dodge::core::GameConfig replayConfig;
    dodge::control::applyDirectives(script.directives(), replayConfig);
    REQUIRE(replayConfig == config);
    auto shared = std::make_shared<const Script>(script);
    ScriptController player(shared);
    ScriptController npc(shared);
    dodge::core::World replay = dodge::core::makeWorld(replayConfig);
    for (int t = 0; t < 300; ++t) {
        if (replay.matchOver) {
            dodge::core::startNextMatch(replay);
        }
        const Command p = player.decide(replay, kPlayer);
        const Command n = npc.decide(replay, kNpc);
        dodge::core::step(replay, {p, n});
        if (!(replay == liveStates[static_cast<std::size_t>(t)])) {
            FAIL("replay diverged at tick " << t + 1 << " (script line " << player.line() << ")");
        }
    }
    CHECK(player.finished());
    CHECK(replay == live);
}

TEST_CASE("script: a long script parses in one pass") {
    std::string text;
    text.reserve(3'000'000);
    text += "# dodgeball script 1\n@seed 3\n";
    for (int i = 0; i < 250'000; ++i) {
        text += i % 2 == 0 ? "e | w x5\n" : ". tn | t # c\n";
    }
    const Script s = parseOk(text);
    CHECK(s.runs().size() == 250'000);
    CHECK(s.tickCount() == 125'000 * 6);
    CHECK(s.runs().back().line == 250'002);
}
