/** The resource budget (core/limits.hpp) as the command line sees it: the flags that set it and
 *  the estimates checked against it before anything large is allocated. */
#pragma once

#include "dodge/agent/agent_config.hpp"
#include "dodge/core/result.hpp"

#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>
#include <string>

namespace dodge::app {

/** "2 GiB", "381.5 MiB", "4096 bytes". */
std::string formatBytes(std::uint64_t bytes);
/** "2G", "512M", "64K", "1T" (binary units, case-insensitive, optional trailing B or iB) or
 *  plain bytes. nullopt when malformed or over 2^60. */
std::optional<std::uint64_t> parseByteSize(const std::string& text);

/** --max-memory SIZE on `app` (root and each subcommand that reads input): sets
 *  core::budget().memoryBytes. */
void addMemoryFlag(CLI::App& app);
/** --max-work N on `app`: sets core::budget().work. */
void addWorkFlag(CLI::App& app);

/** States of the learner's levels for a configuration: the zone level (2 G^4) plus the ego
 *  level (1184, or 14208 with the opponent) when the state is ego. */
std::uint64_t learnerStates(const agent::AgentConfig& config);
/** Estimated bytes of a LearningNpc with this configuration. */
std::uint64_t learnerBytes(const agent::AgentConfig& config);
/** Success when the learner fits the budget; else the message (estimate and limit). */
[[nodiscard]] core::Status checkLearnerBudget(const agent::AgentConfig& config);
/** Largest input (script, model file, pipe) the memory budget allows, given its cost per byte. */
std::uint64_t inputByteLimit(std::uint64_t bytesPerInputByte);

} // namespace dodge::app
