// The option zone level's reward features (issue 16).
#include "dodge/agent/reward_features.hpp"

#include "dodge/core/query.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace dodge::agent {

namespace {
constexpr std::array<std::string_view, kRewardFeatures> kNames{"dist 0-2",
                                                               "dist 3-5",
                                                               "dist 6-8",
                                                               "dist 9-11",
                                                               "dist 12-14",
                                                               "dist 15+",
                                                               "ball in zone",
                                                               "incoming",
                                                               "hit",
                                                               "chance",
                                                               "blocked",
                                                               "stand"};
constexpr std::array<double, 6> kBandMiddle{1, 4, 7, 10, 13, 16};
} // namespace

std::string_view rewardFeatureName(int k) {
    return k >= 0 && k < kRewardFeatures ? kNames[static_cast<std::size_t>(k)] : "?";
}

int distanceBandOf(int cells) {
    return std::clamp(cells / 3, 0, 5);
}

void rewardFeatures(const core::World& after,
                    int self,
                    bool stood,
                    bool takeover,
                    int throwRange,
                    const ZoneGrid& zones,
                    std::span<double, kRewardFeatures> out) {
    std::fill(out.begin(), out.end(), 0.0);
    const auto& me = after.chars[static_cast<std::size_t>(self)];
    const auto& them = after.chars[static_cast<std::size_t>(core::other(self))];
    out[static_cast<std::size_t>(kFeatDist0 + distanceBandOf(core::manhattan(me.pos, them.pos)))] =
        1.0;
    const int myZone = zones.zoneOf(me.pos);
    for (const core::Ball& b : after.balls) {
        if (b.owner != self && zones.zoneOf(b.pos) == myZone) {
            out[kFeatBallInZone] = 1.0;
            break;
        }
    }
    out[kFeatIncoming] = takeover && !me.hit ? 1.0 : 0.0;
    out[kFeatHit] = me.hit ? 1.0 : 0.0;
    out[kFeatChance] = core::throwingChance(after, self, throwRange) ? 1.0 : 0.0;
    int blocked = 0;
    for (const core::Dir d : core::kDirs) {
        blocked += core::canMove(after, self, d) ? 0 : 1;
    }
    out[kFeatBlocked] = blocked / 4.0;
    out[kFeatStand] = stood ? 1.0 : 0.0;
}

Eigen::VectorXd handSetWeights(const RewardWeights& w) {
    Eigen::VectorXd v = Eigen::VectorXd::Zero(kRewardFeatures);
    for (int b = 0; b < 6; ++b) {
        const double d = kBandMiddle[static_cast<std::size_t>(b)];
        v(kFeatDist0 + b) =
            w.distance * std::max(0.0, 1.0 - std::abs(d - w.safeCells) / w.safeCells);
    }
    v(kFeatBallInZone) = -w.near;
    v(kFeatHit) = -w.hit;
    v(kFeatChance) = w.line;
    return v;
}

Eigen::VectorXd rewardUpperBounds(const Eigen::VectorXd& handSet) {
    Eigen::VectorXd v =
        Eigen::VectorXd::Constant(kRewardFeatures, std::numeric_limits<double>::infinity());
    v(kFeatBallInZone) = std::min(0.0, handSet(kFeatBallInZone));
    v(kFeatIncoming) = std::min(0.0, handSet(kFeatIncoming));
    v(kFeatHit) = std::min(kMaxHitWeight, handSet(kFeatHit));
    return v;
}

} // namespace dodge::agent
