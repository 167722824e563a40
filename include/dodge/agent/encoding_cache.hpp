/** The states a level encoded around core::step, reused across the tick boundary. */
#pragma once

#include "dodge/agent/state_encoder.hpp"
#include "dodge/core/world.hpp"

#include <array>
#include <cstdint>

namespace dodge::agent {

/**
 * The state of each side before the step (beginTick) and the states encoded after it, which the
 * next beginTick() reuses when the world is unchanged since: encoding is most of the cost of
 * observing. An edit between ticks goes through the driver, which calls forget()
 * (agent::TickDriver); the fingerprint is a second guard against a direct caller's edit.
 */
class EncodingCache {
public:
    /** Call before core::step with the world as it is. */
    void beginTick(const core::World& world, const StateEncoder& encoder);
    /** The state of `side` that beginTick encoded (-1 before the first). */
    int before(int side) const { return before_[static_cast<std::size_t>(side)]; }
    /** Call after core::step: what is encoded from here on describes `world`. */
    void endTick(const core::World& world);
    /** `side`'s state in the world after the step (what endTick's caller encoded). */
    void remember(int side, int state) { after_.state[static_cast<std::size_t>(side)] = state; }
    /** Forget the states encoded after the step: the world was edited between ticks. */
    void forget() { after_ = {}; }
    /** Forget everything (a new match starts). */
    void reset() {
        before_ = {-1, -1};
        after_ = {};
    }

private:
    struct EncodedAfter {
        bool valid = false;
        std::int64_t tick = -1;
        std::int64_t matchTick = -1;
        int match = -1;
        std::array<core::Vec2, 2> pos{};
        std::size_t balls = 0;
        std::array<int, 2> state{-1, -1}; ///< -1 = not encoded
        bool matches(const core::World& w) const;
    };
    std::array<int, 2> before_{-1, -1};
    EncodedAfter after_;
};

} // namespace dodge::agent
