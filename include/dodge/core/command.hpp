/** The one per-tick command every controller produces (keyboard, FSM, MDP policy, script, bot). */
#pragma once

#include "dodge/core/geometry.hpp"

namespace dodge::core {

/**
 * What one character does in one tick: move one cell (or stand, Dir::None) and optionally throw a
 * ball in a given direction (Dir::None = no throw). Throws are always aimed explicitly; the
 * keyboard turns "space" into a throw in the character's facing direction.
 */
struct Command {
    Dir move = Dir::None;
    Dir throwDir = Dir::None;
    friend constexpr bool operator==(Command, Command) = default;
};

} // namespace dodge::core
