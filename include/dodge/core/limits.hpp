/**
 * The bounds not held by a settings table: the engine's ball capacity, ticks per second and a
 * headless run's length (their parsers: core/settings.hpp, parseTps and parseRunTicks). The
 * game settings' bounds are their rows in core/settings.hpp, the learner's (zones, gamma, ...)
 * their rows in agent/agent_settings.hpp. The command line,
 * the script directives (docs/SCRIPTS.md) and the save reader all use these, so whatever one
 * accepts the others accept too. docs/SAVES.md ("Limits") lists them. The resource budget is its
 * neighbour, core/budget.hpp.
 */
#pragma once

#include <cstdint>

namespace dodge::core {

// The game settings' ranges (arena, obstacles, cooldown, ball speed, balls per side, score and
// time limits) are in their rows, core/settings.hpp (kGameSettings): only there.

/** Live balls one side may have in flight: the engine's capacity (TickEvents has a fixed array
 *  of 2 * kMaxBallsPerSide ball ends); the `max-balls` row's upper bound. */
inline constexpr int kMaxBallsPerSide = 7;

// ---- settings outside the game's table -------------------------------------------------------

inline constexpr double kMinTps = 1.0;
inline constexpr double kMaxTps = 1000.0;

/** A headless run's length, `--ticks` and `@ticks` alike: 0 (no tick: the start's JSON) up to
 *  2^40 ticks. */
inline constexpr std::int64_t kMaxRunTicks = std::int64_t{1} << 40;

} // namespace dodge::core
