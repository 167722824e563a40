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
 */
enum class RecordRule { Tick, Change };

/** Whose moves are observed: the NPC's own, the human's role-swapped, or both. */
enum class Source { Own, Human, Both };

struct AgentConfig {
    StateKind state = StateKind::Ego;
    int zones = 5;
    bool egoOpponent = false; ///< add the opponent's direction and distance band to the ego state
    /** When the zone level records; nullopt = the state's own rule (zoneRecordRule()): change
     *  for the paper's state (as in the paper), tick for ego, whose zone level only picks goals
     *  and learns to move on rather than oscillate when it counts the ticks spent in a zone. */
    std::optional<RecordRule> zoneRecord;
    RecordRule egoRecord = RecordRule::Tick;
    Source source = Source::Both;
    /** Laplace prior per successor; nullopt = 1 / |S| (a prior as heavy as one observation). */
    std::optional<double> alpha;
    double gamma = 0.95;
    double epsilon = 1e-6;
    double imitation = 0.0; ///< lambda of R'(s,a) = R(s,a) + lambda log pi_human(a|s)
    double halfLife = 0.0;  ///< ticks; 0 = never fade old observations
    bool fallback = true;   ///< use the FSM in states the policy has barely seen
    int confidence = 3;     ///< visits of a state before its policy is trusted
    int replan = 20;        ///< ticks between zone goals (mdp-fsm, and ego's zone level)
    double mdpShare = 0.9;  ///< hybrid: share of ticks the MDP steers
    double mistakes = 0.0;  ///< share of learned-mode moves replaced by random ones (difficulty)
    RewardWeights rewards;
    control::FsmController::Params fsm;
    /** Fair throwing (issue 12): ticks between seeing a throw chance and taking it, set by the
     *  difficulty with the mistake share: the FSM's reaction (fsm.reactionTicks) plus one tick
     *  per 10% of `mistakes`, so + / - change both. */
    int reactionTicks() const {
        return fsm.reactionTicks + static_cast<int>(std::lround(mistakes * 10.0));
    }
    /** The zone level's record rule in effect. */
    RecordRule zoneRecordRule() const {
        return zoneRecord.value_or(state == StateKind::Paper ? RecordRule::Change
                                                             : RecordRule::Tick);
    }
    friend bool operator==(const AgentConfig&, const AgentConfig&) = default;
};

std::string_view modeName(Mode m);
std::optional<Mode> parseMode(std::string_view s);
std::string_view stateKindName(StateKind k);
std::optional<StateKind> parseStateKind(std::string_view s);
std::string_view recordRuleName(RecordRule r);
std::optional<RecordRule> parseRecordRule(std::string_view s);
std::string_view sourceName(Source s);
std::optional<Source> parseSource(std::string_view s);

} // namespace dodge::agent
