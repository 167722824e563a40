/** Movement helpers shared by the FSM and the demonstrator bots. */
#pragma once

#include "dodge/core/rng.hpp"
#include "dodge/core/world.hpp"

namespace dodge::control {

/**
 * A move of `self` that brings it closer to `goal` (Manhattan): the axis with the larger gap
 * first, the other axis when that is blocked, a sideways step when both are; None when at the
 * goal or boxed in. Greedy (no search): obstacles are small blocks, so it does not get trapped.
 */
core::Dir stepToward(const core::World& world, int self, core::Vec2 goal, core::Rng& rng);

/** A legal move of `self` that increases the Manhattan distance to `from`; cornered, one that
 *  keeps it; boxed in, any legal move; None only when no move is legal. */
core::Dir stepAway(const core::World& world, int self, core::Vec2 from, core::Rng& rng);

/** True when `self` may step in d and the cell it lands on is not in an approaching ball's path
 *  within `horizon` ticks (the rule that keeps a dodger from stepping back into a ball's line). */
bool safeMove(const core::World& world, int self, core::Dir d, int horizon);

/** The throw direction at the opponent when in line with a clear path within `range`, else None. */
core::Dir aimAtOpponent(const core::World& world, int self, int range);
/** As aimAtOpponent, but from cell `from` (where self will be after this tick's move). */
core::Dir aimFrom(const core::World& world, int self, core::Vec2 from, int range);

} // namespace dodge::control
