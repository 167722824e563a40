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

    PaperEncoder(const core::Arena& arena, int G);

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

private:
    ZoneGrid zones_;
};

} // namespace dodge::agent
