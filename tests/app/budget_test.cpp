/** @file The resource budget: sizes, estimates against the budget, bounded and regular-only
 *  reads, strict seeds, and the limits shared by flags, scripts and saves. */
#include "dodge/app/budget.hpp"
#include "dodge/app/options.hpp"
#include "dodge/control/script.hpp"
#include "dodge/core/budget.hpp"
#include "dodge/core/limits.hpp"
#include "dodge/core/settings.hpp"
#include "dodge/learning/mdp_file.hpp"
#include "dodge/persist/atomic_file.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <doctest/doctest.h>
#include <filesystem>
#include <fstream>
#include <string>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

using namespace dodge;

namespace {

/** Restores the process budget on scope exit, so tests do not leak a changed budget. */
struct BudgetScope {
    core::ResourceBudget saved = core::budget();
    ~BudgetScope() { core::budget() = saved; }
};

std::optional<std::string> parseGame(std::vector<std::string> args, app::GameOptions& o) {
    CLI::App cli;
    app::addGameFlags(cli, o);
    app::addAgentFlags(cli, o);
    app::addMemoryFlag(cli);
    std::reverse(args.begin(), args.end());
    cli.parse(args);
    const core::Status done = app::finalize(o);
    return done ? std::nullopt : std::optional<std::string>(done.message());
}

std::string tempDir() {
    std::string t = (std::filesystem::temp_directory_path() / "dodge-budget-XXXXXX").string();
    REQUIRE(::mkdtemp(t.data()) != nullptr);
    return t;
}

} // namespace

TEST_CASE("budget: byte sizes parse with binary units and refuse garbage") {
    CHECK(app::parseByteSize("2G") == std::uint64_t{2} << 30);
    CHECK(app::parseByteSize("512m") == std::uint64_t{512} << 20);
    CHECK(app::parseByteSize("64KiB") == std::uint64_t{64} << 10);
    CHECK(app::parseByteSize("1000") == 1000u);
    CHECK_FALSE(app::parseByteSize("").has_value());
    CHECK_FALSE(app::parseByteSize("-1G").has_value());
    CHECK_FALSE(app::parseByteSize("2Q").has_value());
    CHECK_FALSE(app::parseByteSize("99999999999T").has_value());
    CHECK(app::formatBytes(std::uint64_t{2} << 30) == "2 GiB");
    CHECK(app::formatBytes(100) == "100 bytes");
}

TEST_CASE("budget: a configuration over the memory budget is refused naming estimate and limit") {
    BudgetScope scope;
    app::GameOptions big;
    const auto e = parseGame({"--arena", "200x200", "--zones", "100"}, big);
    REQUIRE(e.has_value());
    CHECK(e->find("200001184 states") != std::string::npos); // 2 * 100^4 + 1184 (ego)
    CHECK(e->find("memory budget of 2 GiB") != std::string::npos);
    // The estimate follows the state count: 2 G^4 (+ 1184 for ego).
    agent::AgentConfig a;
    a.zones = 10;
    CHECK(app::learnerStates(a) == 2u * 10000u + 1184u);
    a.state = agent::StateKind::Paper;
    CHECK(app::learnerStates(a) == 2u * 10000u);
    // The default configuration fits; a lower budget refuses a middling one.
    app::GameOptions def;
    CHECK_FALSE(parseGame({}, def).has_value());
    app::GameOptions mid;
    CHECK(parseGame({"--arena", "100x100", "--zones", "30", "--max-memory", "256M"}, mid)
              .has_value());
    CHECK(core::budget().memoryBytes == std::uint64_t{256} << 20);
}

TEST_CASE("budget: seeds are plain digits in 0..2^64-1") {
    for (const char* bad : {"-1", "18446744073709551616", "1e3", "+5", " 7", "0x10"}) {
        app::GameOptions o;
        CHECK_THROWS_AS(parseGame({"--seed", bad}, o), CLI::ValidationError);
    }
    app::GameOptions o;
    CHECK_FALSE(parseGame({"--seed", "18446744073709551615"}, o).has_value());
    CHECK(o.game.seed == 18446744073709551615ULL);
}

TEST_CASE("budget: an mdp header over the budget fails before the S x A table is allocated") {
    const auto r = learning::parseMdp("dodgeball-mdp 1\nstates 67108864\nactions 1\nreward 0 0 1\n",
                                      std::uint64_t{2} << 30);
    REQUIRE_FALSE(r.ok());
    CHECK(r.line == 3);
    CHECK(r.error.find("over the memory budget of 2048 MiB") != std::string::npos);
    CHECK(r.mdp.rewards.size() == 0); // nothing allocated
    // The same file without a budget parses (the format's own limit allows it).
    const auto small = learning::parseMdp("dodgeball-mdp 1\nstates 1000\nactions 4\n", 1 << 20);
    CHECK(small.ok());
    // Counts count too: 1000 x 4 pairs fit 1 MiB, 100000 more counts do not.
    std::string text = "dodgeball-mdp 1\nstates 10\nactions 1\n";
    for (int i = 0; i < 20000; ++i) {
        text += "count 0 0 1 1\n";
    }
    CHECK_FALSE(learning::parseMdp(text, 1 << 20).ok());
    CHECK(learning::parseMdp(text, 4 << 20).ok());
}

TEST_CASE("budget: reads take only regular files, never wait on a FIFO, and stop at the limit") {
    const std::string dir = tempDir();
    const std::string fifo = dir + "/fifo";
    REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
    const persist::ReadResult f =
        persist::readInput(fifo, 1 << 20); // would block without O_NONBLOCK
    CHECK(f.status == persist::ReadResult::Status::Error);
    CHECK(f.error.find("named pipe") != std::string::npos);
    const persist::ReadResult d = persist::readWholeFile(dir, 1 << 20);
    CHECK(d.status == persist::ReadResult::Status::Error);
    CHECK(d.error.find("folder") != std::string::npos);
    const persist::ReadResult z = persist::readWholeFile("/dev/zero", 1 << 20);
    CHECK(z.status == persist::ReadResult::Status::Error);
    CHECK(z.error.find("device") != std::string::npos);
    const std::string file = dir + "/f";
    std::ofstream(file) << std::string(5000, 'e');
    CHECK(persist::readWholeFile(file, 4999).status == persist::ReadResult::Status::TooLarge);
    const persist::ReadResult ok = persist::readWholeFile(file, 5000);
    CHECK(ok.status == persist::ReadResult::Status::Ok);
    CHECK(ok.bytes.size() == 5000);
    std::filesystem::remove_all(dir);
}

TEST_CASE("budget: script directives accept exactly the command line's ranges") {
    using control::parseScript;
    // The flag's bounds pass, one past them fails, for every bounded directive.
    // Every bounded game directive: the bounds of its row in core/settings.hpp, which the flags
    // read too (tests/app/options_test.cpp checks the flags against the same rows).
    int checked = 0;
    for (const core::GameSetting& r : core::kGameSettings) {
        if (r.type != core::SettingType::Int || (r.use & core::kUseDirective) == 0) {
            continue;
        }
        CAPTURE(r.name);
        ++checked;
        const std::string d = "@" + std::string(r.name) + " ";
        CHECK(parseScript(d + std::to_string(r.lo) + "\n", "s").ok());
        CHECK(parseScript(d + std::to_string(r.hi) + "\n", "s").ok());
        CHECK_FALSE(parseScript(d + std::to_string(r.hi + 1) + "\n", "s").ok());
        if (r.lo > 0) {
            CHECK_FALSE(parseScript(d + std::to_string(r.lo - 1) + "\n", "s").ok());
        }
    }
    CHECK(checked == 6); // obstacles, cooldown, ball-speed, max-balls, score-limit, time-limit
    // The issue's examples (issue 14): refused like the flags.
    CHECK_FALSE(parseScript("@cooldown 0\n", "s").ok());
    CHECK_FALSE(parseScript("@ball-speed 200\n", "s").ok());
    CHECK_FALSE(parseScript("@obstacles 5000\n", "s").ok());
    CHECK(parseScript("@tps 12.5\n", "s").ok());
    CHECK_FALSE(parseScript("@tps 1e3\n", "s").ok());
    CHECK_FALSE(parseScript("@tps 0.5\n", "s").ok()); // the flag's minimum is 1
}
