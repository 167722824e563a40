/** @file Experience: counts, visits, rewards, decay with renormalisation, clear. */
#include "dodge/learning/experience.hpp"

#include <cmath>
#include <doctest/doctest.h>
#include <map>
#include <tuple>

using dodge::learning::Experience;

TEST_CASE("Experience counts transitions, visits and mean rewards") {
    Experience e(4, 2);
    e.record(0, 1, 2, 1.0);
    e.record(0, 1, 2, 3.0);
    e.record(0, 1, 3, 2.0, 2.0);
    e.record(3, 0, 0, -1.0);

    CHECK(e.count(0, 1, 2) == 2.0);
    CHECK(e.count(0, 1, 3) == 2.0);
    CHECK(e.count(0, 1, 0) == 0.0);
    CHECK(e.count(0, 0, 2) == 0.0);
    CHECK(e.visits(0, 1) == 4.0);
    CHECK(e.rewardSum(0, 1) == 8.0); // 1 + 3 + 2 * 2
    CHECK(e.meanReward(0, 1) == 2.0);
    CHECK(e.meanReward(3, 0) == -1.0);
    CHECK(e.meanReward(1, 1) == 0.0); // never visited
    CHECK(e.visits(1, 1) == 0.0);
    CHECK(e.recordCount() == 4);
    CHECK(e.distinctTransitions() == 3);
    CHECK(e.distinctPairs() == 2);

    std::map<std::size_t, double> succ;
    for (const Experience::Successor x : e.successors(0, 1)) {
        succ[x.s1] = x.count;
    }
    CHECK(succ == std::map<std::size_t, double>{{2, 2.0}, {3, 2.0}});
    CHECK(e.successors(0, 1).size() == 2);
    CHECK(e.successors(2, 0).empty());
    CHECK(e.transitions().size() == 3);
}

TEST_CASE("Experience decay by 0.5 halves counts and reward sums but keeps means") {
    Experience e(3, 2);
    e.record(1, 0, 2, 4.0, 3.0);
    e.record(1, 0, 1, 1.0);
    e.decay(0.5);
    CHECK(e.count(1, 0, 2) == 1.5);
    CHECK(e.count(1, 0, 1) == 0.5);
    CHECK(e.visits(1, 0) == 2.0);
    CHECK(e.rewardSum(1, 0) == 6.5);
    CHECK(e.meanReward(1, 0) == doctest::Approx(13.0 / 4.0));
    CHECK(e.recordCount() == 2);
    for (const Experience::Successor x : e.successors(1, 0)) {
        CHECK(x.count == (x.s1 == 2 ? 1.5 : 0.5));
    }
    // New records after a decay count at full weight.
    e.record(1, 0, 2, 0.0);
    CHECK(e.count(1, 0, 2) == 2.5);
    CHECK(e.visits(1, 0) == 3.0);
}

TEST_CASE("Experience stays exact through extreme decay and renormalisation") {
    // 2000 halvings take the global scale far past 1e-150 several times.
    Experience e(5, 2);
    std::map<std::tuple<std::size_t, std::size_t, std::size_t>, double> ref;
    std::map<std::pair<std::size_t, std::size_t>, double> refVisits, refReward;
    unsigned step = 0;
    for (int i = 0; i < 2000; ++i) {
        e.decay(0.5);
        for (auto& [k, v] : ref) {
            v *= 0.5;
        }
        for (auto& [k, v] : refVisits) {
            v *= 0.5;
        }
        for (auto& [k, v] : refReward) {
            v *= 0.5;
        }
        if (i % 7 == 0) {
            const std::size_t s = step % 5;
            const std::size_t a = (step / 5) % 2;
            const std::size_t s1 = (step * 3) % 5;
            const double r = static_cast<double>(step % 4) - 1.5;
            ++step;
            e.record(s, a, s1, r, 2.0);
            ref[{s, a, s1}] += 2.0;
            refVisits[{s, a}] += 2.0;
            refReward[{s, a}] += 2.0 * r;
        }
    }
    // Relative error 1e-12, absolute 1e-300 for the ones that faded into denormals.
    const auto close = [](double x, double v) {
        return std::abs(x - v) <= 1e-12 * std::abs(v) + 1e-300;
    };
    for (const auto& [k, v] : ref) {
        const auto [s, a, s1] = k;
        CAPTURE(v);
        CHECK(close(e.count(s, a, s1), v));
    }
    for (const auto& [k, v] : refVisits) {
        CHECK(close(e.visits(k.first, k.second), v));
        CHECK(close(e.rewardSum(k.first, k.second), refReward[k]));
        CHECK(std::isfinite(e.meanReward(k.first, k.second)));
    }
    // The newest records dominate: the last one is worth about 2 * 0.5^(2000 - 1995).
    CHECK(e.visits(0, 0) + e.visits(1, 0) + e.visits(2, 0) + e.visits(3, 0) + e.visits(4, 0) +
              e.visits(0, 1) + e.visits(1, 1) + e.visits(2, 1) + e.visits(3, 1) + e.visits(4, 1) >
          0.01);
}

TEST_CASE("Experience decay upwards renormalises too") {
    Experience e(2, 1);
    e.record(0, 0, 1, 1.0);
    for (int i = 0; i < 600; ++i) {
        e.decay(2.0);
    }
    e.record(0, 0, 1, 1.0);
    CHECK(e.count(0, 0, 1) == doctest::Approx(std::ldexp(1.0, 600) + 1.0));
    CHECK(e.meanReward(0, 0) == doctest::Approx(1.0));
}

TEST_CASE("Experience clear forgets everything") {
    Experience e(3, 2);
    e.record(0, 0, 1, 5.0);
    e.decay(0.25);
    e.clear();
    CHECK(e.count(0, 0, 1) == 0.0);
    CHECK(e.visits(0, 0) == 0.0);
    CHECK(e.rewardSum(0, 0) == 0.0);
    CHECK(e.recordCount() == 0);
    CHECK(e.distinctTransitions() == 0);
    CHECK(e.distinctPairs() == 0);
    CHECK(e.successors(0, 0).empty());
    e.record(0, 0, 1, 2.0);
    CHECK(e.count(0, 0, 1) == 1.0); // not scaled by the decay before clear()
    CHECK(e.meanReward(0, 0) == 2.0);
}

TEST_CASE("Experience restores from addCount, addRewardSum and setRecordCount") {
    Experience e(3, 1);
    e.addCount(2, 0, 1, 1.5);
    e.addCount(2, 0, 1, 0.5);
    e.addRewardSum(2, 0, 3.0);
    e.setRecordCount(7);
    CHECK(e.count(2, 0, 1) == 2.0);
    CHECK(e.visits(2, 0) == 2.0);
    CHECK(e.meanReward(2, 0) == 1.5);
    CHECK(e.recordCount() == 7);
    CHECK(e.distinctTransitions() == 1);
}
