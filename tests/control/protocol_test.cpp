// The external player protocol (docs/PROTOCOL.md): a fake bot driven through every message type
// and every error, in process and through the binary; the example bots; no zombie, no orphan.
#include "dodge/agent/simulation.hpp"
#include "dodge/control/bot_process.hpp"
#include "dodge/control/demonstrators.hpp"
#include "dodge/control/external_controller.hpp"
#include "dodge/control/simple_controllers.hpp"
#include "support/temp_dir.hpp"

#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <doctest/doctest.h>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <pthread.h>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

using namespace dodge;
using nlohmann::json;

namespace {

namespace fs = std::filesystem;
const std::string kBinary = DODGE_BINARY;
const std::string kSource = DODGE_SOURCE_DIR;
const std::string kFakeBot = kSource + "/tests/protocol/fake_bot.py";

/** Every test's files in a fresh directory of its own. */
struct TempDir : dodge::test::TempDir {
    TempDir() : dodge::test::TempDir("protocol_test") {}
};

std::string readFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::vector<json> transcript(const std::string& path) {
    std::vector<json> lines;
    std::istringstream in(readFile(path));
    for (std::string line; std::getline(in, line);) {
        lines.push_back(json::parse(line));
    }
    return lines;
}

control::BotConfig fakeBot(const TempDir& dir, const std::string& mode, int tick = 5) {
    control::BotConfig c;
    c.command = "python3 " + kFakeBot + " " + mode + " " + dir.file("transcript") + " " +
                std::to_string(tick);
    c.name = "fake-" + mode;
    c.timeout = 2.0;
    c.logPath = dir.file("bot.log");
    return c;
}

core::GameConfig smallGame() {
    core::GameConfig g;
    g.width = 12;
    g.height = 8;
    g.obstacles = 3;
    g.seed = 7;
    g.scoreLimit = 2;
    g.timeLimit = 30;
    return g;
}

/** True when `pid` is gone (or a zombie of someone else's: an orphan init has not reaped yet). */
bool gone(pid_t pid) {
    for (int i = 0; i < 200; ++i) {
        if (::kill(pid, 0) != 0 && errno == ESRCH) {
            return true;
        }
        std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
        std::string s((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
        const auto close = s.rfind(')');
        if (close != std::string::npos && close + 2 < s.size() && s[close + 2] == 'Z') {
            return true;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
}

/** Plays `ticks` ticks with the bot on the player's side; returns the BotError text or "". */
std::string playBot(control::ExternalController& bot, std::int64_t ticks) {
    core::World w = core::makeWorld(smallGame());
    control::IdleController idle;
    try {
        agent::play(w, bot, idle, nullptr, ticks);
    } catch (const control::BotError& e) {
        return e.what();
    }
    return "";
}

struct Run {
    int code = -1;
    std::string out;
    std::string err;
};

Run runBinary(const TempDir& dir, const std::string& args) {
    Run r;
    const std::string cmd = "'" + kBinary + "' " + args + " > '" + dir.file("out") + "' 2> '" +
                            dir.file("err") + "' < /dev/null";
    const int status = std::system(cmd.c_str());
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = readFile(dir.file("out"));
    r.err = readFile(dir.file("err"));
    return r;
}

} // namespace

TEST_CASE("protocol: cmd: specs parse, with and without a name") {
    CHECK_FALSE(control::isBotSpec("kiter"));
    CHECK(control::isBotSpec("cmd:python3 bot.py"));
    const auto plain = control::parseBotSpec("cmd:python3 bot.py");
    REQUIRE(plain);
    CHECK(plain->command == "python3 bot.py");
    CHECK(plain->name == "cmd:python3 bot.py");
    const auto named = control::parseBotSpec("cmd:py=python3 bot.py --x=1");
    REQUIRE(named);
    CHECK(named->name == "py");
    CHECK(named->command == "python3 bot.py --x=1");
    CHECK_FALSE(control::parseBotSpec("cmd:"));
    CHECK_FALSE(control::parseBotSpec("cmd:  "));
    CHECK_FALSE(control::parseBotSpec("kiter"));
}

TEST_CASE("protocol: hello, reset at each match start, tick messages, answers obeyed") {
    TempDir dir;
    control::ExternalController bot(fakeBot(dir, "walk"), 1234);
    core::World w = core::makeWorld(smallGame());
    control::IdleController idle;
    const core::Vec2 start = w.chars[0].pos;
    agent::play(w, bot, idle, nullptr, 70); // 30-tick matches: three match starts
    CHECK(bot.botName() == "fake-walk");
    const std::vector<json> msgs = transcript(dir.file("transcript"));
    REQUIRE(msgs.size() > 3);

    const json& hello = msgs[0];
    CHECK(hello["protocol"] == control::kProtocolVersion);
    CHECK(hello["type"] == "hello");
    CHECK(hello["seed"] == 1234);
    CHECK(hello["side"] == "player");
    CHECK(hello["arena"]["width"] == 12);
    CHECK(hello["arena"]["height"] == 8);
    std::size_t obstacleCells = 0;
    for (int y = 0; y < 8; ++y) {
        for (int x = 0; x < 12; ++x) {
            obstacleCells += w.arena.obstacle({x, y}) ? 1 : 0;
        }
    }
    CHECK(hello["arena"]["obstacles"].size() == obstacleCells);
    CHECK(obstacleCells > 0);
    for (const auto& p : hello["arena"]["obstacles"]) {
        CHECK(w.arena.obstacle({p[0].get<int>(), p[1].get<int>()}));
    }
    CHECK(hello["rules"]["cooldown"] == w.config.throwCooldown);
    CHECK(hello["rules"]["time_limit"] == 30);

    int resets = 0;
    int ticks = 0;
    std::int64_t lastTick = -1;
    bool sawEvents = false;
    bool sawOwnBall = false;
    for (std::size_t i = 1; i < msgs.size(); ++i) {
        const json& m = msgs[i];
        if (m["type"] == "reset") {
            ++resets;
            CHECK(m["match"] == resets);
            REQUIRE(i + 1 < msgs.size());
            CHECK(msgs[i + 1]["match_tick"] == 0); // a reset comes right before a match's tick 0
            continue;
        }
        REQUIRE(m["type"] == "tick");
        ++ticks;
        CHECK(m["tick"].get<std::int64_t>() == lastTick + 1);
        lastTick = m["tick"].get<std::int64_t>();
        for (const char* k : {"self", "opponent"}) {
            CHECK(m[k]["pos"].size() == 2);
            CHECK(m[k]["facing"].is_string());
            CHECK(m[k]["cooldown"].is_number_integer());
            CHECK(m[k]["score"].is_number_integer());
            CHECK(m[k]["hit"].is_boolean());
        }
        for (const auto& b : m["balls"]) {
            CHECK(b["pos"].size() == 2);
            CHECK((b["owner"] == "self" || b["owner"] == "opponent"));
            sawOwnBall = sawOwnBall || b["owner"] == "self";
        }
        if (m["match_tick"] == 0) {
            CHECK(m["events"].empty()); // no events across a match start
        } else {
            REQUIRE(m["events"].contains("threw"));
            sawEvents = sawEvents || m["events"]["threw"]["self"] == true;
            CHECK(m["events"]["ended"].is_array());
        }
    }
    CHECK(resets == 3);
    CHECK(ticks == 70);
    CHECK(sawOwnBall);
    CHECK(sawEvents);
    // It walks north every tick: by the end of a match it stands on the top row or an obstacle's
    // south side, never south of where it started.
    CHECK(w.chars[0].pos.y <= start.y);
    CHECK(w.chars[0].facing == core::Dir::N);
}

TEST_CASE("protocol: every bad answer is a BotError naming the bot, side, tick and the fault") {
    struct Case {
        const char* mode;
        const char* expect;
    };
    const Case cases[] = {
        {"malformed", "malformed JSON"},
        {"unknown", "unknown field 'jump'"},
        {"badmove", "'move' is \"up\", not a move"},
        {"nomove", "has no 'move'"},
        {"notobject", "not a JSON object"},
        {"timeout", "no answer to the tick message within 0.5 s"},
        {"crash", "exited with status 3 before answering"},
        {"segv", "killed by signal 11"},
        {"longline", "longer than 65536 bytes"},
        {"exit", "exited with status 0 before answering the tick message"},
        {"badprotocol", "speaks protocol 2"},
        {"badticks", "'ticks' in its hello answer is \"binary\""},
        {"nohello", "exited with status 0 before"},
    };
    for (const Case& c : cases) {
        CAPTURE(c.mode);
        TempDir dir;
        control::BotConfig cfg = fakeBot(dir, c.mode, 5);
        cfg.timeout = 0.5;
        control::ExternalController bot(cfg, 1);
        const auto t0 = std::chrono::steady_clock::now();
        const std::string error = playBot(bot, 20);
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        CAPTURE(error);
        CHECK(error.find(c.expect) != std::string::npos);
        CHECK(error.find(std::string("bot 'fake-") + c.mode + "' (player side)") !=
              std::string::npos);
        const std::string mode = c.mode;
        const bool atHello = mode == "badprotocol" || mode == "nohello" || mode == "badticks";
        CHECK(error.find(atHello ? "tick 0:" : "tick 5:") != std::string::npos);
        CHECK(error.find(dir.file("bot.log")) != std::string::npos);
        CHECK(seconds < 10.0);
        CHECK(gone(bot.pid())); // ended at the error, and reaped: no zombie of ours
        CHECK(readFile(dir.file("bot.log")).find("fake bot: mode " + std::string(c.mode)) !=
              std::string::npos); // its stderr went to the log
    }
}

TEST_CASE("protocol: compact ticks, asked for in the hello answer, carry what object ticks do") {
    // The same game twice (the same moves), one bot with object ticks, one with compact ticks:
    // every compact tick is the object tick's values in the documented order.
    auto fromName = [](const json& s) {
        const std::string names[] = {"n", "e", "s", "w", "none"};
        for (int i = 0; i < 5; ++i) {
            if (s == names[i]) {
                return i;
            }
        }
        return -1;
    };
    auto compactOf = [&](const json& m) {
        json a = json::array({m["tick"], m["match"], m["match_tick"]});
        for (const char* k : {"self", "opponent"}) {
            const json& c = m[k];
            for (const json& v : {c["pos"][0],
                                  c["pos"][1],
                                  json(fromName(c["facing"])),
                                  c["cooldown"],
                                  c["score"],
                                  json(c["hit"].get<bool>() ? 1 : 0)}) {
                a.push_back(v);
            }
        }
        json balls = json::array();
        for (const json& b : m["balls"]) {
            for (const json& v : {b["id"],
                                  b["pos"][0],
                                  b["pos"][1],
                                  json(fromName(b["dir"])),
                                  json(b["owner"] == "self" ? 1 : 0)}) {
                balls.push_back(v);
            }
        }
        a.push_back(balls);
        json events = json::array();
        if (!m["events"].empty()) {
            const json& e = m["events"];
            for (const json& v : {e["hit"]["self"],
                                  e["hit"]["opponent"],
                                  e["threw"]["self"],
                                  e["threw"]["opponent"]}) {
                events.push_back(v.get<bool>() ? 1 : 0);
            }
            for (const json& id : e["ended"]) {
                events.push_back(id);
            }
        }
        a.push_back(events);
        return a;
    };
    std::vector<std::vector<json>> runs;
    for (const char* mode : {"walk", "compact"}) {
        TempDir d;
        control::ExternalController bot(fakeBot(d, mode), 1234);
        core::World w = core::makeWorld(smallGame());
        auto npc = control::makeDemonstrator("sidestepper", 5); // throws: balls of both owners
        agent::play(w, bot, *npc, nullptr, 70);
        CHECK(bot.compactTicks() == (std::string(mode) == "compact"));
        std::vector<json> ticks;
        for (const json& m : transcript(d.file("transcript"))) {
            if (m.is_array() || m["type"] == "tick") {
                ticks.push_back(m);
            }
        }
        runs.push_back(ticks);
    }
    REQUIRE(runs[0].size() == 70);
    REQUIRE(runs[1].size() == 70);
    bool sawBall = false;
    bool sawEnded = false;
    for (std::size_t i = 0; i < 70; ++i) {
        CAPTURE(i);
        REQUIRE(runs[1][i].is_array());
        CHECK(runs[1][i] == compactOf(runs[0][i]));
        sawBall = sawBall || !runs[1][i][15].empty();
        sawEnded = sawEnded || runs[1][i][16].size() > 4;
    }
    CHECK(sawBall);
    CHECK(sawEnded);
}

TEST_CASE("protocol: the whole process group ends with the controller") {
    TempDir dir;
    pid_t pid = -1;
    {
        control::ExternalController bot(fakeBot(dir, "grandchild", 1000), 1);
        CHECK(playBot(bot, 10).empty());
        pid = bot.pid();
    }
    const pid_t child = std::stoi(readFile(dir.file("transcript") + ".child"));
    CHECK(gone(pid));
    CHECK(gone(child)); // the bot's own child (its process group) was killed too
}

TEST_CASE("protocol: a command that cannot run says so at the hello") {
    TempDir dir;
    control::BotConfig cfg;
    cfg.command = "/nonexistent/bot";
    cfg.name = "missing";
    cfg.logPath = dir.file("bot.log");
    control::ExternalController bot(cfg, 1);
    const std::string error = playBot(bot, 5);
    CAPTURE(error);
    CHECK(error.find("exited with status 127 (command not found?)") != std::string::npos);
    CHECK(error.find("tick 0") != std::string::npos);
}

TEST_CASE("protocol: an unwritable bot log is refused before anything runs") {
    control::BotConfig cfg;
    // Move-assigned strings: GCC 12 -O3 warns falsely (-Wrestrict) on assigning these literals.
    cfg.command = std::string{"true"};
    cfg.name = std::string{"x"};
    cfg.logPath = std::string{"/nonexistent/dir/bot.log"};
    CHECK_THROWS_WITH_AS(control::ExternalController(cfg, 1),
                         doctest::Contains("cannot open the bot log"),
                         control::BotError);
}

TEST_CASE("protocol: the example bots play, and the same seed gives the same game") {
    TempDir dir;
    for (const std::string& cmd :
         {std::string(DODGE_EXAMPLE_BOT), "python3 " + kSource + "/examples/bot.py"}) {
        CAPTURE(cmd);
        std::vector<core::World> ends;
        for (int run = 0; run < 2; ++run) {
            control::BotConfig cfg;
            cfg.command = cmd;
            cfg.name = "example";
            cfg.logPath = dir.file("bot.log");
            control::ExternalController bot(cfg, 99);
            core::GameConfig g;
            g.seed = 7;
            core::World w = core::makeWorld(g);
            auto npc = control::makeDemonstrator("sidestepper", 5);
            const agent::PlayStats s = agent::play(w, bot, *npc, nullptr, 600);
            CHECK(s.thrown[0] > 10); // it gets in line and throws
            CHECK(s.thrown[1] > 10); // and the game goes on around it
            ends.push_back(w);
        }
        CHECK(ends[0] == ends[1]);
    }
}

TEST_CASE("protocol: headless runs with a bad bot stop, name the tick, and still save") {
    TempDir dir;
    const std::string save = dir.file("game.dbsave");
    const Run r =
        runBinary(dir,
                  "--headless --ticks 200 --save '" + save + "' --bot-log '" + dir.file("bot.log") +
                      "' --player \"cmd:python3 " + kFakeBot + " crash " + dir.file("t") + " 40\"");
    CAPTURE(r.err);
    CHECK(r.code == 2);
    CHECK(r.err.find("dodgeball: bot 'cmd:python3") != std::string::npos);
    CHECK(r.err.find("tick 40: it exited with status 3") != std::string::npos);
    CHECK(r.err.find("saved in " + save) != std::string::npos);
    CHECK(fs::exists(save));
    CHECK(r.out.empty());

    const Run info = runBinary(dir, "save info '" + save + "'");
    CAPTURE(info.out);
    CHECK(info.code == 0);
}

TEST_CASE("protocol: a headless run with a hung bot times out, saves, and leaves no process") {
    // The bot starts a child of its own, then stops answering at tick 12: the run stops there,
    // names the timeout, writes the save, and neither the bot nor its child outlives the game.
    TempDir dir;
    const std::string save = dir.file("game.dbsave");
    const Run r =
        runBinary(dir,
                  "--headless --ticks 200 --bot-timeout 0.5 --save '" + save + "' --bot-log '" +
                      dir.file("bot.log") + "' --player \"cmd:python3 " + kFakeBot +
                      " grandchild " + dir.file("t") + " 12\"");
    CAPTURE(r.err);
    CHECK(r.code == 2);
    CHECK(r.err.find("tick 12: no answer to the tick message within 0.5 s") != std::string::npos);
    CHECK(r.err.find("saved in " + save) != std::string::npos);
    CHECK(fs::exists(save));
    const pid_t child = std::stoi(readFile(dir.file("t") + ".child"));
    CHECK(gone(child));
}

TEST_CASE("protocol: headless --player and --npc bots, and an experiment with the Python bot") {
    TempDir dir;
    const std::string py = "python3 " + kSource + "/examples/bot.py";
    const Run r = runBinary(dir,
                            "--headless --ticks 300 --bot-log '" + dir.file("bot.log") +
                                "' --player 'cmd:" + py +
                                "' --npc 'cmd:cpp=" + std::string(DODGE_EXAMPLE_BOT) + "'");
    CAPTURE(r.err);
    REQUIRE(r.code == 0);
    const json j = json::parse(r.out);
    CHECK(j["ticks"] == 300);
    CHECK(j["npc"]["driver"] == "cpp");
    CHECK(j["thrown"]["player"].get<int>() > 0);
    CHECK(j["thrown"]["npc"].get<int>() > 0);
    CHECK(j["npc"]["observations"].get<int>() > 0); // the learner watched both bots

    const Run e = runBinary(dir,
                            "experiment --demonstrator 'cmd:pybot=" + py +
                                "' --state paper --conditions fsm,mdp --seeds 1 --train-ticks "
                                "400 --eval-ticks 200 -j 1 -q -o '" +
                                dir.file("exp") + "' --bot-log '" + dir.file("bot.log") + "'");
    CAPTURE(e.err);
    REQUIRE(e.code == 0);
    const std::string results = readFile(dir.file("exp") + "/results.csv");
    CHECK(results.find("pybot") != std::string::npos);
    std::size_t rows = 0;
    for (char ch : results) {
        rows += ch == '\n' ? 1 : 0;
    }
    CHECK(rows == 3); // header + fsm + mdp

    const Run bad = runBinary(dir,
                              "experiment --demonstrator 'cmd:bad=python3 " + kFakeBot +
                                  " malformed " + dir.file("t") +
                                  " 10' --state paper --conditions fsm --seeds 1 "
                                  "--train-ticks 50 --eval-ticks 50 -q -o '" +
                                  dir.file("exp2") + "' --bot-log '" + dir.file("bot.log") + "'");
    CHECK(bad.code == 2);
    CHECK(bad.err.find("bot 'bad' (player side), tick 10: malformed JSON") != std::string::npos);
    CHECK_FALSE(fs::exists(dir.file("exp2"))); // no partial results
}

TEST_CASE("protocol: a bot gone before reading is Closed, not SIGPIPE, the mask is restored") {
    auto sigpipeBlocked = [] {
        sigset_t now;
        pthread_sigmask(SIG_SETMASK, nullptr, &now);
        return sigismember(&now, SIGPIPE) == 1;
    };
    auto sigpipePending = [] {
        sigset_t pending;
        sigpending(&pending);
        return sigismember(&pending, SIGPIPE) == 1;
    };
    REQUIRE_FALSE(sigpipeBlocked());
    TempDir dir;
    auto started = control::BotProcess::start("exec 0<&-; sleep 5", dir.file("bot.log"));
    REQUIRE(started.ok());
    auto p = std::move(started).value();
    std::this_thread::sleep_for(std::chrono::milliseconds(200)); // it has closed its stdin
    // Two writes: the first finds no reader (EPIPE), the second too; the game lives on.
    CHECK(p->writeLine("{\"type\":\"tick\"}", 1.0) == control::BotProcess::Status::Closed);
    CHECK(p->writeLine("{\"type\":\"tick\"}", 1.0) == control::BotProcess::Status::Closed);
    CHECK(sigpipeBlocked()); // blocked while the bot lives, no system call per line
    CHECK_FALSE(sigpipePending());
    p.reset();
    CHECK_FALSE(sigpipeBlocked()); // and unblocked when it is gone
    CHECK_FALSE(sigpipePending());
}

TEST_CASE(
    "protocol: the same answer line twice gives the same command, errors still name the tick") {
    // The controller remembers answers that parsed; an invalid line is never remembered.
    TempDir dir;
    control::BotConfig cfg;
    cfg.command =
        "while read -r line; do case \"$line\" in *hello*) echo '{\"protocol\":1}';; *reset*) ;; "
        "*'\"tick\":3,'*) echo '{\"move\":\"x\"}';; *) echo '{\"move\": \"s\"}';; "
        "esac; done";
    cfg.name = "repeat";
    cfg.logPath = dir.file("bot.log");
    control::ExternalController bot(cfg, 1);
    core::World w = core::makeWorld(smallGame());
    control::IdleController idle;
    const core::Vec2 start = w.chars[0].pos;
    std::string err;
    try {
        agent::play(w, bot, idle, nullptr, 10);
    } catch (const control::BotError& e) {
        err = e.what();
    }
    CAPTURE(err);
    CHECK(err.find("tick 3: 'move' is \"x\", not a move") != std::string::npos);
    CHECK(w.chars[0].facing == core::Dir::S); // ticks 0..2 obeyed the remembered "s"
    CHECK(w.chars[0].pos.y >= start.y);
}

TEST_CASE("protocol: the spin policy spins while spins hit, and pauses longer while they miss") {
    control::SpinPolicy p;
    for (int i = 0; i < 100; ++i) { // hits: it always spins
        REQUIRE(p.shouldSpin());
        p.record(true);
    }
    auto pauseAfterTwoMisses = [&p] {
        REQUIRE(p.shouldSpin());
        p.record(false);
        REQUIRE(p.shouldSpin()); // one miss is not enough
        p.record(false);
        int skipped = 0;
        while (!p.shouldSpin()) {
            ++skipped;
        }
        return skipped; // the read that spins again was taken: give its outcome next
    };
    CHECK(pauseAfterTwoMisses() == 16);
    p.record(false);
    p.record(false); // the probe that ends a pause fails again: the pause doubles
    int skipped = 0;
    while (!p.shouldSpin()) {
        ++skipped;
    }
    CHECK(skipped == 32);
    for (int i = 0; i < control::SpinPolicy::kProbe; ++i) { // a good probe resets the pause
        p.record(true);
        REQUIRE(p.shouldSpin());
    }
    p.record(true);
    CHECK(pauseAfterTwoMisses() == 16);
    for (int round = 0; round < 20; ++round) { // capped
        p.record(false);
        p.record(false);
        skipped = 0;
        while (!p.shouldSpin()) {
            ++skipped;
        }
        CHECK(skipped <= control::SpinPolicy::kMaxPause);
    }
    CHECK(skipped == control::SpinPolicy::kMaxPause);
}

TEST_CASE("protocol: lines arrive with and without the spin, a spin counts its reads") {
    TempDir dir;
    for (const int spin : {0, 200}) {
        CAPTURE(spin);
        auto started = control::BotProcess::start("while read -r line; do echo \"got $line\"; done",
                                                  dir.file("bot.log"));
        REQUIRE(started.ok());
        auto p = std::move(started).value();
        p->setSpin(spin);
        CHECK(p->spin() == spin);
        for (int i = 0; i < 20; ++i) {
            std::string message = std::string{"m"};
            message.append(std::to_string(i));
            REQUIRE(p->writeLine(message, 5.0) == control::BotProcess::Status::Ok);
            std::string line;
            REQUIRE(p->readLine(line, 5.0) == control::BotProcess::Status::Ok);
            CHECK(line == std::string{"got "}.append(message));
        }
        const long spun = p->spinHits() + p->spinMisses();
        if (spin == 0) {
            CHECK(spun == 0);
        } else {
            CHECK(spun > 0);
            CHECK(spun <= 20); // at most one spin per line
        }
    }
}
