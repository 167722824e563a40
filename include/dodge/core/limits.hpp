/**
 * The bounds every input (flags, scripts, saves, model files) is checked against, in one place:
 * the command line, the script directives (docs/SCRIPTS.md) and the save reader all use these, so
 * whatever one accepts the others accept too. docs/SAVES.md ("Limits") lists them. The resource
 * budget is its neighbour, core/budget.hpp.
 */
#pragma once

namespace dodge::core {

// ---- the game's settings ---------------------------------------------------------------------

/** Smallest playable arena: room for the spawn margins and for 5 x 5 zones of at least 1 x 1. */
inline constexpr int kMinArenaWidth = 8;
inline constexpr int kMinArenaHeight = 6;
inline constexpr int kMaxArenaSide = 200;
/** Live balls one side may have in flight. Bounded so a tick's events fit a fixed array. */
inline constexpr int kMaxBallsPerSide = 7;
inline constexpr int kMaxObstacles = 200;
inline constexpr int kMinCooldown = 1;
inline constexpr int kMaxCooldown = 1000;
inline constexpr int kMinBallSpeed = 1;
inline constexpr int kMaxBallSpeed = 10;
inline constexpr int kMaxScoreLimit = 1'000'000;
inline constexpr int kMaxTimeLimit = 1'000'000'000;
inline constexpr double kMinTps = 1.0;
inline constexpr double kMaxTps = 1000.0;
inline constexpr int kMinZones = 2;
inline constexpr int kMaxZones = 100;

} // namespace dodge::core
