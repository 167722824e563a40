/** The state encoders: a World seen from one character ("self") becomes a state index. */
#pragma once

#include "dodge/core/world.hpp"

#include <memory>
#include <string>
#include <string_view>

namespace dodge::agent {

/** Reward weights (configurable). The per-tick reward seen by `self` is
 *  r = distance * closeness - near * [opponent ball near] - hit * [self was hit this tick],
 *  closeness = max(0, 1 - |d - safe| / safe) with d the opponent's distance in the encoder's
 *  units (zones for the paper's state, cells for the egocentric one). */
struct RewardWeights {
    double hit = 10.0;
    double near = 1.0;
    double distance = 0.5;
    double safeCells = 8.0; ///< safe distance in cells (Manhattan) for cell-level encoders
    double safeZones = 2.0; ///< safe distance in zones (Manhattan) for the paper's encoder
    /** Bonus per tick with a throwing chance (core::throwingChance within throwRange): the
     *  option zone level's only; the ego level acts under threat, the paper's level keeps the
     *  paper's reward (MdpLevel::rewards()). */
    double line = 1.0;
    int throwRange = 12; ///< the throwing rule's range (AgentConfig::fsm.throwRange)
    friend bool operator==(const RewardWeights&, const RewardWeights&) = default;
};

/**
 * One encoder per state design. encode() is a pure function of the world and `self`, and it is
 * the same function whoever self is, so the human's role-swapped experience lands in the NPC's
 * own states. decode() gives the features back (tests round-trip every state).
 */
class StateEncoder {
public:
    virtual ~StateEncoder() = default;
    virtual int numStates() const = 0;
    virtual int encode(const core::World& world, int self) const = 0;
    /** Human-readable features of state s, e.g. "self z7, opp z12, threat". */
    virtual std::string describe(int s) const = 0;
    /** The state encode(after, self) and, into `reward`, the reward self observes in `after` (the
     *  world at the end of the tick), in one pass: the recorder needs both every tick, and the
     *  two share most of their work. The only definition of the reward. */
    virtual int encodeWithReward(const core::World& after,
                                 int self,
                                 const RewardWeights& w,
                                 double& reward) const = 0;
    /** The reward alone (encodeWithReward's). */
    double reward(const core::World& after, int self, const RewardWeights& w) const {
        double r = 0;
        encodeWithReward(after, self, w, r);
        return r;
    }
    /** True when state s has an opponent ball that matters (the egocentric level acts there). */
    virtual bool threatened(int s) const = 0;
    virtual std::string_view name() const = 0;
};

} // namespace dodge::agent
