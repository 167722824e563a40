/** Solving one learned level from its experience (game-free: the agent builds the settings and
 *  the shape from its configuration and encoder). */
#pragma once

#include "dodge/learning/acting_solver.hpp"
#include "dodge/learning/experience.hpp"
#include "dodge/learning/irl.hpp"
#include "dodge/learning/laplace_model.hpp"
#include "dodge/learning/option_stats.hpp"
#include "dodge/learning/policy.hpp"
#include "dodge/learning/rewards.hpp"
#include "dodge/learning/value_iteration.hpp"

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <vector>

namespace dodge::learning {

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

/**
 * What solving a level needs of the agent's configuration (agent::solveSettings builds it from
 * an AgentConfig): the solver, the acting spec's rules, the rotation prior and the learned
 * reward's prior.
 */
struct LevelSolveSettings {
    double gamma = 0.95;
    double epsilon = 1e-6;
    std::optional<double> alpha; ///< nullopt = 1 / |S|
    double rewardImitation = 0;  ///< lambda of the reward term lambda log pi_player
    bool acting = false;         ///< solveActing rather than the paper's value iteration
    bool soft = false;           ///< the soft policy (else greedy)
    double imitationWeight = 0;  ///< beta, the soft policy's prior power
    double valueLoss = 0;        ///< soft policy: per tick of play
    bool fallback = true;
    int confidence = 3;
    double symmetryPrior = 0;
    /** A learned reward (options with handSet.size() features): the hand-set weights (the
     *  prior mean), the prior's standard deviation, the player model's temperature, and the
     *  weights' upper bounds (handSet.size(), +inf where free; empty: none). */
    bool rewardLearned = false;
    Eigen::VectorXd handSet;
    double rewardPrior = 1.0;
    double rewardTemperature = 1.0;
    Eigen::VectorXd rewardUpper;
};

/** A reward learned from the player (issue 16): the option zone level's weights over the reward
 *  features (agent/reward_features.hpp), fitted by fitIrl. */
struct LearnedReward {
    Eigen::VectorXd weights;  ///< K, the learned weights (what the solve used)
    Eigen::VectorXd handSet;  ///< K, the hand-set weights (the prior mean)
    double logLikelihood = 0; ///< of the player's options under the fitted soft policy
    double observations = 0;  ///< the player's options the fit explained (decayed counts)
    int iterations = 0;
    int evaluations = 0;
    bool converged = false;
    /** Where the next fit starts (not saved: a loaded save's first fit starts cold). */
    IrlWarmStart warm;
};

/** The result of the last solve of a level. */
struct SolvedPolicy {
    Eigen::VectorXd values;
    StateActionMatrix q;
    Policy policy;
    std::size_t sweeps = 0;
    /** Which rule stopped the solve: residual is the last sweep's max change (MaxNorm) or span
     *  (Span), and bound = stopBound(stopRule, epsilon, gamma). */
    StopRule stopRule = StopRule::MaxNorm;
    double residual = 0;
    double bound = 0;
    bool converged = false;
    double solveMs = 0; ///< wall-clock, for display only (never in deterministic output)
    /** The acting solver's spec (empty for the paper's solver): what chooseAction() samples
     *  from, exactly what the values were backed up with. */
    ActingSpec spec;
    bool acting() const { return !spec.decide.empty(); }
    /** visits(s, a) when solved, S x A: the confidence test uses what the policy was built on. */
    StateActionMatrix visits;
    std::uint64_t observationsAtSolve = 0;
    std::int64_t tickAtSolve = 0;
    /** The learned reward the values were solved with (settings.rewardLearned); empty: the
     *  hand-set reward. */
    std::optional<LearnedReward> reward;
};

/** `e` with, for each (s, a), up to `weight` pseudo-observations pooled from its images under
 *  the shape's quarter turns (LevelShape::turned), each image's successors turned back; `e`
 *  itself when the shape has none or weight <= 0. */
Experience withSymmetryPrior(const Experience& e, const LevelShape& shape, double weight);

/** Solve one level's experience: the paper's Jacobi value iteration from V = 0 (`fast` false),
 *  or the fast Jacobi span-rule solver (solvePolicy) warm-started from `warm` (`fast` true).
 *  `prebuilt`, when given, is the experience's Laplace model at the config's alpha, already up
 *  to date (the background solver keeps one and updates it row by row); else it is built here. */
SolvedPolicy solveExperience(const Experience& experience,
                             const StateActionMatrix& humanActions,
                             const LevelSolveSettings& config,
                             bool fast,
                             const Eigen::VectorXd* warm,
                             std::int64_t tick,
                             const LaplaceModel* prebuilt = nullptr,
                             const LevelShape* shape = nullptr,
                             const OptionStats* options = nullptr,
                             const LearnedReward* previousReward = nullptr,
                             int rewardIterations = -1);
/**
 * The option zone level's learned reward (config.rewardLearned, options with features;
 * `phi` = optionFeatures(options, gamma), which the solve then weighs by the result):
 * maximum causal entropy IRL of the player's option counts on the level's model, every
 * non-threatened state deciding over its feasible options at config.rewardTemperature, no
 * pi_player prior in the fit (the reward alone explains the player: no double imitation), the
 * Gaussian prior N(config.handSet, rewardPrior^2) and the weights at most config.rewardUpper.
 * From `previous` (warm: its weights, values and adjoint), or cold; `maxIterations` -1 =
 * kWarmIrlIterations when warm, kColdIrlIterations when cold.
 */
LearnedReward fitLevelReward(const LaplaceModel& model,
                             const StateActionMatrix& humanActions,
                             const LevelSolveSettings& config,
                             const LevelShape& shape,
                             const FeatureMatrix& phi,
                             const StateActionMatrix& discounts,
                             const LearnedReward* previous,
                             int maxIterations = -1);

/**
 * The acting solver's spec for one level (config.acting): per state, Decide over the feasible
 * actions (only those tried before, with the fallback on and a confident state), or Follow the
 * NPC's own observed moves (the FSM's, when the fallback decides or another level steers), or
 * the Forced takeover. The prior is the player's frequencies with a back-off (state, then the
 * state's situation, then overall, then uniform: never zero), to the power
 * config.imitationWeight (soft policy).
 */
ActingSpec actingSpec(const Experience& experience,
                      const StateActionMatrix& humanActions,
                      const LevelSolveSettings& config,
                      const LevelShape& shape,
                      const OptionStats* options = nullptr);
/** Folded discounts and option rewards of a level: gamma and the observed means for a
 *  one-tick level (options null); E[gamma^k] with a Laplace prior of the option's mean
 *  duration, and E[sum gamma^t r_t], for the option zone level. */
StateActionMatrix levelDiscounts(const Experience& experience,
                                 const OptionStats* options,
                                 double gamma,
                                 double alpha);

} // namespace dodge::learning
