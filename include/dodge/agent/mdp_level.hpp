/** One learned MDP over one state encoder: what it observed, and the policy solved from it. */
#pragma once

#include "dodge/agent/agent_config.hpp"
#include "dodge/agent/encoding_cache.hpp"
#include "dodge/agent/level_policy.hpp"
#include "dodge/agent/level_recorder.hpp"
#include "dodge/agent/reward_features.hpp"
#include "dodge/agent/state_encoder.hpp"
#include "dodge/core/rng.hpp"
#include "dodge/learning/level_journal.hpp"
#include "dodge/learning/level_solve.hpp"
#include "dodge/learning/model_divergence.hpp"

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

namespace dodge::agent {

// The game-free parts of a level live in learning (level_journal.hpp, level_solve.hpp,
// model_divergence.hpp); the agent names them as before.
using learning::FadingCounts;
using learning::JournalEntry;
using learning::kColdIrlIterations;
using learning::kWarmIrlIterations;
using learning::LearnedReward;
using learning::levelDiscounts;
using learning::LevelShape;
using learning::SolvedPolicy;
using learning::withSymmetryPrior;

/** What solving a level needs of `config` (the learned reward's prior: the hand-set weights
 *  over the reward features, the danger weights bounded by rewardUpperBounds). */
learning::LevelSolveSettings solveSettings(const AgentConfig& config);
/** learning::solveExperience with solveSettings(config). */
SolvedPolicy solveExperience(const learning::Experience& experience,
                             const learning::StateActionMatrix& humanActions,
                             const AgentConfig& config,
                             bool fast,
                             const Eigen::VectorXd* warm,
                             std::int64_t tick,
                             const learning::LaplaceModel* prebuilt = nullptr,
                             const LevelShape* shape = nullptr,
                             const learning::OptionStats* options = nullptr,
                             const LearnedReward* previousReward = nullptr,
                             int rewardIterations = -1);

/**
 * One level, composed of parts with one job each: the encoding cache (EncodingCache), the record
 * rules (LevelRecorder), the counts (learning::LevelCounts, changed only by journal entries),
 * the divergence since the last solve (learning::ModelDivergence), the solve
 * (learning::solveExperience) and acting on its result with the fallback (LevelPolicy). Every
 * change to the counts is one journal entry, applied here and mirrored to a background solver.
 */
class MdpLevel final : private LevelRecorder::Sink {
public:
    MdpLevel(std::unique_ptr<StateEncoder> encoder, RecordRule rule, const AgentConfig& config);
    MdpLevel(const MdpLevel&) = delete;
    MdpLevel& operator=(const MdpLevel&) = delete;

    const StateEncoder& encoder() const { return *encoder_; }
    /** The reward weights this level records with: the configuration's, the throwing-chance
     *  bonus only at the option zone level. */
    RewardWeights levelRewards() const { return recorder_.levelRewards(); }
    int numStates() const { return encoder_->numStates(); }
    /** 5 for the option zone level (kOptionActions), else 4. */
    int numActions() const { return rule_ == RecordRule::Option ? kOptionActions : kActions; }
    const LevelShape& shape() const { return shape_; }
    /** The shape of a level over `encoder` recorded by `rule` (what shape() returns). */
    static LevelShape makeShape(const StateEncoder& encoder, RecordRule rule);
    /** The option statistics (empty unless the level records options). */
    const learning::OptionStats& optionStats() const { return counts_.options; }
    learning::OptionStats& optionStats() { return counts_.options; }
    RecordRule recordRule() const { return rule_; }
    double alpha() const;

    /** Call before core::step with the world as it is. */
    void beginTick(const core::World& world) { cache_.beginTick(world, *encoder_); }
    /** The state of `side` that beginTick encoded (-1 before the first). */
    int stateBefore(int side) const { return cache_.before(side); }
    /** Call after core::step; `moves` are this tick's moves of player and NPC. */
    void endTick(const core::World& world,
                 const std::array<core::Dir, 2>& moves,
                 const std::array<bool, 2>& observeSide) {
        recorder_.endTick(world, moves, observeSide, cache_, *this);
    }
    /** Forget open segments (a new match starts: no transition spans the restart). */
    void breakSegments();
    /** Forget the states endTick() encoded: the world was edited between ticks (TickDriver). */
    void forgetEncoding() { cache_.forget(); }

    /** Build the Laplace model from the counts and run value iteration (the paper's Jacobi).
     *  `rewardIterations` (a learned reward only): the fit's L-BFGS-B budget; -1 = auto
     *  (kColdIrlIterations for a first fit, kWarmIrlIterations for an update). The game's
     *  first solve on its own thread uses the warm budget: the background solver refines. */
    void solve(std::int64_t tick, int rewardIterations = -1);
    /** The rewards the solver uses: observed means plus the imitation term. */
    learning::Rewards solverRewards() const;
    learning::LaplaceModel model() const;
    learning::ValueIterationSettings solverSettings() const;

    /**
     * The policy's action in s; None when no policy exists. With fallback, the action is the
     * best-Q action among those tried in s before the solve, and None (the FSM decides) when s
     * had fewer than `confidence` visits. Why: under a Laplace prior an untried action's Q is
     * the prior's average value, which in a game where every visited state carries the risk of
     * future hits is higher than any tried action's, so the raw argmax walks into balls it has
     * never seen hit anyone.
     */
    core::Dir act(int s, bool fallback) const { return policy_.act(s, fallback); }
    /**
     * The action to take in s as an index (0..numActions()-1), or -1 when the policy does not
     * decide there (no policy, not confident, a Follow or Forced state: the caller's fallback).
     * For the paper's solver this is act(). For the acting solver it samples the acting
     * distribution of the solve (drawing from `rng` only when more than one action has
     * probability > 0).
     */
    int chooseAction(int s, bool fallback, core::Rng& rng, int previous = -1) const {
        return policy_.chooseAction(s, fallback, rng, previous);
    }
    /** The acting distribution in s (numActions() entries; all zero where the policy does not
     *  decide). `previous`: the option self ran just before (a go 0..3 that ended by entering
     *  this zone), or -1; with one, the prior is weighted by persistence() (option level only). */
    std::array<double, kOptionActions> actionDistribution(int s, int previous = -1) const {
        return policy_.actionDistribution(s, previous);
    }

    /** How the next option relates to a go-d just ended: the same way, back, a turn, a hold. */
    using Relation = LevelRecorder::Relation;
    using enum LevelRecorder::Relation;
    static Relation relation(int previous, int option) {
        return LevelRecorder::relation(previous, option);
    }
    /**
     * The player's persistence at the option level: for relation rel, (seen + 1) / (expected + 1),
     * where seen counts the player's options that followed a go-d in that relation and expected
     * sums, over the same decisions, the probability its own per-state frequencies (smoothed
     * human-action counts over the feasible options) gave that relation. Above 1: the player
     * keeps (or reverses) its way more than its state-by-state habits explain; the zone state
     * cannot carry that (it holds no heading), so the acting prior carries it.
     */
    double persistence(Relation rel) const { return recorder_.persistence(rel); }
    /** Seen and expected counts per relation (for saves). */
    const std::array<double, 2 * kRelations>& persistenceCounts() const {
        return recorder_.persistenceCounts();
    }
    /** Replace them (a loader): false, and nothing changed, when a count is negative or not
     *  finite. */
    bool setPersistenceCounts(const std::array<double, 2 * kRelations>& counts) {
        return recorder_.setPersistenceCounts(counts);
    }
    bool confident(int s) const { return policy_.confident(s); }
    double stateVisits(int s) const;

    const learning::Experience& experience() const { return counts_.experience; }
    learning::Experience& experience() { return counts_.experience; }
    /** Counts of the human's (side 0) actions per (s, a): the imitation term's demonstrator. */
    learning::StateActionMatrix humanActions() const { return counts_.humanActions.values(); }
    const FadingCounts& humanCounts() const { return counts_.humanActions; }
    /** For loaders and copies: replace the human-action counts. */
    void setHumanActions(const learning::StateActionMatrix& counts) {
        counts_.humanActions.assign(counts);
    }
    /** Everything counted (what a background solver copies). */
    const learning::LevelCounts& counts() const override { return counts_; }
    const std::optional<SolvedPolicy>& solved() const { return policy_.solved(); }
    void setSolved(SolvedPolicy p) { policy_.set(std::move(p)); }
    void clear();
    void decay(double factor);

    /** Mirror every change into `journal` (tagged with `levelIndex`), for a background solver. */
    void setJournal(std::vector<JournalEntry>* journal, int levelIndex) {
        journal_ = journal;
        levelIndex_ = static_cast<std::uint8_t>(levelIndex);
    }
    /** How far the model has moved since the last markSolving(). */
    double divergence() const { return divergence_.divergence(counts_.experience, alpha()); }
    std::size_t changedPairs() const { return divergence_.changedPairs(); }
    /** The current model is being solved: count changes from now on. */
    void markSolving() { divergence_.reset(); }

private:
    /** The one way the counts change: noted by the divergence, mirrored to the journal, applied. */
    void apply(const JournalEntry& entry) override;

    std::unique_ptr<StateEncoder> encoder_;
    RecordRule rule_;
    LevelShape shape_;
    const AgentConfig* config_;
    learning::LevelCounts counts_;
    EncodingCache cache_;
    LevelRecorder recorder_;
    LevelPolicy policy_;
    learning::ModelDivergence divergence_;
    std::vector<JournalEntry>* journal_ = nullptr;
    std::uint8_t levelIndex_ = 0;
};

} // namespace dodge::agent
