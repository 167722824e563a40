/** Small controllers: standing still, uniform random moves, and the keyboard's latest intent. */
#pragma once

#include "dodge/control/controller.hpp"
#include "dodge/core/rng.hpp"

namespace dodge::control {

/** Never moves, never throws. */
class IdleController final : public Controller {
public:
    core::Command decide(const core::World&, int) override { return {}; }
    std::string_view name() const override { return "idle"; }
};

/** Uniform random moves among N/E/S/W each tick; throws at the opponent when in line. */
class RandomController final : public Controller {
public:
    explicit RandomController(std::uint64_t seed, bool throws = true)
        : rng_(seed), throws_(throws) {}
    core::Command decide(const core::World& world, int self) override;
    std::string_view name() const override { return "random"; }

private:
    core::Rng rng_;
    bool throws_;
};

/**
 * The human's keyboard. The UI calls press() for each key event; decide() returns at most one
 * move per tick (the most recent key, so there is no backlog after a key is released) and a throw
 * in the facing direction when space was pressed.
 */
class KeyboardController final : public Controller {
public:
    void pressMove(core::Dir d) { move_ = d; }
    void pressThrow() { throw_ = true; }
    void clear() {
        move_ = core::Dir::None;
        throw_ = false;
    }
    core::Command decide(const core::World& world, int self) override;
    std::string_view name() const override { return "keyboard"; }

private:
    core::Dir move_ = core::Dir::None;
    bool throw_ = false;
};

} // namespace dodge::control
