/** @file One observed transition count N(s, a, s1): the exchange type between counts and models. */
#pragma once

#include <cstddef>

namespace dodge::learning {

/**
 * A (possibly fractional) count of the transition s --a--> s1. Lists of these build a
 * LaplaceModel without an Experience (the model file does this); repeats of the same
 * (s, a, s1) add up wherever a list is consumed.
 */
struct TransitionCount {
    std::size_t s = 0;
    std::size_t a = 0;
    std::size_t s1 = 0;
    double n = 0.0; ///< >= 0
};

} // namespace dodge::learning
