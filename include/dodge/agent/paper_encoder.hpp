/** The paper's state: (self's zone, opponent's zone, threat) on G x G zones; 2 * G^4 states. */
#pragma once

#include "dodge/agent/state_encoder.hpp"
#include "dodge/agent/zones.hpp"

namespace dodge::agent {

/**
 * s = (selfZone * G^2 + opponentZone) * 2 + threat. threat = 1 when a live ball thrown by the
 * opponent is "near": within Manhattan distance kNearCells (4) of self, i.e. at most two ticks of
 * flight away at the default ball speed. A hit clears the ball, so this state cannot tell a hit
 * from a dodge; the learner tells them apart through the reward observed on each transition (the
 * hit penalty), which keeps the paper's 2 * G^4 states.
 */
class PaperEncoder final : public StateEncoder {
public:
    static constexpr int kNearCells = 4;
    /** What sets the threat bit: the paper's "a ball near" (Near), or, for the option zone
     *  level of the ego design, exactly the condition under which the egocentric level takes
     *  over (Incoming: self was hit this tick, or an opponent ball will cross self's line within
     *  EgoEncoder::kEtaBuckets ticks, passing within one cell), so that threatened zone states
     *  are the takeover states and the others are where the zone level decides. */
    enum class Threat { Near, Incoming };

    PaperEncoder(const core::Arena& arena, int G, Threat threat = Threat::Near);

    int numStates() const override { return 2 * zones_.count() * zones_.count(); }
    int encode(const core::World& world, int self) const override;
    std::string describe(int s) const override;
    int encodeWithReward(const core::World& after,
                         int self,
                         const RewardWeights& w,
                         double& reward) const override;
    bool threatened(int s) const override { return (s & 1) != 0; }
    std::string_view name() const override { return "paper"; }

    struct Features {
        int selfZone = 0;
        int opponentZone = 0;
        bool threat = false;
        friend bool operator==(const Features&, const Features&) = default;
    };
    int compose(const Features& f) const {
        return (f.selfZone * zones_.count() + f.opponentZone) * 2 + (f.threat ? 1 : 0);
    }
    Features decode(int s) const {
        return {s / 2 / zones_.count(), (s / 2) % zones_.count(), (s & 1) != 0};
    }
    const ZoneGrid& zones() const { return zones_; }

    /** True when an opponent ball is within kNearCells of self. */
    static bool ballNear(const core::World& world, int self);
    /** The Incoming threat (see Threat). */
    static bool ballIncoming(const core::World& world, int self);
    Threat threatRule() const { return threat_; }

private:
    bool threat(const core::World& world, int self) const {
        return threat_ == Threat::Near ? ballNear(world, self) : ballIncoming(world, self);
    }
    ZoneGrid zones_;
    Threat threat_ = Threat::Near;
};

} // namespace dodge::agent
