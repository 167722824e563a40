/** @file The real binary and the subcommands: `save info`, `mdp export` (which `mdp solve` turns
 *  back into the game's exact policy), and bad saves: exit 2, the message, the file untouched. */
#include "dodge/app/mdp_solve.hpp"
#include "dodge/app/save_session.hpp"
#include "dodge/persist/save_codec.hpp"
#include "persist/persist_support.hpp"

#include <algorithm>
#include <cstdlib>
#include <doctest/doctest.h>
#include <sstream>
#include <sys/wait.h>

using namespace dodge;

namespace {

struct Run {
    int code = -1;
    std::string out;
    std::string err;
};

/** Run the built dodgeball with `args` (already quoted), capturing stdout and stderr. */
Run runBinary(const test::ScratchDir& dir, const std::string& args) {
    const std::string out = dir.file("stdout.txt");
    const std::string err = dir.file("stderr.txt");
    const std::string cmd = std::string("'") + DODGE_BINARY + "' " + args + " >'" + out + "' 2>'" +
                            err + "' </dev/null";
    const int status = std::system(cmd.c_str());
    Run r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = test::readBytes(out);
    r.err = test::readBytes(err);
    return r;
}

std::string q(const std::string& path) {
    return "'" + path + "'";
}

/** `mdp solve`'s "s value action" lines, parsed. */
struct Solved {
    std::vector<double> values;
    std::vector<std::size_t> policy;
};

Solved parseSolve(const std::string& text) {
    Solved s;
    std::istringstream in(text);
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line[0] == '#') {
            continue;
        }
        std::istringstream fields(line);
        std::size_t state = 0;
        double v = 0;
        std::size_t a = 0;
        fields >> state >> v >> a;
        REQUIRE(state == s.values.size());
        s.values.push_back(v);
        s.policy.push_back(a);
    }
    return s;
}

/** A trained, solved NPC saved to `path` right after its solve. */
std::unique_ptr<agent::LearningNpc>
savedNpc(const std::string& path, const core::GameConfig& game, const agent::AgentConfig& config) {
    auto npc = test::trainNpc(game, config, 2500);
    test::writeBytes(path, persist::encodeFile(test::snapshotOf(*npc, game)));
    return npc;
}

} // namespace

TEST_CASE("mdp export, then mdp solve, reproduces the game's policy exactly (fallback off)") {
    test::ScratchDir dir("export_solve");
    const std::string save = dir.file("trained.dbsave");
    const core::GameConfig game = test::smallGame();
    agent::AgentConfig ego;
    ego.imitation = 0.5; // the export must carry the imitation term in its rewards
    // The paper's solver over one-tick moves: the configuration an mdp file describes fully
    // (the option level's semi-MDP and the soft policy are not in the format; the export says so).
    ego.policy = agent::PolicyKind::Greedy;
    ego.zoneRecord = agent::RecordRule::Tick;
    ego.symmetryPrior = 0; // pooled at solve time, outside the mdp format (the export says so)
    agent::AgentConfig paper;
    paper.state = agent::StateKind::Paper;
    paper.zones = 4;
    for (const agent::AgentConfig& config : {ego, paper}) {
        CAPTURE(agent::stateKindName(config.state));
        const auto npc = savedNpc(save, game, config);
        std::vector<std::pair<std::string, const agent::MdpLevel*>> levels{
            {"zone", &npc->zoneLevel()}};
        if (npc->egoLevel() != nullptr) {
            levels.emplace_back("ego", npc->egoLevel());
        }
        for (const auto& [name, level] : levels) {
            CAPTURE(name);
            app::MdpExportOptions o;
            o.save = save;
            o.output = dir.file(name + ".mdp");
            o.level = name;
            std::ostringstream out, err;
            REQUIRE(app::runMdpExport(o, out, err) == 0);
            CHECK(err.str().empty());
            app::MdpSolveOptions so;
            so.file = o.output;
            std::ostringstream solved, solveErr;
            REQUIRE(app::runMdpSolve(so, solved, solveErr) == 0);
            const Solved s = parseSolve(solved.str());
            const agent::SolvedPolicy& p = *level->solved();
            REQUIRE(s.policy.size() == p.policy.size());
            std::size_t actionDiffs = 0;
            std::size_t valueDiffs = 0;
            for (std::size_t st = 0; st < s.policy.size(); ++st) {
                actionDiffs += s.policy[st] != p.policy[st] ? 1 : 0;
                actionDiffs += level->act(static_cast<int>(st), false) !=
                                       core::dirFromIndex(static_cast<int>(s.policy[st]))
                                   ? 1
                                   : 0;
                const double v = p.values[static_cast<Eigen::Index>(st)];
                valueDiffs +=
                    std::abs(s.values[st] - v) > 1e-8 * std::max(1.0, std::abs(v)) ? 1 : 0;
            }
            CHECK(actionDiffs == 0);
            CHECK(valueDiffs == 0);
            CHECK(solved.str().find("converged yes") != std::string::npos);
            // The same sweep count: the same numbers went in.
            CHECK(solved.str().find("# sweeps " + std::to_string(p.sweeps) + " ") !=
                  std::string::npos);
        }
    }
}

TEST_CASE("the binary: save info and mdp export of a good save") {
    test::ScratchDir dir("cli_good");
    const std::string save = dir.file("good.dbsave");
    const core::GameConfig game = test::smallGame();
    savedNpc(save, game, agent::AgentConfig{});
    const Run info = runBinary(dir, "save info " + q(save));
    CHECK(info.code == 0);
    CHECK(info.err.empty());
    const std::string format = "format          1." + std::to_string(persist::kFormatMinor);
    for (const char* key : {format.c_str(),
                            "written by      dodgeball ",
                            "created         2023-11-14 22:13:20 UTC",
                            "updated         2023-11-14 23:13:20 UTC",
                            "ticks observed  2500",
                            "arena           12x8, 2 obstacles, seed 3",
                            "state           ego, zones 5",
                            "level zone      1250 states, 5 actions",
                            "level ego       1184 states, 4 actions",
                            "  policy        solved at tick 2500"}) {
        CHECK_MESSAGE(info.out.find(key) != std::string::npos, key << "\n" << info.out);
    }
    const std::string mdp = dir.file("ego.mdp");
    const Run ex = runBinary(dir, "mdp export --save " + q(save) + " --level ego -o " + q(mdp));
    CHECK(ex.code == 0);
    const Run solve = runBinary(dir, "mdp solve " + q(mdp));
    CHECK(solve.code == 0);
    CHECK(parseSolve(solve.out).policy.size() == 1184);
}

TEST_CASE("the binary: a bad save exits 2 with the message and is left byte-identical") {
    test::ScratchDir dir("cli_bad");
    const std::string save = dir.file("bad.dbsave");
    const core::GameConfig game = test::smallGame();
    savedNpc(save, game, agent::AgentConfig{});
    const std::string good = test::readBytes(save);
    std::string flipped = good;
    flipped[good.size() - 5] ^= 1;
    std::string newer = good;
    newer[10] = 9; // minor 9: the header checksum no longer matches either
    const std::vector<std::pair<std::string, std::string>> bads{
        {"", "the file is empty (0 bytes)"},
        {"#!/bin/sh\n", "not a dodgeball save"},
        {good.substr(0, good.size() / 3), "the file is truncated"},
        {flipped, "bad checksum (the file is corrupt)"},
        {newer, "bad header checksum (the file is corrupt)"},
    };
    // Headless runs take --save once the CLI wires it; check them too when it does.
    const bool headlessSave = runBinary(dir, "--help").out.find("--save") != std::string::npos;
    for (const auto& [bytes, problem] : bads) {
        CAPTURE(problem);
        test::writeBytes(save, bytes);
        const auto files = dir.list();
        std::vector<std::string> commands{"save info " + q(save), "mdp export --save " + q(save)};
        if (headlessSave) {
            commands.push_back("--headless --ticks 10 --save " + q(save));
        }
        for (const std::string& args : commands) {
            CAPTURE(args);
            const Run r = runBinary(dir, args);
            CHECK(r.code == 2);
            CHECK(r.err.find("dodgeball: " + save + ": " + problem) == 0);
            const bool reader = args.rfind("--headless", 0) != 0;
            if (reader) {
                // save info and mdp export have neither --new nor --save PATH (issue 12):
                // the problem alone, no hint that names them.
                CHECK(r.err.find("--new") == std::string::npos);
                CHECK(r.err.find("--save PATH") == std::string::npos);
                CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
            } else {
                const std::string hint = problem == "not a dodgeball save"
                                             ? persist::notASaveHint()
                                             : "Start fresh with --new, or pick another file "
                                               "with --save PATH.";
                CHECK(r.err.find(hint + "\n") != std::string::npos);
            }
            CHECK(r.out.empty());
            CHECK(test::readBytes(save) == bytes);
        }
        auto after = dir.list();
        std::erase_if(after, [](const std::string& f) { return f.rfind("std", 0) == 0; });
        auto before = files;
        std::erase_if(before, [](const std::string& f) { return f.rfind("std", 0) == 0; });
        std::erase_if(after, [&](const std::string& f) { return f == "bad.dbsave.lock"; });
        std::erase_if(before, [&](const std::string& f) { return f == "bad.dbsave.lock"; });
        CHECK(after == before);
    }
    if (!headlessSave) {
        MESSAGE("--headless --save not wired yet: checked save info and mdp export only");
    }
    const Run missing = runBinary(dir, "save info " + q(dir.file("nope.dbsave")));
    CHECK(missing.code == 2);
    CHECK(missing.err == "dodgeball: " + dir.file("nope.dbsave") + ": no such file.\n");
}
