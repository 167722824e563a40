// Idle, random and keyboard controllers.
#include "dodge/control/simple_controllers.hpp"

#include "dodge/core/query.hpp"

namespace dodge::control {

using core::Command;
using core::Dir;

Command RandomController::decide(const core::World& world, int self) {
    Command c;
    c.move = core::kDirs[static_cast<std::size_t>(rng_.below(4))];
    const auto& me = world.chars[static_cast<std::size_t>(self)];
    const auto& them = world.chars[static_cast<std::size_t>(core::other(self))];
    if (throws_ && me.cooldown == 0 && core::inLine(world.arena, me.pos, them.pos)) {
        c.throwDir = core::dominantDir(me.pos, them.pos);
    }
    return c;
}

Command KeyboardController::decide(const core::World& world, int self) {
    Command c;
    c.move = move_;
    if (throw_) {
        // Throw where the character will face after this tick's move.
        c.throwDir =
            move_ != Dir::None ? move_ : world.chars[static_cast<std::size_t>(self)].facing;
    }
    clear();
    return c;
}

} // namespace dodge::control
