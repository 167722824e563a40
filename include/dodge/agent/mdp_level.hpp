/** One learned MDP over one state encoder: what it observed, and the policy solved from it. */
#pragma once

#include "dodge/agent/agent_config.hpp"
#include "dodge/agent/model_divergence.hpp"
#include "dodge/agent/reward_features.hpp"
#include "dodge/agent/state_encoder.hpp"
#include "dodge/core/rng.hpp"
#include "dodge/learning/acting_solver.hpp"
#include "dodge/learning/experience.hpp"
#include "dodge/learning/irl.hpp"
#include "dodge/learning/laplace_model.hpp"
#include "dodge/learning/option_stats.hpp"
#include "dodge/learning/policy.hpp"
#include "dodge/learning/rewards.hpp"
#include "dodge/learning/value_iteration.hpp"

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <optional>

namespace dodge::agent {

inline constexpr int kActions = 4;       ///< N, E, S, W
inline constexpr int kOptionActions = 5; ///< option zone level: go N, E, S, W; hold (or takeover)
inline constexpr int kHold = 4;          ///< the hold option (the takeover in threatened states)
inline constexpr int kMaxHoldTicks = 64; ///< upper bound of AgentConfig::holdTicks
/** L-BFGS-B iterations of a learned reward's first fit and of each update after it. */
inline constexpr int kColdIrlIterations = 100;
inline constexpr int kWarmIrlIterations = 5;

/**
 * What a level's states allow, fixed by its encoder (immutable after construction, so a worker
 * thread may read it): which actions can be executed where, who acts in each state, and a
 * coarse situation per state for the player prior's back-off.
 */
struct LevelShape {
    enum Role : std::uint8_t {
        Decide, ///< the level's policy acts here
        Follow, ///< something else moves (ego level, no ball coming): back up the NPC's own moves
        Forced, ///< one action only (option zone level, threatened: the takeover, kHold)
    };
    int states = 0;
    int actions = 0;
    std::vector<std::uint8_t> feasible; ///< S x A: the action can be executed in s
    std::vector<Role> role;             ///< S
    std::vector<int> situation;         ///< S: coarse class for the prior back-off
    int situations = 1;
    /** S x 3: the state after 1, 2, 3 quarter turns clockwise, actions N E S W turning with it
     *  (EgoEncoder::turned); empty when the level has no such symmetry (the zone level). */
    std::vector<int> turned;
};

/** A reward learned from the player (issue 16): the option zone level's weights over the reward
 *  features (agent/reward_features.hpp), fitted by learning::fitIrl. */
struct LearnedReward {
    Eigen::VectorXd weights;  ///< K, the learned weights (what the solve used)
    Eigen::VectorXd handSet;  ///< K, the hand-set weights (the prior mean)
    double logLikelihood = 0; ///< of the player's options under the fitted soft policy
    double observations = 0;  ///< the player's options the fit explained (decayed counts)
    int iterations = 0;
    int evaluations = 0;
    bool converged = false;
    /** Where the next fit starts (not saved: a loaded save's first fit starts cold). */
    learning::IrlWarmStart warm;
};

/** The result of the last solve of a level. */
struct SolvedPolicy {
    Eigen::VectorXd values;
    learning::StateActionMatrix q;
    learning::Policy policy;
    std::size_t sweeps = 0;
    /** Which rule stopped the solve: residual is the last sweep's max change (MaxNorm) or span
     *  (Span), and bound = learning::stopBound(stopRule, epsilon, gamma). */
    learning::StopRule stopRule = learning::StopRule::MaxNorm;
    double residual = 0;
    double bound = 0;
    bool converged = false;
    double solveMs = 0; ///< wall-clock, for display only (never in deterministic output)
    /** The acting solver's spec (empty for the paper's solver): what chooseAction() samples
     *  from, exactly what the values were backed up with. */
    learning::ActingSpec spec;
    bool acting() const { return !spec.decide.empty(); }
    /** visits(s, a) when solved, S x A: the confidence test uses what the policy was built on. */
    learning::StateActionMatrix visits;
    std::uint64_t observationsAtSolve = 0;
    std::int64_t tickAtSolve = 0;
    /** The learned reward the values were solved with (AgentConfig::rewardLearned()); empty:
     *  the hand-set reward. */
    std::optional<LearnedReward> reward;
};

/**
 * S x A counts that fade in O(1), as learning::Experience does: the true value is stored * scale,
 * a decay multiplies the scale only (the stored values are renormalised when it gets tiny). The
 * game's level and the background worker's copy apply the same operations in the same order, so
 * both read the same bits.
 */
class FadingCounts {
public:
    FadingCounts() = default;
    FadingCounts(Eigen::Index S, Eigen::Index A)
        : stored_(learning::StateActionMatrix::Zero(S, A)) {}
    void add(Eigen::Index s, Eigen::Index a, double n) { stored_(s, a) += n / scale_; }
    void decay(double factor) {
        scale_ *= factor;
        if (scale_ < 1e-150) {
            stored_ *= scale_;
            scale_ = 1.0;
        }
    }
    void clear() {
        stored_.setZero();
        scale_ = 1.0;
    }
    void assign(const learning::StateActionMatrix& values) {
        stored_ = values;
        scale_ = 1.0;
    }
    /** The true counts (a copy: read at solve and save time, never per tick). */
    learning::StateActionMatrix values() const {
        return scale_ == 1.0 ? stored_ : learning::StateActionMatrix(stored_ * scale_);
    }
    double operator()(Eigen::Index s, Eigen::Index a) const { return stored_(s, a) * scale_; }

private:
    learning::StateActionMatrix stored_;
    double scale_ = 1.0;
};

/** One change to a level's experience, replayed by a background solver on its own copy. */
struct JournalEntry {
    /** OptionReward: reward `value` at tick s1 of an option execution of (s, a); OptionEnd:
     *  that execution lasted s1 ticks (its transition comes as a Transition entry). */
    enum class Kind : std::uint8_t {
        Transition,
        HumanAction,
        Decay,
        Clear,
        OptionReward,
        OptionEnd,
        OptionFeature ///< feature `feature` = `value` at tick s1 of an execution of (s, a)
    };
    Kind kind = Kind::Transition;
    std::uint8_t level = 0;
    std::uint8_t feature = 0;
    std::uint32_t s = 0;
    std::uint32_t a = 0;
    std::uint32_t s1 = 0;
    double value = 0; ///< reward (Transition) or factor (Decay)
};

/** `e` with, for each (s, a), up to `weight` pseudo-observations pooled from its images under
 *  the shape's quarter turns (LevelShape::turned), each image's successors turned back; `e`
 *  itself when the shape has none or weight <= 0. */
learning::Experience
withSymmetryPrior(const learning::Experience& e, const LevelShape& shape, double weight);

/** Solve one level's experience: the paper's Jacobi value iteration from V = 0 (`fast` false),
 *  or the fast Jacobi span-rule solver (solvePolicy) warm-started from `warm` (`fast` true).
 *  `prebuilt`, when given, is the experience's Laplace model at the config's alpha, already up
 *  to date (the background solver keeps one and updates it row by row); else it is built here. */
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
 * The option zone level's learned reward (config.rewardLearned(), options with features;
 * `phi` = learning::optionFeatures(options, gamma), which the solve then weighs by the result):
 * maximum causal entropy IRL of the player's option counts on the level's model, every
 * non-threatened state deciding over its feasible options at config.rewardTemperature, no
 * pi_player prior in the fit (the reward alone explains the player: no double imitation), the
 * Gaussian prior N(handSetWeights, rewardPrior^2) and the danger weights bounded above by
 * rewardUpperBounds (a ball in the zone, a ball coming and a hit cost at least their hand-set
 * cost). From `previous` (warm: its weights, values and adjoint), or cold; `maxIterations` -1 =
 * kWarmIrlIterations when warm, kColdIrlIterations when cold.
 */
LearnedReward fitLevelReward(const learning::LaplaceModel& model,
                             const learning::StateActionMatrix& humanActions,
                             const AgentConfig& config,
                             const LevelShape& shape,
                             const learning::FeatureMatrix& phi,
                             const learning::StateActionMatrix& discounts,
                             const LearnedReward* previous,
                             int maxIterations = -1);
/** Apply a journal entry to an experience copy (`options` may be null for a level without). */
void applyJournal(const JournalEntry& entry,
                  learning::Experience& experience,
                  FadingCounts& humanActions,
                  learning::OptionStats* options = nullptr);

/**
 * The acting solver's spec for one level (config.actingSolver()): per state, Decide over the
 * feasible actions (only those tried before, with the fallback on and a confident state), or
 * Follow the NPC's own observed moves (the FSM's, when the fallback decides or another level
 * steers), or the Forced takeover. The prior is the player's frequencies with a back-off
 * (state, then the state's situation, then overall, then uniform: never zero), to the power
 * config.imitationWeight().
 */
learning::ActingSpec actingSpec(const learning::Experience& experience,
                                const learning::StateActionMatrix& humanActions,
                                const AgentConfig& config,
                                const LevelShape& shape,
                                const learning::OptionStats* options = nullptr);
/** Folded discounts and option rewards of a level: gamma and the observed means for a
 *  one-tick level (options null); E[gamma^k] with a Laplace prior of the option's mean
 *  duration, and E[sum gamma^t r_t], for the option zone level. */
learning::StateActionMatrix levelDiscounts(const learning::Experience& experience,
                                           const learning::OptionStats* options,
                                           double gamma,
                                           double alpha);

/**
 * Observation and solving for one encoder. Two observation streams (side 0 = the player seen as
 * self, role-swapped; side 1 = the NPC itself) feed one frequency matrix, since the encoder is
 * the same whoever is self. Recording never allocates per tick in steady state.
 */
class MdpLevel {
public:
    MdpLevel(std::unique_ptr<StateEncoder> encoder, RecordRule rule, const AgentConfig& config);

    const StateEncoder& encoder() const { return *encoder_; }
    /** The reward weights this level records with: the configuration's, the throwing-chance
     *  bonus only at the option zone level. */
    RewardWeights levelRewards() const;
    int numStates() const { return encoder_->numStates(); }
    /** 5 for the option zone level (kOptionActions), else 4. */
    int numActions() const { return rule_ == RecordRule::Option ? kOptionActions : kActions; }
    const LevelShape& shape() const { return shape_; }
    /** The shape of a level over `encoder` recorded by `rule` (what shape() returns). */
    static LevelShape makeShape(const StateEncoder& encoder, RecordRule rule);
    /** The option statistics (empty unless the level records options). */
    const learning::OptionStats& optionStats() const { return options_; }
    learning::OptionStats& optionStats() { return options_; }
    RecordRule recordRule() const { return rule_; }
    double alpha() const;

    /** Call before core::step with the world as it is. */
    void beginTick(const core::World& world);
    /** The state of `side` that beginTick encoded (-1 before the first). */
    int stateBefore(int side) const { return before_[static_cast<std::size_t>(side)]; }
    /** Call after core::step; `moves` are this tick's moves of player and NPC. */
    void endTick(const core::World& world,
                 const std::array<core::Dir, 2>& moves,
                 const std::array<bool, 2>& observeSide);
    /** Forget open segments (a new match starts: no transition spans the restart). */
    void breakSegments();
    /** Forget the states endTick() encoded: the world was edited between ticks (TickDriver). */
    void forgetEncoding() { after_ = {}; }

    /** Build the Laplace model from the counts and run value iteration (the paper's Jacobi). */
    /** `rewardIterations` (a learned reward only): the fit's L-BFGS-B budget; -1 = auto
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
    core::Dir act(int s, bool fallback) const;
    /**
     * The action to take in s as an index (0..numActions()-1), or -1 when the policy does not
     * decide there (no policy, not confident, a Follow or Forced state: the caller's fallback).
     * For the paper's solver this is act(). For the acting solver it samples the acting
     * distribution of the solve (drawing from `rng` only when more than one action has
     * probability > 0).
     */
    int chooseAction(int s, bool fallback, core::Rng& rng, int previous = -1) const;
    /** The acting distribution in s (numActions() entries; all zero where the policy does not
     *  decide). `previous`: the option self ran just before (a go 0..3 that ended by entering
     *  this zone), or -1; with one, the prior is weighted by persistence() (option level only). */
    std::array<double, kOptionActions> actionDistribution(int s, int previous = -1) const;

    /** How the next option relates to a go-d just ended: the same way, back, a turn, a hold. */
    enum Relation : std::uint8_t { Same, Back, Turn, Stop, kRelations };
    static Relation relation(int previous, int option);
    /**
     * The player's persistence at the option level: for relation rel, (seen + 1) / (expected + 1),
     * where seen counts the player's options that followed a go-d in that relation and expected
     * sums, over the same decisions, the probability its own per-state frequencies (smoothed
     * human-action counts over the feasible options) gave that relation. Above 1: the player
     * keeps (or reverses) its way more than its state-by-state habits explain; the zone state
     * cannot carry that (it holds no heading), so the acting prior carries it.
     */
    double persistence(Relation rel) const;
    /** Seen and expected counts per relation (for saves). */
    const std::array<double, 2 * kRelations>& persistenceCounts() const { return persist_; }
    /** Replace them (a loader): false, and nothing changed, when a count is negative or not
     *  finite. */
    bool setPersistenceCounts(const std::array<double, 2 * kRelations>& counts);
    bool confident(int s) const;
    double stateVisits(int s) const;

    const learning::Experience& experience() const { return experience_; }
    learning::Experience& experience() { return experience_; }
    /** Counts of the human's (side 0) actions per (s, a): the imitation term's demonstrator. */
    learning::StateActionMatrix humanActions() const { return humanActions_.values(); }
    const FadingCounts& humanCounts() const { return humanActions_; }
    /** For loaders and copies: replace the human-action counts. */
    void setHumanActions(const learning::StateActionMatrix& counts) {
        humanActions_.assign(counts);
    }
    const std::optional<SolvedPolicy>& solved() const { return solved_; }
    void setSolved(SolvedPolicy p) { solved_ = std::move(p); }
    void clear();
    void decay(double factor);

    /** Mirror every change into `journal` (tagged with `levelIndex`), for a background solver. */
    void setJournal(std::vector<JournalEntry>* journal, int levelIndex) {
        journal_ = journal;
        levelIndex_ = static_cast<std::uint8_t>(levelIndex);
    }
    /** How far the model has moved since the last markSolving(). */
    double divergence() const { return divergence_.divergence(experience_, alpha()); }
    std::size_t changedPairs() const { return divergence_.changedPairs(); }
    /** The current model is being solved: count changes from now on. */
    void markSolving() { divergence_.reset(); }

private:
    struct Segment {
        int start = -1; ///< state at the start of the open segment, -1 = none
        int action = -1;
        double rewardSum = 0; ///< non-hit reward summed over the segment's ticks
        double hitReward = 0; ///< hit penalties, counted in full
        int ticks = 0;
    };
    /** An option execution being cut from one side's trajectory. */
    struct OptionSegment {
        int start = -1; ///< state where it started, -1 = none
        int zone = -1;  ///< self's zone there
        bool takeover = false;
        int lastMove = -1;
        int ticks = 0;
        std::array<double, kMaxHoldTicks> rewards{};
        /** Per tick, the reward features (kRewardFeatures each) when the level records them. */
        std::array<double, static_cast<std::size_t>(kMaxHoldTicks) * kRewardFeatures> features{};
    };

    void record(int s, int a, int s1, double reward);
    void
    recordOptionTick(int side, int s0, int s1, double r, core::Dir move, const core::World& world);
    void recordOption(int side, int s, int o, int s1, const OptionSegment& seg);
    void journal(JournalEntry::Kind kind, int s, int a, int s1, double value, int feature = 0) {
        if (journal_ != nullptr) {
            journal_->push_back({kind,
                                 levelIndex_,
                                 static_cast<std::uint8_t>(feature),
                                 static_cast<std::uint32_t>(s),
                                 static_cast<std::uint32_t>(a),
                                 static_cast<std::uint32_t>(s1),
                                 value});
        }
    }

    std::unique_ptr<StateEncoder> encoder_;
    RecordRule rule_;
    LevelShape shape_;
    const AgentConfig* config_;
    learning::Experience experience_;
    FadingCounts humanActions_; ///< O(1) decay (--half-life decays every tick)
    std::array<int, 2> before_{-1, -1};
    /** The states endTick() encoded (-1 = not encoded), reused by the next beginTick() when the
     *  world is unchanged since: encoding is most of the cost of observing. An edit between ticks
     *  goes through the driver, which calls forgetEncoding() (agent::TickDriver); the
     *  fingerprint below is a second guard against a direct caller's edit. */
    struct EncodedAfter {
        bool valid = false;
        std::int64_t tick = -1;
        std::int64_t matchTick = -1;
        int match = -1;
        std::array<core::Vec2, 2> pos{};
        std::size_t balls = 0;
        std::array<int, 2> state{-1, -1};
        bool matches(const core::World& w) const;
    };
    EncodedAfter after_;
    std::array<Segment, 2> segments_{};
    std::array<OptionSegment, 2> optionSegments_{};
    std::array<double, 2 * kRelations> persist_{}; ///< seen[4], expected[4]
    int playerLastGo_ = -1; ///< the player's last calm go option (-1: none, a hold, a takeover)
    learning::OptionStats options_;
    std::optional<SolvedPolicy> solved_;
    ModelDivergence divergence_;
    std::vector<JournalEntry>* journal_ = nullptr;
    std::uint8_t levelIndex_ = 0;
};

} // namespace dodge::agent
