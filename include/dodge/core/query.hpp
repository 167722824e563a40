/** Read-only questions about a World that controllers, encoders and metrics share. */
#pragma once

#include "dodge/core/world.hpp"

namespace dodge::core {

/**
 * The nearest opponent ball coming at `self`: one that flies toward self's row or column
 * (ahead of the ball, with a clear path) and whose line passes within `lateral` cells of self.
 * `along` is the distance in cells from the ball to self's row/column along its flight (>= 1),
 * `offset` is the ball line's signed perpendicular offset from self (x for vertical balls,
 * y for horizontal ones: ball minus self), and `eta` the ticks until it reaches self's line.
 */
struct Threat {
    bool found = false;
    int ball = -1; ///< index into world.balls
    Dir dir = Dir::None;
    int along = 0;
    int offset = 0;
    int eta = 0;
};

Threat nearestThreat(const World& world, int self, int window, int lateral = 1);

/**
 * The opponent poised to throw at `self`: able to throw now or next tick (cooldown <= 1, a ball
 * left to throw), on self's row or column or the one beside it (|offset| <= 1), at most
 * `window` cells away along that line, with a clear path. Described as the ball it could throw:
 * `dir` is that ball's flight towards self, `along`, `offset` and `eta` as for nearestThreat
 * (the ball would start on the opponent's cell). A throw from here can hit in the tick it is
 * made, before any dodge, so a thrown ball's threat does not cover it.
 */
Threat poisedOpponent(const World& world, int self, int window);

/**
 * A throwing chance for `self`: it can throw now (cooldown 0, a ball left to throw) and the
 * opponent is on its row or column, at most `range` cells away, with a clear path: what the
 * throwing rule waits for (facing aside).
 */
bool throwingChance(const World& world, int self, int range);

/** True when no obstacle lies strictly between two cells of one row or column. */
bool clearLine(const Arena& arena, Vec2 a, Vec2 b);

/**
 * True when some ball thrown by `self`'s opponent would pass through `cell` within `horizon`
 * ticks (it flies toward the cell along its row/column, with a clear path, in at most
 * horizon * ballSpeed cells). Used to avoid stepping into a ball's path.
 */
bool inBallPath(const World& world, int self, Vec2 cell, int horizon);

/** Can `who` move in direction d this tick (target free and not the other character's cell)? */
bool canMove(const World& world, int who, Dir d);

/** Direction from a to b along the axis with the larger gap (x on ties); None when equal. */
Dir dominantDir(Vec2 a, Vec2 b);

/** True when a and b share a row or column with a clear line between them. */
bool inLine(const Arena& arena, Vec2 a, Vec2 b);

} // namespace dodge::core
