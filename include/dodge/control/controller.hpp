/** The Controller interface: whatever drives a character produces one Command per tick. */
#pragma once

#include "dodge/core/command.hpp"
#include "dodge/core/world.hpp"

#include <string_view>

namespace dodge::control {

/**
 * Keyboard, FSM, MDP policy, script and test bots all implement this, so swapping who drives a
 * character is a one-line change. `self` is the index of the driven character (core::kPlayer or
 * core::kNpc); controllers are written for either side. A controller keeps its own randomness
 * (seeded from the game seed), so what one controller draws never shifts another's stream.
 */
class Controller {
public:
    virtual ~Controller() = default;
    virtual core::Command decide(const core::World& world, int self) = 0;
    virtual std::string_view name() const = 0;
    /** Called when a new match starts. */
    virtual void reset() {}
};

} // namespace dodge::control
