/** @file The journal of a level's counts: applying entries one by one is what the counts are,
 *  and ChangedRows lists each changed row once (every row after a decay or a clear). */
#include "dodge/learning/laplace_model.hpp"
#include "dodge/learning/level_journal.hpp"
#include "dodge/learning/model_divergence.hpp"

#include <algorithm>
#include <doctest/doctest.h>
#include <random>
#include <vector>

using namespace dodge::learning;
using Kind = JournalEntry::Kind;

namespace {
JournalEntry transition(std::uint32_t s, std::uint32_t a, std::uint32_t s1, double r) {
    return {Kind::Transition, 0, 0, s, a, s1, r};
}
} // namespace

TEST_CASE("ChangedRows: each changed row once, in order, and every row after a decay or a clear") {
    ChangedRows rows(6, 4);
    CHECK(rows.size() == 0);
    CHECK_FALSE(rows.all());
    CHECK(rows.note(transition(2, 3, 1, 0.5)));
    CHECK_FALSE(rows.note(transition(2, 3, 4, 0.5))); // the same row, another successor
    CHECK(rows.note(transition(0, 1, 0, 0.0)));
    CHECK_FALSE(rows.note({Kind::HumanAction, 0, 0, 5, 2, 0, 1.0})); // not a transition row
    CHECK_FALSE(rows.note({Kind::OptionEnd, 0, 0, 5, 2, 3, 1.0}));
    REQUIRE(rows.size() == 2);
    CHECK(rows.rows()[0] == 2 * 4 + 3);
    CHECK(rows.rows()[1] == 0 * 4 + 1);
    CHECK_FALSE(rows.all());
    CHECK_FALSE(rows.note({Kind::Decay, 0, 0, 0, 0, 0, 0.5}));
    CHECK(rows.all());
    CHECK(rows.size() == 2); // the transitions' rows are still listed
    rows.clear();
    CHECK(rows.size() == 0);
    CHECK_FALSE(rows.all());
    CHECK(rows.note(transition(2, 3, 1, 0.5))); // listed afresh after clear()
    rows.note({Kind::Clear, 0, 0, 0, 0, 0, 0.0});
    CHECK(rows.all());
}

TEST_CASE("LevelCounts::apply: the counts are the journal applied in order, and the changed rows "
          "bring a Laplace model up to date") {
    const std::size_t S = 12;
    const std::size_t A = 4;
    LevelCounts counts(S, A);
    counts.hasOptions = true;
    counts.options = OptionStats(S, A, 3);
    Experience direct(S, A);
    OptionStats directOptions(S, A, 3);
    std::mt19937 rng(5);
    const auto pick = [&](std::size_t n) {
        return static_cast<std::uint32_t>(
            std::uniform_int_distribution<std::size_t>(0, n - 1)(rng));
    };
    const LaplaceModel before(counts.experience, 0.1);
    LaplaceModel model = before;
    ChangedRows changed(S, A);
    for (int i = 0; i < 200; ++i) {
        const std::uint32_t s = pick(S);
        const std::uint32_t a = pick(A);
        const std::uint32_t s1 = pick(S);
        const double r = static_cast<double>(pick(5)) - 2.0;
        const JournalEntry e = transition(s, a, s1, r);
        counts.apply(e);
        changed.note(e);
        direct.record(s, a, s1, r);
        const JournalEntry end{Kind::OptionEnd, 0, 0, s, a, 1 + pick(3), 1.0};
        counts.apply(end);
        directOptions.addExecutions(s, a, end.s1, 1.0);
        counts.apply({Kind::HumanAction, 0, 0, s, a, 0, 1.0});
    }
    CHECK(counts.experience.recordCount() == direct.recordCount());
    for (std::size_t s = 0; s < S; ++s) {
        for (std::size_t a = 0; a < A; ++a) {
            CHECK(counts.experience.visits(s, a) == direct.visits(s, a));
            CHECK(counts.options.count(s, a) == directOptions.count(s, a));
        }
    }
    CHECK(counts.humanActions.values().sum() == doctest::Approx(200.0));
    // The listed rows are exactly the rows whose counts moved, each once.
    std::vector<std::uint32_t> rows(changed.rows().begin(), changed.rows().end());
    std::sort(rows.begin(), rows.end());
    CHECK(std::adjacent_find(rows.begin(), rows.end()) == rows.end());
    for (std::uint32_t r = 0; r < S * A; ++r) {
        const bool listed = std::binary_search(rows.begin(), rows.end(), r);
        CHECK(listed == (direct.visits(r / A, r % A) > 0));
    }
    model.update(counts.experience, changed.rows());
    const LaplaceModel fresh(counts.experience, 0.1);
    for (std::size_t s = 0; s < S; ++s) {
        for (std::size_t a = 0; a < A; ++a) {
            for (std::size_t s1 = 0; s1 < S; ++s1) {
                CHECK(model.prob(s, a, s1) == fresh.prob(s, a, s1));
            }
        }
    }
    counts.apply({Kind::Decay, 0, 0, 0, 0, 0, 0.5});
    CHECK(counts.experience.visits(0, 0) == doctest::Approx(0.5 * direct.visits(0, 0)));
    CHECK(counts.humanActions.values().sum() == doctest::Approx(100.0));
    counts.apply({Kind::Clear, 0, 0, 0, 0, 0, 0.0});
    CHECK(counts.experience.recordCount() == 0);
    CHECK(counts.humanActions.values().sum() == 0.0);
}

TEST_CASE("ModelDivergence: fed by journal entries, counts a changed pair once, ignores the rest") {
    const std::size_t S = 8;
    Experience e(S, 4);
    ModelDivergence d(S, 4);
    const auto apply = [&](const JournalEntry& entry) {
        d.beforeApply(e, entry);
        if (entry.kind == Kind::Transition) {
            e.record(entry.s, entry.a, entry.s1, entry.value);
        }
    };
    apply(transition(1, 2, 3, 0.0));
    apply(transition(1, 2, 4, 0.0));
    apply({Kind::HumanAction, 0, 0, 5, 1, 0, 1.0});
    CHECK(d.changedPairs() == 1);
    CHECK(d.changed().rows()[0] == 1 * 4 + 2);
    CHECK(d.divergence(e, 0.1) > 0);
    d.reset();
    CHECK(d.changedPairs() == 0);
    CHECK(d.divergence(e, 0.1) == 0.0);
}
