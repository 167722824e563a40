/** @file Round trips: a trained NPC through the save format and back, identical to the bit. */
#include "dodge/persist/save_codec.hpp"
#include "dodge/persist/save_data.hpp"
#include "dodge/version.hpp"
#include "persist/persist_support.hpp"

#include <doctest/doctest.h>

using namespace dodge;
using dodge::persist::LevelKind;

namespace {

/** A fresh NPC given A's learned state through the public accessors: the ideal restore. */
std::unique_ptr<agent::LearningNpc> copyByHand(const agent::LearningNpc& a,
                                               const core::GameConfig& game) {
    auto c =
        std::make_unique<agent::LearningNpc>(a.config(), core::makeWorld(game).arena, game.seed);
    c->copyLearning(a);
    return c;
}

/** Every learned number of two levels, compared exactly (visits approximately with decay). */
void checkSameLevel(const agent::MdpLevel& a, const agent::MdpLevel& b, bool exactVisits) {
    const learning::Experience& x = a.experience();
    const learning::Experience& y = b.experience();
    REQUIRE(x.stateCount() == y.stateCount());
    CHECK(x.recordCount() == y.recordCount());
    CHECK(x.distinctPairs() == y.distinctPairs());
    CHECK(x.distinctTransitions() == y.distinctTransitions());
    std::size_t mismatches = 0;
    for (std::size_t s = 0; s < x.stateCount(); ++s) {
        for (std::size_t a4 = 0; a4 < x.actionCount(); ++a4) {
            mismatches += x.rewardSum(s, a4) != y.rewardSum(s, a4) ? 1 : 0;
            if (exactVisits) {
                mismatches += x.visits(s, a4) != y.visits(s, a4) ? 1 : 0;
            } else {
                CHECK(y.visits(s, a4) == doctest::Approx(x.visits(s, a4)).epsilon(1e-12));
            }
            auto yi = y.successors(s, a4).begin();
            for (const auto succ : x.successors(s, a4)) {
                mismatches += (*yi).s1 != succ.s1 || (*yi).count != succ.count ? 1 : 0;
                ++yi;
            }
            mismatches += yi != y.successors(s, a4).end() ? 1 : 0;
        }
    }
    CHECK(mismatches == 0);
    CHECK(a.humanActions() == b.humanActions());
    REQUIRE(a.solved().has_value() == b.solved().has_value());
    if (a.solved()) {
        const agent::SolvedPolicy& p = *a.solved();
        const agent::SolvedPolicy& q = *b.solved();
        CHECK(p.values == q.values);
        CHECK(p.q == q.q);
        CHECK(p.policy == q.policy);
        CHECK(p.visits == q.visits);
        CHECK(p.sweeps == q.sweeps);
        CHECK(p.residual == q.residual);
        CHECK(p.bound == q.bound);
        CHECK(p.converged == q.converged);
        CHECK(p.observationsAtSolve == q.observationsAtSolve);
        CHECK(p.tickAtSolve == q.tickAtSolve);
        for (int s = 0; s < a.numStates(); ++s) {
            mismatches += a.act(s, true) != b.act(s, true) || a.act(s, false) != b.act(s, false);
        }
        CHECK(mismatches == 0);
    }
}

struct Case {
    const char* name;
    agent::AgentConfig config;
    bool resolve; ///< re-solve during the 500 ticks (bit-identical only without decay)
};

std::vector<Case> cases() {
    std::vector<Case> out;
    out.push_back({"ego (default)", agent::AgentConfig{}, true});
    agent::AgentConfig paper;
    paper.state = agent::StateKind::Paper;
    paper.zones = 4;
    paper.alpha = 0.01;
    out.push_back({"paper, alpha 0.01", paper, true});
    agent::AgentConfig rich;
    rich.egoOpponent = true;
    rich.imitation = 0.5;
    rich.mistakes = 0.1;
    rich.source = agent::Source::Human;
    out.push_back({"ego opponent, imitation, mistakes", rich, true});
    agent::AgentConfig fading;
    fading.halfLife = 700;
    fading.zoneRecord = agent::RecordRule::Tick;
    out.push_back({"half-life (fractional counts)", fading, false});
    return out;
}

} // namespace

TEST_CASE("a trained NPC survives save and load: same counts, policy, V and decisions") {
    const core::GameConfig game = test::smallGame();
    for (const Case& c : cases()) {
        CAPTURE(c.name);
        auto trained = test::trainNpc(game, c.config, 3000);
        REQUIRE(trained->hasPolicy());
        REQUIRE(trained->observations() > 100);

        const std::string bytes = persist::encodeFile(test::snapshotOf(*trained, game));
        const persist::DecodeResult decoded = persist::decodeFile(bytes);
        REQUIRE_MESSAGE(decoded.ok(), decoded.problem);
        CHECK(decoded.data->meta.created == 1700000000);
        CHECK(decoded.data->meta.updated == 1700003600);
        CHECK(decoded.data->meta.major == persist::kFormatMajor);
        CHECK(decoded.data->meta.minor == persist::kFormatMinor);
        CHECK(decoded.data->meta.program == kVersion);
        CHECK(decoded.data->game == game);
        CHECK(persist::sameAgentConfig(decoded.data->agent, trained->config()));
        CHECK(decoded.data->observations() == trained->observations());

        auto loaded = persist::restore(*decoded.data, core::makeWorld(game).arena, game.seed);
        CHECK(loaded->ticksObserved() == trained->ticksObserved());
        CHECK(loaded->observations() == trained->observations());
        const bool exact = c.config.halfLife == 0.0;
        checkSameLevel(trained->zoneLevel(), loaded->zoneLevel(), exact);
        REQUIRE((trained->egoLevel() == nullptr) == (loaded->egoLevel() == nullptr));
        if (trained->egoLevel() != nullptr) {
            checkSameLevel(*trained->egoLevel(), *loaded->egoLevel(), exact);
        }

        // Same decisions over the next 500 ticks as the same state copied by hand, learning on
        // (and re-solving half way) in both.
        auto reference = copyByHand(*trained, game);
        const auto expected = test::decisions(*reference, game, 500, c.resolve ? 250 : -1);
        const auto actual = test::decisions(*loaded, game, 500, c.resolve ? 250 : -1);
        REQUIRE(actual.size() == expected.size());
        std::size_t firstDiff = actual.size();
        for (std::size_t t = 0; t < actual.size() && firstDiff == actual.size(); ++t) {
            if (!(actual[t] == expected[t])) {
                firstDiff = t;
            }
        }
        CHECK_MESSAGE(firstDiff == actual.size(), "decisions diverge at tick " << firstDiff);
        CHECK(loaded->policyMoves() > 0);
    }
}

TEST_CASE("encode(decode(file)) is the same file, deflated or not") {
    const core::GameConfig game = test::smallGame();
    auto npc = test::trainNpc(game, agent::AgentConfig{}, 1500);
    const persist::SaveData data = test::snapshotOf(*npc, game);
    for (const bool deflate : {true, false}) {
        CAPTURE(deflate);
        const std::string bytes = persist::encodeFile(data, persist::kFormatMinor, deflate);
        const persist::DecodeResult d = persist::decodeFile(bytes);
        REQUIRE_MESSAGE(d.ok(), d.problem);
        CHECK(((d.frame.flags & persist::kFlagDeflate) != 0) == deflate);
        CHECK(persist::encodeFile(*d.data, persist::kFormatMinor, deflate) == bytes);
        CHECK(d.data->levels == data.levels);
    }
    const std::string raw = persist::encodePayload(data);
    const std::string deflated = persist::encodeFile(data);
    MESSAGE("save of a 12x8 ego NPC: " << raw.size() << " bytes raw, " << deflated.size()
                                       << " deflated");
    CHECK(deflated.size() < raw.size());
}

TEST_CASE("an NPC without a policy round-trips and still has none") {
    const core::GameConfig game = test::smallGame();
    auto npc = test::trainNpc(game, agent::AgentConfig{}, 800, false);
    REQUIRE_FALSE(npc->hasPolicy());
    const persist::DecodeResult d =
        persist::decodeFile(persist::encodeFile(test::snapshotOf(*npc, game)));
    REQUIRE(d.ok());
    auto loaded = persist::restore(*d.data, core::makeWorld(game).arena, game.seed);
    CHECK_FALSE(loaded->hasPolicy());
    CHECK(loaded->observations() == npc->observations());
    CHECK(loaded->ticksObserved() == 800);
}

TEST_CASE("counts are stored sparsely: the file grows with the nonzeros, not with S * A * S") {
    core::GameConfig game;
    game.width = 60;
    game.height = 40;
    agent::AgentConfig config;
    config.state = agent::StateKind::Paper;
    config.zones = 12; // 2 * 12^4 = 41472 states: a dense S x A x S table would be 6.9e9 cells
    auto npc = test::trainNpc(game, config, 2000, false);
    const persist::SaveData data = test::snapshotOf(*npc, game);
    REQUIRE(data.levels.size() == 1);
    const persist::SavedLevel& level = data.levels[0];
    const std::size_t nnz = level.nonZeros();
    const std::string raw = persist::encodePayload(data);
    CHECK(nnz > 0);
    // 12 bytes per stored count, 16 per visited pair, 12 per human-action entry, plus a fixed
    // part; nothing proportional to S (no policy yet) let alone S * A * S.
    CHECK(raw.size() <= 512 + 12 * nnz + 16 * level.pairs.size() + 12 * level.human.size() +
                            12 * data.style.size() + 64);
    MESSAGE("2 * 12^4 states, " << nnz << " nonzero counts: " << raw.size() << " bytes raw");
}
