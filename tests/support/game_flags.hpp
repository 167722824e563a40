/** Test helper: the game's command line (its flags, then app::finalize) without a process. */
#pragma once

#include "dodge/app/options.hpp"

#include <CLI/CLI.hpp>
#include <algorithm>
#include <optional>
#include <string>
#include <vector>

namespace dodge::test {

/** Parse `args` with the game's flags (a CLI11 error is thrown) and finalize them: the finalize
 *  error, if any. */
inline std::optional<std::string> parseGameFlagsOrThrow(std::vector<std::string> args,
                                                        app::GameOptions& o) {
    CLI::App cli;
    app::addGameFlags(cli, o);
    app::addAgentFlags(cli, o);
    std::reverse(args.begin(), args.end()); // CLI11 takes a reversed vector
    cli.parse(args);
    const core::Status done = app::finalize(o);
    return done ? std::nullopt : std::optional<std::string>(done.message());
}

/** The same, with a CLI11 error returned as its message: nullopt when the flags are accepted. */
inline std::optional<std::string> parseGameFlags(std::vector<std::string> args,
                                                 app::GameOptions& o) {
    try {
        return parseGameFlagsOrThrow(std::move(args), o);
    } catch (const CLI::ParseError& e) {
        return std::string(e.what());
    }
}

} // namespace dodge::test
