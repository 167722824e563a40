/** The game's seeded random generator (PCG32): portable and identical on every platform. */
#pragma once

#include <cstdint>

namespace dodge::core {

/**
 * PCG32 (O'Neill, pcg-random.org, XSH RR variant). We use our own generator rather than
 * std::mt19937 + std distributions because the standard distributions differ between library
 * implementations, and replays must be bit-identical everywhere. Its state is part of the game
 * state (copying a World copies its randomness).
 */
class Rng {
public:
    explicit Rng(std::uint64_t seed = 1, std::uint64_t stream = 0x5851f42d4c957f2dULL) {
        seed_ = seed;
        inc_ = (stream << 1u) | 1u;
        state_ = 0;
        next();
        state_ += seed;
        next();
    }

    std::uint32_t next() {
        const std::uint64_t old = state_;
        state_ = old * 6364136223846793005ULL + inc_;
        const auto xorshifted = static_cast<std::uint32_t>(((old >> 18u) ^ old) >> 27u);
        const auto rot = static_cast<std::uint32_t>(old >> 59u);
        return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
    }

    /** Uniform integer in [0, n), n >= 1 (Lemire's unbiased multiply-shift). */
    int below(int n) {
        const auto bound = static_cast<std::uint32_t>(n);
        std::uint64_t m = std::uint64_t{next()} * bound;
        auto low = static_cast<std::uint32_t>(m);
        if (low < bound) {
            const std::uint32_t threshold = (0u - bound) % bound;
            while (low < threshold) {
                m = std::uint64_t{next()} * bound;
                low = static_cast<std::uint32_t>(m);
            }
        }
        return static_cast<int>(m >> 32u);
    }

    /** Uniform double in [0, 1) with 32 random bits. */
    double uniform() { return next() * (1.0 / 4294967296.0); }

    bool chance(double p) { return uniform() < p; }

    std::uint64_t state() const { return state_; }
    friend bool operator==(const Rng&, const Rng&) = default;

private:
    std::uint64_t state_ = 0;
    std::uint64_t inc_ = 1;
    std::uint64_t seed_ = 0;
};

/** Derive an independent seed for a sub-stream (e.g. one per controller) from a base seed. */
constexpr std::uint64_t deriveSeed(std::uint64_t seed, std::uint64_t salt) {
    std::uint64_t z = seed + 0x9e3779b97f4a7c15ULL * (salt + 1);
    z = (z ^ (z >> 30u)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27u)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31u);
}

} // namespace dodge::core
