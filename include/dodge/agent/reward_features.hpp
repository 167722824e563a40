/**
 * Reward features of the option zone level (issue 16, docs/IRL.md): what the learned reward is a
 * weighted sum of. Measured in the world at the end of each tick, so the level can learn a
 * reward finer than its state (distance in cells, where the state sees zones). No I/O.
 */
#pragma once

#include "dodge/agent/state_encoder.hpp"
#include "dodge/agent/zones.hpp"
#include "dodge/core/world.hpp"

#include <Eigen/Core>
#include <span>
#include <string_view>

namespace dodge::agent {

/** The features, in order. The distance bands are one-hot (Manhattan cells to the opponent). */
enum RewardFeature : int {
    kFeatDist0 = 0,  ///< 0-2 cells
    kFeatDist3,      ///< 3-5
    kFeatDist6,      ///< 6-8
    kFeatDist9,      ///< 9-11
    kFeatDist12,     ///< 12-14
    kFeatDist15,     ///< 15 or more
    kFeatBallInZone, ///< an opponent ball in self's zone (the hand-set reward's "near" term)
    kFeatIncoming,   ///< a ball comes at self (the ego level's takeover condition)
    kFeatHit,        ///< self was hit this tick
    kFeatChance,     ///< a throwing chance (core::throwingChance): the hand-set "line" bonus
    kFeatBlocked,    ///< blocked neighbour cells (walls, obstacles, the opponent) / 4
    kFeatStand,      ///< self did not move this tick
    kRewardFeatures
};

/** Short names for the pane, `save info` and `mdp export` ("dist 0-2", ..., "stand"). */
std::string_view rewardFeatureName(int k);

/** The distance band of a Manhattan distance in cells (0..5). */
int distanceBandOf(int cells);

/** Self's features in `after` (the world at the end of a tick) on the level's zone grid;
 *  `stood`: self did not move this tick; `takeover`: EgoEncoder::takeover(after, self), which
 *  the option level's state already holds (its threat bit), so it is not computed twice. */
void rewardFeatures(const core::World& after,
                    int self,
                    bool stood,
                    bool takeover,
                    int throwRange,
                    const ZoneGrid& zones,
                    std::span<double, kRewardFeatures> out);

/**
 * The hand-set reward as a weight vector over the features (the learned reward's prior mean):
 * the distance bonus distance * max(0, 1 - |d - safeCells| / safeCells) at each band's middle
 * (d = 1, 4, 7, 10, 13, 16 cells), -near for a ball in the zone, -hit, +line for a chance, 0 for
 * the rest. The fixed reward stays the one the encoder computes (distance in zones): this is its
 * form in cells.
 */
Eigen::VectorXd handSetWeights(const RewardWeights& w);

/** The largest hit weight the learned reward may take: the NPC never learns to want to be hit. */
inline constexpr double kMaxHitWeight = -1.0;

/**
 * The learned weights' upper bounds, from the hand-set weights: the danger features cost at
 * least what the hand-set reward makes them cost, however often the player meets them (how often
 * a player is hit or thrown at is its skill and its opponent's, not its wish): a ball in self's
 * zone and a ball coming at most min(0, hand-set), self hit at most min(kMaxHitWeight, hand-set).
 * Every other weight is free (+inf).
 */
Eigen::VectorXd rewardUpperBounds(const Eigen::VectorXd& handSet);

} // namespace dodge::agent
