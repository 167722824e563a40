// The encoding cache of a level (encoding_cache.hpp).
#include "dodge/agent/encoding_cache.hpp"

namespace dodge::agent {

bool EncodingCache::EncodedAfter::matches(const core::World& w) const {
    return valid && tick == w.tick && matchTick == w.matchTick && match == w.match &&
           pos[0] == w.chars[0].pos && pos[1] == w.chars[1].pos && balls == w.balls.size();
}

void EncodingCache::beginTick(const core::World& world, const StateEncoder& encoder) {
    const bool reuse = after_.matches(world);
    for (int side = 0; side < 2; ++side) {
        const auto i = static_cast<std::size_t>(side);
        before_[i] = reuse && after_.state[i] >= 0 ? after_.state[i] : encoder.encode(world, side);
    }
    after_.valid = false;
}

void EncodingCache::endTick(const core::World& world) {
    after_ = EncodedAfter{true,
                          world.tick,
                          world.matchTick,
                          world.match,
                          {world.chars[0].pos, world.chars[1].pos},
                          world.balls.size(),
                          {-1, -1}};
}

} // namespace dodge::agent
