// --trace: one JSON line per tick; the same run writes the same lines, a different one does not.
#include <cstdlib>
#include <doctest/doctest.h>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

namespace {

namespace fs = std::filesystem;

std::string readFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

int runTrace(const std::string& args, const std::string& trace) {
    const std::string cmd = std::string("'") + DODGE_BINARY + "' --headless " + args +
                            " --trace '" + trace + "' > /dev/null 2>&1 < /dev/null";
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

} // namespace

TEST_CASE("trace: one line per tick, identical for the same run, the policy hash once solved") {
    const fs::path dir =
        fs::temp_directory_path() / ("dodge_trace_test_" + std::to_string(getpid()));
    fs::create_directories(dir);
    const std::string a = (dir / "a.jsonl").string();
    const std::string b = (dir / "b.jsonl").string();
    const std::string c = (dir / "c.jsonl").string();
    const std::string run = "--player kiter --ticks 900 --train-ticks 300 --seed 5";
    REQUIRE(runTrace(run, a) == 0);
    REQUIRE(runTrace(run, b) == 0);
    REQUIRE(runTrace("--player kiter --ticks 900 --train-ticks 300 --seed 6", c) == 0);
    const std::string ta = readFile(a);
    CHECK(ta == readFile(b));
    CHECK(ta != readFile(c));

    std::istringstream in(ta);
    std::vector<nlohmann::json> lines;
    for (std::string line; std::getline(in, line);) {
        lines.push_back(nlohmann::json::parse(line));
    }
    REQUIRE(lines.size() == 900);
    for (std::size_t i = 0; i < lines.size(); ++i) {
        CHECK(lines[i]["tick"] == i + 1);
    }
    CHECK(lines[0]["policy"].is_null());
    CHECK(lines[298]["policy"].is_null());
    REQUIRE(lines[299]["policy"].is_string()); // training ends on tick 300
    CHECK(lines[299]["policy"].get<std::string>().size() == 16);
    CHECK(lines[899]["obs"].get<std::int64_t>() > lines[299]["obs"].get<std::int64_t>());
    CHECK(lines[899]["ticks_observed"] == 900);
    for (const char* k : {"player", "npc", "facing", "cooldown", "score", "balls", "cmds"}) {
        CHECK(lines[450].contains(k));
    }
    std::error_code ec;
    fs::remove_all(dir, ec);
}
