/** Everything that configures the learning NPC (saved with what it learned). */
#pragma once

#include "dodge/agent/state_encoder.hpp"
#include "dodge/control/fsm_controller.hpp"

#include <cmath>
#include <optional>
#include <string>
#include <string_view>

namespace dodge::agent {

/** Who drives the NPC. fsm = training; the others need a computed policy. */
enum class Mode { Fsm, Mdp, MdpFsm, Hybrid };

/** Which state design: the paper's zones, or ours (egocentric cells + zone-level goals). */
enum class StateKind { Paper, Ego };

/**
 * When a transition is recorded. Tick: every tick in which self moved. Change: when self's state
 * index changes (the action is self's last move in the segment; the reward is the segment's mean
 * plus every hit in full). Recording every tick at zone level teaches "stay where you are" (most
 * ticks never leave the zone), which is why the zone level defaults to Change.
 * Option (zone level only, the ego design's default): both sides' trajectories are cut into the
 * options the NPC executes (go to the neighbouring zone N/E/S/W, hold in this zone, and in a
 * threatened state the egocentric level's takeover), by the executor's own end rules, and the
 * zone level becomes a semi-MDP over them (see MdpLevel).
 */
enum class RecordRule { Tick, Change, Option };

/** How a learned level picks its action: the argmax (the paper), or the stochastic policy that
 *  imitates the player where it costs little (learning::actingDistribution). */
enum class PolicyKind { Greedy, Soft };

/** Whose moves are observed: the NPC's own, the human's role-swapped, or both. */
enum class Source { Own, Human, Both };

struct AgentConfig {
    StateKind state = StateKind::Ego;
    int zones = 5;
    bool egoOpponent = false; ///< add the opponent's direction and distance band to the ego state
    /** When the zone level records; nullopt = the state's own rule (zoneRecordRule()): change
     *  for the paper's state (as in the paper), option for ego, whose zone level is a semi-MDP
     *  over the options its executor runs. */
    std::optional<RecordRule> zoneRecord;
    RecordRule egoRecord = RecordRule::Tick;
    Source source = Source::Both;
    /** Laplace prior per successor; nullopt = 1 / |S| (a prior as heavy as one observation). */
    std::optional<double> alpha;
    double gamma = 0.95;
    double epsilon = 1e-6;
    /** beta, the weight of log pi_player(a|s). Greedy policy: the reward term of
     *  R'(s,a) = R(s,a) + beta log pi_player(a|s). Soft policy: pi ∝ pi_player^beta exp(Q/tau),
     *  the same term applied where the action is chosen instead of folded into the values
     *  (a reward term lambda gives exp(Q/tau) the factor pi^(lambda/tau): beta = lambda / tau).
     *  nullopt = auto: 0 for greedy (the paper), 1 for soft (imitationWeight()). */
    std::optional<double> imitation;
    /** nullopt = auto: greedy for the paper's state, soft for ego (policyKind()). */
    std::optional<PolicyKind> policy;
    /** Soft policy: the most it may lose in expected Q against the best action, in reward
     *  units per tick of play (a decision of the option level may lose this times the options'
     *  mean duration); sets each state's temperature. */
    double valueLoss = 0.02;
    int holdTicks = 8; ///< option zone level: a hold (and a takeover segment) lasts at most this
    double halfLife = 0.0; ///< ticks; 0 = never fade old observations
    bool fallback = true;  ///< use the FSM in states the policy has barely seen
    /** Under the ego level's takeover, keep a ripening throwing chance while standing is safe
     *  (LearningNpc::holdFire); does not change what is learned. */
    bool returnFire = true;
    /** Ticks without a throw by either side after which the option level hands calm movement
     *  to the FSM (which seeks a throwing line) until someone throws: no stalemates. 0 = never. */
    int engageTicks = 60;
    /** The hold option moves about in the player's calm style (CalmStyle) once it has been
     *  seen, instead of patrolling the zone; does not change what is learned. */
    bool calmStyle = true;
    /** The option level weighs its next option by the player's persistence (MdpLevel::
     *  persistence); does not change what is learned. */
    bool persistence = true;
    int confidence = 3;    ///< visits of a state before its policy is trusted
    int replan = 20;       ///< ticks between zone goals (mdp-fsm, and ego's zone level)
    double mdpShare = 0.9; ///< hybrid: share of ticks the MDP steers
    /** Share of learned-mode moves replaced by a late reaction (difficulty) at a level score:
     *  the NPC does again what it did last tick instead of the decided move. The dynamic
     *  difficulty doubles it per point the NPC leads the match and halves it per point behind,
     *  scales the FSM helper's own mistake rate the same way (never above it), and delays the
     *  NPC's throws a tick per point of lead (LearningNpc::decide). 0 = no difficulty at all.
     *  0.085: the keyboard-model bot then wins at least 35% of its first matches
     *  (tests/control/keyboard_model_test.cpp prints the record); from 0.1 reactionTicks()
     *  adds a tick (which loses the NPC nearly every first match). */
    double mistakes = 0.085;
    /** A difficulty mistake is a random step (the rule before the late reaction, kept for the
     *  experiment that compares them), not last tick's move again. Not saved. */
    bool randomMistakes = false;
    /** In a stand-off (nobody threw for twice engageTicks), the ticks a throw chance out of sight
     *  is remembered, so that one that flickers ripens (FsmController::throwFor's `memory`);
     *  0 = forgotten at once, as before. Not saved. */
    int chanceMemory = 2;
    /** The ego level's rotation prior: up to this many pseudo-observations per (state, action)
     *  from the same situation turned by quarter turns (withSymmetryPrior); 0 = none. */
    double symmetryPrior = 3;
    /** The option zone level's reward: false = the hand-set one (`rewards`); true = learned
     *  from the player's role-swapped options by maximum causal entropy IRL over the reward
     *  features (agent/reward_features.hpp), with the hand-set weights as the prior mean
     *  (issue 16, docs/IRL.md). The level records the features only when this is on. */
    bool learnedReward = false;
    /** Learned reward: the Gaussian prior's standard deviation around the hand-set weights. */
    double rewardPrior = 1.0;
    /** Learned reward: the temperature of the player model the weights are fitted under, in
     *  reward units (the weights' scale; docs/IRL.md says why not the acting policy's). */
    double rewardTemperature = 1.0;
    RewardWeights rewards;
    control::FsmController::Params fsm;
    /** Fair throwing (issue 12): ticks between seeing a throw chance and taking it, set by the
     *  difficulty with the mistake share: the FSM's reaction (fsm.reactionTicks) plus one tick
     *  per full 10% of `mistakes`, so + / - change both. */
    int reactionTicks() const {
        return fsm.reactionTicks + static_cast<int>(std::floor(mistakes * 10.0 + 1e-9));
    }
    /** The zone level's record rule in effect. */
    RecordRule zoneRecordRule() const {
        return zoneRecord.value_or(state == StateKind::Paper ? RecordRule::Change
                                                             : RecordRule::Option);
    }
    /** The zone level is a semi-MDP over options. */
    bool zoneOptions() const {
        return state == StateKind::Ego && zoneRecordRule() == RecordRule::Option;
    }
    PolicyKind policyKind() const {
        return policy.value_or(state == StateKind::Paper ? PolicyKind::Greedy : PolicyKind::Soft);
    }
    double imitationWeight() const {
        return imitation.value_or(policyKind() == PolicyKind::Soft ? 1.0 : 0.0);
    }
    /** lambda of the reward term lambda log pi_player: the imitation weight under the greedy
     *  policy, 0 under the soft one (which applies it where it acts, not in the values). */
    double rewardImitation() const {
        return policyKind() == PolicyKind::Greedy ? imitationWeight() : 0.0;
    }
    /** The levels solve with learning::solveActing (acting-set backups, options, soft policy)
     *  rather than the paper's value iteration over every action. */
    bool actingSolver() const { return zoneOptions() || policyKind() == PolicyKind::Soft; }
    /** The option zone level learns its reward (learnedReward; options only). */
    bool rewardLearned() const { return learnedReward && zoneOptions(); }
    friend bool operator==(const AgentConfig&, const AgentConfig&) = default;
};

std::string_view modeName(Mode m);
std::optional<Mode> parseMode(std::string_view s);
std::string_view stateKindName(StateKind k);
std::optional<StateKind> parseStateKind(std::string_view s);
std::string_view recordRuleName(RecordRule r);
std::optional<RecordRule> parseRecordRule(std::string_view s);
std::string_view sourceName(Source s);
std::string_view policyKindName(PolicyKind p);
std::optional<PolicyKind> parsePolicyKind(std::string_view s);
std::optional<Source> parseSource(std::string_view s);

} // namespace dodge::agent
