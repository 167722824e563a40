/** @file The dodgeball-mdp 1 format: round trips, every error class with its line, big files. */
#include "dense_mdp.hpp"
#include "dodge/learning/experience.hpp"
#include "dodge/learning/laplace_model.hpp"
#include "dodge/learning/mdp_file.hpp"

#include <doctest/doctest.h>
#include <sstream>
#include <string>

using namespace dodge::learning;
namespace t = dodge::learning::test;

namespace {

const char* const kSmall = R"(dodgeball-mdp 1
# a comment line, then a blank one

states 3    # trailing comment
actions	2
gamma 0.5
count 0 1 2 1.5
count 0 1 2 2
count 2 0 0 4
reward 2 0 -0.25
)";

std::string withHeader(const std::string& body) {
    return "dodgeball-mdp 1\nstates 1250\nactions 4\n" + body;
}

} // namespace

TEST_CASE("parseMdp reads a file with comments, blank lines and repeats") {
    const MdpParseResult r = parseMdp(kSmall);
    REQUIRE_MESSAGE(r.ok(), r.error);
    CHECK(r.mdp.states == 3);
    CHECK(r.mdp.actions == 2);
    CHECK(r.mdp.gamma == 0.5);
    CHECK_FALSE(r.mdp.alpha.has_value());
    CHECK_FALSE(r.mdp.epsilon.has_value());
    REQUIRE(r.mdp.counts.size() == 3);
    CHECK(r.mdp.rewards(2, 0) == -0.25);
    CHECK(r.mdp.rewards(0, 1) == 0.0);
    const LaplaceModel model(r.mdp.states, r.mdp.actions, r.mdp.counts, 0.0);
    CHECK(model.count(0, 1, 2) == 3.5); // repeats add up
    CHECK(model.prob(1, 1, 1) == 1.0);  // unobserved: self-loop
}

TEST_CASE("parseMdp accepts CRLF line ends and a file without a final newline") {
    const MdpParseResult r =
        parseMdp("dodgeball-mdp 1\r\nstates 2\r\nactions 1\r\ncount 1 0 0 3\r\nreward 1 0 2");
    REQUIRE_MESSAGE(r.ok(), r.error);
    CHECK(r.mdp.counts.size() == 1);
    CHECK(r.mdp.rewards(1, 0) == 2.0);
}

TEST_CASE("parseMdp reads from a stream") {
    std::istringstream in(kSmall);
    const MdpParseResult r = parseMdp(in);
    REQUIRE_MESSAGE(r.ok(), r.error);
    CHECK(r.mdp.counts.size() == 3);
}

TEST_CASE("writeMdp then parseMdp gives back exactly the same model") {
    t::RandomModel m = t::randomModel(17, 3, 77);
    m.R(0, 0) = 0.1 + 0.2; // not short in decimal
    m.R(1, 2) = -1e-300;
    std::ostringstream out;
    writeMdp(out, m.S, m.A, 0.95, 1.0 / 3.0, 1e-7, m.counts, m.R);
    const MdpParseResult r = parseMdp(out.str());
    REQUIRE_MESSAGE(r.ok(), r.error);
    CHECK(r.mdp.states == m.S);
    CHECK(r.mdp.actions == m.A);
    CHECK(r.mdp.gamma == 0.95);
    CHECK(r.mdp.alpha == 1.0 / 3.0);
    CHECK(r.mdp.epsilon == 1e-7);
    REQUIRE(r.mdp.counts.size() == m.counts.size());
    for (std::size_t i = 0; i < m.counts.size(); ++i) {
        CHECK(r.mdp.counts[i].s == m.counts[i].s);
        CHECK(r.mdp.counts[i].a == m.counts[i].a);
        CHECK(r.mdp.counts[i].s1 == m.counts[i].s1);
        CHECK(r.mdp.counts[i].n == m.counts[i].n);
    }
    CHECK(r.mdp.rewards == m.R);
}

TEST_CASE("writeMdp of an Experience round-trips its decayed counts") {
    Experience e(4, 2);
    e.record(0, 1, 3, 0.0);
    e.record(0, 1, 3, 0.0);
    e.record(2, 0, 1, 0.0, 0.7);
    e.decay(0.3);
    Rewards R = Rewards::Zero(4, 2);
    R(3, 1) = 7.5;
    std::ostringstream out;
    writeMdp(out, 4, 2, 1.0, 0.0, 1e-6, e, R);
    const MdpParseResult r = parseMdp(out.str());
    REQUIRE_MESSAGE(r.ok(), r.error);
    const LaplaceModel a(e, 0.5);
    const LaplaceModel b(4, 2, r.mdp.counts, 0.5);
    for (std::size_t s = 0; s < 4; ++s) {
        for (std::size_t act = 0; act < 2; ++act) {
            for (std::size_t s1 = 0; s1 < 4; ++s1) {
                CHECK(a.prob(s, act, s1) == b.prob(s, act, s1));
            }
        }
    }
    CHECK(r.mdp.counts.size() == 2);
    CHECK(r.mdp.rewards == R);
    CHECK(r.mdp.gamma == 1.0);
}

TEST_CASE("parseMdp reports each error with its line and what it expected") {
    struct Case {
        std::string text;
        std::string error;
        std::size_t line;
    };
    const Case cases[] = {
        {"", "line 1: expected header \"dodgeball-mdp 1\", got end of file", 1},
        {"\n# only a comment\nstates 3\n",
         "line 3: expected header \"dodgeball-mdp 1\", got \"states\"",
         3},
        {"dodgeball-mdp 2\n", "line 1: unsupported version \"2\", expected \"dodgeball-mdp 1\"", 1},
        {"dodgeball-mdp 1 extra\n",
         "line 1: expected header \"dodgeball-mdp 1\", got \"dodgeball-mdp\"",
         1},
        {withHeader("dodgeball-mdp 1\n"), "line 4: duplicate header \"dodgeball-mdp\"", 4},
        {withHeader("\nfoo 1 2\n"),
         "line 5: unknown keyword \"foo\", expected states, actions, gamma, alpha, epsilon, count "
         "or "
         "reward",
         5},
        {withHeader("states 3\n"), "line 4: duplicate \"states\" (first on line 2)", 4},
        {"dodgeball-mdp 1\nstates 3\nactions 2\ncount 0 0 0 1\nactions 2\n",
         "line 5: duplicate \"actions\" (first on line 3)",
         5},
        {"dodgeball-mdp 1\nstates 3\ncount 0 0 0 1\n",
         "line 3: count: \"states\" and \"actions\" must come first",
         3},
        {"dodgeball-mdp 1\nstates 3\nreward 0 0 1\n",
         "line 3: reward: \"states\" and \"actions\" must come first",
         3},
        {"dodgeball-mdp 1\nstates 3\n", "line 2: missing \"actions A\" line", 2},
        {"dodgeball-mdp 1\nactions 3\n\n", "line 3: missing \"states S\" line", 3},
        {"dodgeball-mdp 1\nstates 0\n", "line 2: states: 0 out of range [1, 67108864]", 2},
        {"dodgeball-mdp 1\nstates x\n",
         "line 2: states: expected a positive integer, got \"x\"",
         2},
        {"dodgeball-mdp 1\nstates\n", "line 2: states: expected 1 value \"states S\", got 0", 2},
        {"dodgeball-mdp 1\nstates 65536\nactions 65536\n",
         "line 3: actions: states x actions = 65536 x 65536 exceeds the limit of 67108864",
         3},
        {withHeader("\n\n\ncount 1300 0 0 1\n"),
         "line 7: count: state 1300 out of range [0, 1250)",
         7},
        {withHeader("count -1 0 0 1\n"), "line 4: count: state -1 out of range [0, 1250)", 4},
        {withHeader("count 0 4 0 1\n"), "line 4: count: action 4 out of range [0, 4)", 4},
        {withHeader("count 0 0 1250 1\n"),
         "line 4: count: next state 1250 out of range [0, 1250)",
         4},
        {withHeader("count 0 0 99999999999999999999999 1\n"),
         "line 4: count: next state 99999999999999999999999 out of range [0, 1250)",
         4},
        {withHeader("count 0.5 0 0 1\n"),
         "line 4: count: state: expected an integer, got \"0.5\"",
         4},
        {withHeader("count 0 0 0\n"),
         "line 4: count: expected 4 values \"count s a s2 n\", got 3",
         4},
        {withHeader("count 0 0 0 1 2\n"),
         "line 4: count: expected 4 values \"count s a s2 n\", got 5",
         4},
        {withHeader("count 0 0 0 -2\n"), "line 4: count: negative count -2, expected n >= 0", 4},
        {withHeader("count 0 0 0 nan\n"),
         "line 4: count: n: expected a finite number, got \"nan\"",
         4},
        {withHeader("count 0 0 0 inf\n"),
         "line 4: count: n: expected a finite number, got \"inf\"",
         4},
        {withHeader("count 0 0 0 1e999\n"),
         "line 4: count: n: expected a finite number, got \"1e999\"",
         4},
        {withHeader("count 0 0 0 1x\n"), "line 4: count: n: expected a number, got \"1x\"", 4},
        {withHeader("reward 0 0 1\nreward 1 0 1\n# x\nreward 0 0 2\n"),
         "line 7: reward: duplicate reward for state 0 action 0 (first on line 4)",
         7},
        {withHeader("reward 0 0\n"),
         "line 4: reward: expected 3 values \"reward s a r\", got 2",
         4},
        {withHeader("reward 0 0 -inf\n"),
         "line 4: reward: r: expected a finite number, got \"-inf\"",
         4},
        {withHeader("gamma 0\n"), "line 4: gamma: 0 out of range (0, 1]", 4},
        {withHeader("gamma 1.5\n"), "line 4: gamma: 1.5 out of range (0, 1]", 4},
        {withHeader("gamma 0.9\ngamma 0.9\n"), "line 5: duplicate \"gamma\" (first on line 4)", 5},
        {withHeader("gamma\n"), "line 4: gamma: expected 1 value \"gamma g\", got 0", 4},
        {withHeader("alpha -1\n"), "line 4: alpha: -1 out of range, expected alpha >= 0", 4},
        {withHeader("epsilon 0\n"), "line 4: epsilon: 0 out of range, expected epsilon > 0", 4},
        {withHeader("epsilon 1 2\n"), "line 4: epsilon: expected 1 value \"epsilon e\", got 2", 4},
    };
    for (const Case& c : cases) {
        CAPTURE(c.text);
        const MdpParseResult r = parseMdp(c.text);
        CHECK_FALSE(r.ok());
        CHECK(r.error == c.error);
        CHECK(r.line == c.line);
    }
}

TEST_CASE("parseMdp handles a 100k-line file") {
    std::string text = "dodgeball-mdp 1\nstates 1250\nactions 4\nalpha 1\n";
    for (int i = 0; i < 100000; ++i) {
        const int s = (i * 7) % 1250;
        text += "count " + std::to_string(s) + " " + std::to_string(i % 4) + " " +
                std::to_string((s + i % 3) % 1250) + " 1.5\n";
    }
    const MdpParseResult r = parseMdp(text);
    REQUIRE_MESSAGE(r.ok(), r.error);
    CHECK(r.mdp.counts.size() == 100000);
    CHECK(r.mdp.alpha == 1.0);
}
