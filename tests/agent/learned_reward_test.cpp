/** @file The learned reward (issue 16): the option zone level's reward features, their
 *  recording, the IRL fit inside a solve, the background worker's copy, and what it learns. */
#include "dodge/agent/background_solver.hpp"
#include "dodge/agent/debug_view.hpp"
#include "dodge/agent/ego_encoder.hpp"
#include "dodge/agent/learning_npc.hpp"
#include "dodge/agent/mdp_level.hpp"
#include "dodge/agent/paper_encoder.hpp"
#include "dodge/agent/reward_features.hpp"
#include "dodge/agent/simulation.hpp"
#include "dodge/control/demonstrators.hpp"
#include "dodge/control/simple_controllers.hpp"
#include "dodge/core/query.hpp"
#include "dodge/persist/save_codec.hpp"
#include "dodge/persist/save_data.hpp"
#include "support/board.hpp"

#include <array>
#include <chrono>
#include <doctest/doctest.h>
#include <string>
#include <thread>

using namespace dodge;
using core::Dir;

namespace {

std::array<double, agent::kRewardFeatures> featuresOf(const core::World& w, int self, bool stood) {
    std::array<double, agent::kRewardFeatures> f{};
    const agent::ZoneGrid zones(w.arena, 2);
    agent::rewardFeatures(w, self, stood, agent::EgoEncoder::takeover(w, self), 12, zones, f);
    return f;
}

agent::AgentConfig learnedConfig() {
    agent::AgentConfig cfg;
    cfg.learnedReward = true;
    return cfg;
}

/** The NPC after `ticks` of FSM training against `demo`, solved once. */
std::unique_ptr<agent::LearningNpc>
trained(const agent::AgentConfig& cfg, const char* demo, std::uint64_t seed, std::int64_t ticks) {
    core::GameConfig gc;
    gc.seed = seed;
    core::World w = core::makeWorld(gc);
    auto npc = std::make_unique<agent::LearningNpc>(cfg, w.arena, seed + 1);
    auto player = control::makeDemonstrator(demo, seed + 2);
    npc->setMode(agent::Mode::Fsm);
    agent::play(w, *player, *npc, npc.get(), ticks);
    npc->computePolicy(w.tick);
    return npc;
}

/** The mean distance in cells `npc`, in mdp mode and no longer learning, keeps over `ticks`
 *  from a walker that does not chase. */
double distanceFromWalker(agent::LearningNpc& npc, std::uint64_t seed, std::int64_t ticks) {
    core::GameConfig gc;
    gc.seed = seed + 100;
    core::World w = core::makeWorld(gc);
    auto walker = control::makeDemonstrator("random", seed + 3);
    npc.setMode(agent::Mode::Mdp);
    double sum = 0;
    std::int64_t n = 0;
    agent::play(
        w, *walker, npc, nullptr, ticks, [&](const core::World& x, const auto&, const auto&) {
            sum += core::manhattan(x.chars[0].pos, x.chars[1].pos);
            ++n;
        });
    return sum / static_cast<double>(n);
}

} // namespace

TEST_CASE("reward features: one distance band, hit, standing, blocked cells and the chance") {
    // The player in the top-left corner, the NPC 3 cells east on its row: a line, 3 cells.
    core::World w = test::worldFromAscii({"@..N......", "..........", "..........", ".........."});
    auto f = featuresOf(w, core::kPlayer, true);
    double bands = 0;
    for (int b = agent::kFeatDist0; b <= agent::kFeatDist15; ++b) {
        bands += f[static_cast<std::size_t>(b)];
    }
    CHECK(bands == 1.0);
    CHECK(f[agent::kFeatDist3] == 1.0);
    CHECK(f[agent::kFeatBlocked] == 0.5); // the walls north and west
    CHECK(f[agent::kFeatStand] == 1.0);
    CHECK(f[agent::kFeatHit] == 0.0);
    CHECK(f[agent::kFeatBallInZone] == 0.0);
    CHECK(f[agent::kFeatChance] == (core::throwingChance(w, core::kPlayer, 12) ? 1.0 : 0.0));
    w.chars[core::kPlayer].hit = true;
    f = featuresOf(w, core::kPlayer, false);
    CHECK(f[agent::kFeatHit] == 1.0);
    CHECK(f[agent::kFeatIncoming] == 0.0); // a hit is its own feature, not also "incoming"
    CHECK(f[agent::kFeatStand] == 0.0);
    // 15 cells or more: the last band.
    const core::World far = test::worldFromAscii({"@.........",
                                                  "..........",
                                                  "..........",
                                                  "..........",
                                                  "..........",
                                                  "..........",
                                                  "..........",
                                                  ".........N"});
    CHECK(featuresOf(far, core::kPlayer, false)[agent::kFeatDist15] == 1.0);
    CHECK(agent::distanceBandOf(0) == 0);
    CHECK(agent::distanceBandOf(8) == 2);
    CHECK(agent::distanceBandOf(40) == 5);
}

TEST_CASE("reward features: the hand-set weights are the hand-set reward over them") {
    agent::RewardWeights rw; // hit 10, near 1, distance 0.5, safe 8 cells, line 1
    const Eigen::VectorXd w = agent::handSetWeights(rw);
    REQUIRE(w.size() == agent::kRewardFeatures);
    CHECK(w(agent::kFeatDist6) == doctest::Approx(0.5 * (1 - 1.0 / 8))); // 7 cells
    CHECK(w(agent::kFeatDist0) == doctest::Approx(0.5 * (1 - 7.0 / 8))); // 1 cell
    CHECK(w(agent::kFeatDist15) == 0.0);                                 // 16 cells: beyond 2x
    CHECK(w(agent::kFeatHit) == -10.0);
    CHECK(w(agent::kFeatBallInZone) == -1.0);
    CHECK(w(agent::kFeatChance) == 1.0);
    CHECK(w(agent::kFeatStand) == 0.0);
    rw.safeCells = 4;
    CHECK(agent::handSetWeights(rw)(agent::kFeatDist3) == doctest::Approx(0.5)); // 4 cells
}

TEST_CASE("learned reward: each option tick's features are stored, one band per tick") {
    // A random walk on a 10 x 6 board, both sides observed: for every (s, o, t) the band
    // features sum to the executions that lasted more than t ticks (one band per tick), and no
    // feature exceeds that.
    const agent::AgentConfig cfg = learnedConfig();
    core::World w = test::worldFromAscii(
        {"..........", "...@......", "..........", "..........", "..........", ".........N"});
    agent::MdpLevel level(
        std::make_unique<agent::PaperEncoder>(w.arena, 2, agent::PaperEncoder::Threat::Incoming),
        agent::RecordRule::Option,
        cfg);
    REQUIRE(level.optionStats().featureCount() == agent::kRewardFeatures);
    control::RandomController a(3);
    control::RandomController b(4);
    for (int t = 0; t < 400; ++t) {
        const core::Command ca = a.decide(w, core::kPlayer);
        const core::Command cb = b.decide(w, core::kNpc);
        level.beginTick(w);
        core::step(w, {core::Command{ca.move, Dir::None}, core::Command{cb.move, Dir::None}});
        level.endTick(w, {ca.move, cb.move}, {true, true});
    }
    const auto& st = level.optionStats();
    double executions = 0;
    for (std::size_t s = 0; s < st.stateCount(); ++s) {
        for (std::size_t o = 0; o < st.optionCount(); ++o) {
            for (std::size_t t = 0; t < st.maxTicks(); ++t) {
                double longer = 0;
                for (std::size_t k = t + 1; k <= st.maxTicks(); ++k) {
                    longer += st.executions(s, o, k);
                }
                double bands = 0;
                for (int f = agent::kFeatDist0; f <= agent::kFeatDist15; ++f) {
                    bands += st.featureAt(s, o, t, static_cast<std::size_t>(f));
                }
                CHECK(bands == doctest::Approx(longer));
                for (std::size_t f = 0; f < st.featureCount(); ++f) {
                    CHECK(st.featureAt(s, o, t, f) <= longer + 1e-12);
                }
                executions += t == 0 ? longer : 0.0;
            }
        }
    }
    CHECK(executions > 100);
    // Under the hand-set reward nothing is recorded.
    agent::MdpLevel fixed(
        std::make_unique<agent::PaperEncoder>(w.arena, 2, agent::PaperEncoder::Threat::Incoming),
        agent::RecordRule::Option,
        agent::AgentConfig{});
    CHECK(fixed.optionStats().featureCount() == 0);
}

TEST_CASE("learned reward: a tight prior keeps the hand-set weights, the danger weights stay "
          "at or below their hand-set cost") {
    agent::AgentConfig tight = learnedConfig();
    tight.rewardPrior = 1e-4;
    const auto npc = trained(tight, "sidestepper", 11, 3000);
    const auto& r = *npc->zoneLevel().solved()->reward;
    CHECK(r.observations > 100);
    CHECK((r.weights - r.handSet).cwiseAbs().maxCoeff() < 1e-3);
    const auto loose = trained(learnedConfig(), "sidestepper", 11, 3000);
    const auto& l = *loose->zoneLevel().solved()->reward;
    CHECK((l.weights - l.handSet).cwiseAbs().maxCoeff() > 0.1); // the data moves them
    // The danger weights cost at least their hand-set cost (the player's incoming balls and hits
    // pushed them up, to +0.5 and -8.9 for this style at 20 000 ticks, before the bounds).
    const Eigen::VectorXd upper = agent::rewardUpperBounds(l.handSet);
    for (int k = 0; k < agent::kRewardFeatures; ++k) {
        CAPTURE(k);
        CHECK(l.weights(k) <= upper(k));
    }
    CHECK(upper(agent::kFeatHit) == doctest::Approx(l.handSet(agent::kFeatHit)));
    CHECK(l.weights(agent::kFeatHit) <= agent::kMaxHitWeight);
    CHECK(l.weights(agent::kFeatIncoming) <= 0);
    CHECK(l.weights(agent::kFeatBallInZone) <= l.handSet(agent::kFeatBallInZone));
    CHECK(l.logLikelihood < 0);
    // The fixed reward has no fit.
    CHECK_FALSE(
        trained(agent::AgentConfig{}, "sidestepper", 11, 1000)->zoneLevel().solved()->reward);
}

TEST_CASE("learned reward: the background worker's fit equals the game's own, bit for bit") {
    // The worker replays the journal's OptionFeature entries into its copy: its solve (fit
    // included, warm from its last fit) must equal solveExperience on the game's own data.
    core::GameConfig gc;
    gc.seed = 8;
    core::World w = core::makeWorld(gc);
    const agent::AgentConfig cfg = learnedConfig();
    agent::LearningNpc npc(cfg, w.arena, 8);
    control::Brawler player(9);
    npc.setMode(agent::Mode::Fsm);
    agent::play(w, player, npc, &npc, 1500);
    npc.computePolicy(w.tick);
    agent::BackgroundSolver solver(npc);
    for (int round = 0; round < 3; ++round) {
        const agent::SolvedPolicy before = *npc.zoneLevel().solved();
        agent::play(w, player, npc, &npc, 300);
        REQUIRE(solver.submit(true, w.tick));
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
        while (!solver.install() && std::chrono::steady_clock::now() < deadline) {
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
        const agent::MdpLevel& zone = npc.zoneLevel();
        REQUIRE(zone.solved()->tickAtSolve == w.tick);
        const agent::SolvedPolicy ref = agent::solveExperience(zone.experience(),
                                                               zone.humanActions(),
                                                               npc.config(),
                                                               true,
                                                               &before.values,
                                                               w.tick,
                                                               nullptr,
                                                               &zone.shape(),
                                                               &zone.optionStats(),
                                                               &*before.reward);
        const agent::SolvedPolicy& got = *zone.solved();
        REQUIRE(got.reward);
        CHECK(got.reward->weights == ref.reward->weights);
        CHECK(got.reward->evaluations == ref.reward->evaluations);
        CHECK(got.values == ref.values);
        CHECK(got.q == ref.q);
    }
}

// What the reward is for: the distance the NPC keeps. Trained on a close fighter (the brawler,
// 4.6 cells from the FSM in training) and on a far runner (the wallrunner, 10.1 cells), each
// NPC then meets a walker that does not chase (the random demonstrator), where it chooses the
// distance itself. The learned reward must set the two NPCs much further apart than the fixed
// one does; the MESSAGE lines print the distances. Labelled slow for the sanitizer build.
TEST_CASE("learned reward: the NPC keeps a close fighter's range closer and a far runner's "
          "further than the fixed reward does" *
          doctest::test_suite("slow")) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
        CAPTURE(seed);
        std::array<double, 2> gap{}; // far runner's distance - close fighter's: fixed, learned
        for (int learned = 0; learned < 2; ++learned) {
            agent::AgentConfig cfg;
            cfg.learnedReward = learned == 1;
            const auto close = trained(cfg, "brawler", seed, 8000);
            const auto far = trained(cfg, "wallrunner", seed, 8000);
            const double dc = distanceFromWalker(*close, seed, 6000);
            const double df = distanceFromWalker(*far, seed, 6000);
            MESSAGE("seed " << seed << std::string{learned ? " learned" : " fixed"}
                            << ": brawler's NPC " << dc << " cells, wallrunner's " << df);
            gap[static_cast<std::size_t>(learned)] = df - dc;
        }
        CHECK(gap[1] > gap[0] + 2.0);
    }
}

TEST_CASE("learned reward: a save keeps the features and the weights, a fixed-reward save "
          "holding features is refused") {
    const auto npc = trained(learnedConfig(), "brawler", 4, 2000);
    core::GameConfig gc;
    gc.seed = 4;
    const persist::SaveData data = persist::capture(*npc, gc);
    const persist::SavedLevel& zone = data.levels.front();
    CHECK(zone.optionFeatures.size() > 100);
    REQUIRE(zone.solved);
    CHECK(zone.solved->rewardWeights.size() == agent::kRewardFeatures);
    const persist::DecodeResult back = persist::decodeFile(persist::encodeFile(data));
    REQUIRE_MESSAGE(back.ok(), back.problem);
    CHECK(back.data->levels.front() == zone);
    const auto again = persist::restore(*back.data, core::makeWorld(gc).arena, 4);
    const auto& a = npc->zoneLevel();
    const auto& b = again->zoneLevel();
    CHECK(b.solved()->reward->weights == a.solved()->reward->weights);
    CHECK(b.solved()->reward->handSet == a.solved()->reward->handSet);
    const auto& sa = a.optionStats();
    const auto& sb = b.optionStats();
    REQUIRE(sb.featureCount() == sa.featureCount());
    for (std::size_t s = 0; s < sa.stateCount(); s += 7) {
        for (std::size_t o = 0; o < sa.optionCount(); ++o) {
            for (std::size_t f = 0; f < sa.featureCount(); ++f) {
                CHECK(sb.featureAt(s, o, 0, f) == sa.featureAt(s, o, 0, f));
            }
        }
    }
    // The same bytes claiming a fixed reward: features without a learned reward.
    persist::SaveData lying = data;
    lying.agent.learnedReward = false;
    lying.levels.front().solved.reset();
    const persist::DecodeResult bad = persist::decodeFile(persist::encodeFile(lying));
    CHECK_FALSE(bad.ok());
    CHECK(bad.problem.find("reward features stored for a level that does not learn its reward") !=
          std::string::npos);
}

TEST_CASE("learned reward: the debug view lists every learned weight beside the hand-set one") {
    const auto npc = trained(learnedConfig(), "brawler", 6, 2000);
    const core::World w = core::makeWorld(core::GameConfig{});
    const agent::DebugSnapshot snap = agent::DebugView().snapshot(*npc, w);
    REQUIRE(snap.learnedReward.size() == 1 + agent::kRewardFeatures);
    CHECK(snap.learnedReward[0].rfind("reward learned from ", 0) == 0);
    const auto& r = *npc->zoneLevel().solved()->reward;
    for (int k = 0; k < agent::kRewardFeatures; ++k) {
        const std::string& item = snap.learnedReward[static_cast<std::size_t>(k) + 1];
        CAPTURE(item);
        CHECK(item.rfind(std::string(agent::rewardFeatureName(k)) + " ", 0) == 0);
        const double moved = r.weights(k) - r.handSet(k);
        CHECK((item.find('^') != std::string::npos) == (moved > 0.05));
        CHECK((item.find("v (") != std::string::npos) == (moved < -0.05));
    }
    const auto fixed = trained(agent::AgentConfig{}, "brawler", 6, 1000);
    CHECK(agent::DebugView().snapshot(*fixed, w).learnedReward.empty());
}
