/** @file Rewards builders: mean rewards and the imitation term. */
#include "dodge/learning/experience.hpp"
#include "dodge/learning/rewards.hpp"

#include <cmath>
#include <doctest/doctest.h>

using namespace dodge::learning;

TEST_CASE("meanRewards takes the running mean per pair, 0 where unvisited") {
    Experience e(2, 2);
    e.record(0, 1, 1, 2.0);
    e.record(0, 1, 0, 4.0);
    e.record(1, 0, 1, -1.0, 3.0);
    const Rewards R = meanRewards(e);
    REQUIRE(R.rows() == 2);
    REQUIRE(R.cols() == 2);
    CHECK(R(0, 0) == 0.0);
    CHECK(R(0, 1) == 3.0);
    CHECK(R(1, 0) == -1.0);
    CHECK(R(1, 1) == 0.0);
}

TEST_CASE("buildRewards adds lambda log pi with +1 smoothing") {
    Experience e(2, 4);
    e.record(0, 0, 1, 1.0);
    StateActionMatrix n = StateActionMatrix::Zero(2, 4);
    n(0, 0) = 3.0;
    n(0, 1) = 1.0;
    const Rewards R = buildRewards(e, 0.5, n);
    CHECK(R(0, 0) == doctest::Approx(1.0 + 0.5 * std::log(4.0 / 8.0)));
    CHECK(R(0, 1) == doctest::Approx(0.5 * std::log(2.0 / 8.0)));
    CHECK(R(0, 3) == doctest::Approx(0.5 * std::log(1.0 / 8.0)));
    CHECK(R(1, 2) == doctest::Approx(0.5 * std::log(1.0 / 4.0))); // no demonstrations: uniform
    const Rewards plain = buildRewards(e, 0.0, n);
    CHECK(plain(0, 1) == 0.0);
    CHECK(plain(0, 0) == 1.0);
}
