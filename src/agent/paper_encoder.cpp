// The paper's zone state.
#include "dodge/agent/paper_encoder.hpp"

#include "dodge/agent/ego_encoder.hpp"
#include "dodge/core/query.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace dodge::agent {

PaperEncoder::PaperEncoder(const core::Arena& arena, int G, Threat threat)
    : zones_(arena, G), threat_(threat) {}

bool PaperEncoder::ballIncoming(const core::World& w, int self) {
    return EgoEncoder::takeover(w, self);
}

bool PaperEncoder::ballNear(const core::World& w, int self) {
    const core::Vec2 me = w.chars[static_cast<std::size_t>(self)].pos;
    return std::any_of(w.balls.begin(), w.balls.end(), [&](const core::Ball& b) {
        return b.owner != self && core::manhattan(b.pos, me) <= kNearCells;
    });
}

int PaperEncoder::encode(const core::World& w, int self) const {
    return compose({zones_.zoneOf(w.chars[static_cast<std::size_t>(self)].pos),
                    zones_.zoneOf(w.chars[static_cast<std::size_t>(core::other(self))].pos),
                    threat(w, self)});
}

std::string PaperEncoder::describe(int s) const {
    const Features f = decode(s);
    return "self z" + std::to_string(f.selfZone) + ", opponent z" + std::to_string(f.opponentZone) +
           (f.threat ? ", ball near" : ", no ball near");
}

int PaperEncoder::encodeWithReward(const core::World& after,
                                   int self,
                                   const RewardWeights& w,
                                   double& reward) const {
    // The paper: the reward is "decreased when a ball is in the grid element occupied by the NPC";
    // the same scan over the balls finds the threat of the state.
    const auto& me = after.chars[static_cast<std::size_t>(self)];
    const auto& them = after.chars[static_cast<std::size_t>(core::other(self))];
    const int myZone = zones_.zoneOf(me.pos);
    bool near = false;
    bool ballInZone = false;
    for (const core::Ball& b : after.balls) {
        if (b.owner != self) {
            near = near || core::manhattan(b.pos, me.pos) <= kNearCells;
            ballInZone = ballInZone || zones_.zoneOf(b.pos) == myZone;
        }
    }
    const double d = zones_.cellZoneDistance(me.pos, them.pos);
    const double closeness = std::max(0.0, 1.0 - std::abs(d - w.safeZones) / w.safeZones);
    reward = w.distance * closeness - (ballInZone ? w.near : 0.0) - (me.hit ? w.hit : 0.0);
    if (w.line != 0.0 && core::throwingChance(after, self, w.throwRange)) {
        reward += w.line;
    }
    return compose({myZone,
                    zones_.zoneOf(them.pos),
                    threat_ == Threat::Near ? near : ballIncoming(after, self)});
}

} // namespace dodge::agent
