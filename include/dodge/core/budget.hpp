/**
 * The resource budget, the neighbour of core/limits.hpp: the default memory and work budgets, the
 * process's budget (set once from --max-memory / --max-work) and the per-unit cost estimates
 * every input is checked against before it is allocated. docs/SAVES.md ("Limits") lists them.
 */
#pragma once

#include <cstdint>

namespace dodge::core {

/** Default memory budget (--max-memory): what a configuration, a file or a pipe may cost. */
inline constexpr std::uint64_t kDefaultMemoryBudget = std::uint64_t{2} << 30;
/**
 * Default work budget of `mdp solve` (--max-work): estimated sweeps x (state-action pairs +
 * stored counts), i.e. the entries value iteration touches. About a minute on one core: 100
 * sweeps of a 1M-state, 1-action model (1e8 updates) took 1.9 s on the Release build.
 */
inline constexpr std::uint64_t kDefaultWorkBudget = 3'000'000'000;

/**
 * The process's budget, set once from the command line before any input is read. The estimates
 * below are compared against it before anything large is allocated.
 */
struct ResourceBudget {
    std::uint64_t memoryBytes = kDefaultMemoryBudget;
    std::uint64_t work = kDefaultWorkBudget;
};
/** The one budget of this process (defaults until the command line changes it). */
inline ResourceBudget& budget() {
    static ResourceBudget b;
    return b;
}

/**
 * Memory estimates, in bytes, measured on the Release build (peak RSS of `--headless --ticks 1`
 * and `mdp solve` over a range of sizes, divided by the count; see docs/SAVES.md "Limits"):
 * rounded up so that an estimate under the budget is a real ceiling.
 */
inline constexpr std::uint64_t kBytesPerLearnerState = 500; ///< per state of a learning level
inline constexpr std::uint64_t kBytesPerMdpPair = 160;      ///< per (s, a) of an mdp file's model
inline constexpr std::uint64_t kBytesPerMdpCount = 64;      ///< per stored count of an mdp file
inline constexpr std::uint64_t kBytesPerScriptByte = 24;    ///< a script's text plus its runs
inline constexpr std::uint64_t kBytesPerSaveByte = 8;       ///< a save's raw payload, decoded
inline constexpr std::uint64_t kBytesPerMdpFileByte = 8;    ///< an mdp file's text and counts

} // namespace dodge::core
