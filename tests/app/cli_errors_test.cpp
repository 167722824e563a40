/** @file The real binary's parser errors (issue 12, item 7): the `dodgeball:` prefix, and the
 *  wording of the flags whose range has an open end. */
#include "dodge/app/options.hpp"

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <doctest/doctest.h>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>

namespace {

struct Run {
    int code = -1;
    std::string err;
};

Run runBinary(const std::string& args) {
    const auto err = std::filesystem::temp_directory_path() /
                     ("dodge_cli_errors_" + std::to_string(::getpid()) + ".txt");
    const std::string cmd = std::string("'") + DODGE_BINARY + "' " + args + " >/dev/null 2>'" +
                            err.string() + "' </dev/null";
    const int status = std::system(cmd.c_str());
    Run r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::ifstream in(err);
    std::ostringstream text;
    text << in.rdbuf();
    r.err = text.str();
    std::filesystem::remove(err);
    return r;
}

} // namespace

TEST_CASE("cli: parser errors start with 'dodgeball:' and exit 2") {
    for (const char* args : {"--bogus",
                             "--cooldown 0",
                             "--gamma 0",
                             "--state nope",
                             "save info",
                             "mdp export --level nope --save x"}) {
        CAPTURE(args);
        const Run r = runBinary(args);
        CHECK(r.code == 2);
        CHECK(r.err.rfind("dodgeball: ", 0) == 0);
    }
}

TEST_CASE("cli: --gamma 0 says that 0 is excluded") {
    const Run r = runBinary("--gamma 0");
    CHECK(r.err.find("(0, 1]") != std::string::npos);
    CHECK(r.err.find("not in range 0") == std::string::npos); // CLI::Range's misleading text
    dodge::app::GameOptions o;
    CLI::App cli;
    dodge::app::addAgentFlags(cli, o);
    CHECK_NOTHROW(cli.parse(std::vector<std::string>{"1", "--gamma"}));
    CHECK(o.agent.gamma == 1.0);
    CHECK_THROWS_AS(cli.parse(std::vector<std::string>{"1.5", "--gamma"}), CLI::ValidationError);
}
