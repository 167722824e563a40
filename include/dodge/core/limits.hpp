/** The bounds every input (flags, scripts, saves) is checked against. */
#pragma once

namespace dodge::core {

/** Smallest playable arena: room for the spawn margins and for 5 x 5 zones of at least 1 x 1. */
inline constexpr int kMinArenaWidth = 8;
inline constexpr int kMinArenaHeight = 6;
inline constexpr int kMaxArenaSide = 200;
/** Live balls one side may have in flight. Bounded so a tick's events fit a fixed array. */
inline constexpr int kMaxBallsPerSide = 7;

} // namespace dodge::core
