/** The project's egocentric, cell-resolution state: how the nearest incoming ball sits relative to
 *  self, which moves are blocked, and optionally where the opponent is. */
#pragma once

#include "dodge/agent/state_encoder.hpp"

#include <algorithm>

namespace dodge::agent {

/**
 * Why: hits are decided at cell scale within 3-4 ticks, so the state must say where the ball is
 * relative to self, in cells, and which escape moves exist. Features:
 *   ball:  0 = no incoming ball; 1 = self was hit this tick; otherwise the nearest approaching
 *          opponent ball within 4 ticks of flight whose line passes within one cell of self:
 *          2 + (dir * 3 + offset + 1) * 4 + eta - 1, dir = its flight direction, offset in
 *          {-1, 0, +1} (its line relative to self's), eta in 1..4 ticks to reach self's line;
 *          with no such ball, the opponent poised to throw (core::poisedOpponent, within 2 ticks
 *          of flight: a throw from there hits before any dodge): 50 + (dir * 3 + offset + 1) * 2
 *          + eta - 1, as the ball it could throw.
 *   walls: 4 bits, bit d set when the move d is blocked (wall, obstacle or the opponent).
 *   opponent (optional): dominant direction (4) x distance band (< 4, 4..9, > 9 cells).
 * |S| = 74 * 16 = 1184, or 74 * 16 * 12 = 14208 with the opponent features. The poised
 * values came in save format 1.3, after the 50 ball values, so the states of older saves keep
 * their numbers.
 */
class EgoEncoder final : public StateEncoder {
public:
    static constexpr int kEtaBuckets = 4;
    static constexpr int kPoisedEtaBuckets = 2;
    /** Ball values before format 1.3: none, hit, 48 flying balls. */
    static constexpr int kFlyingValues = 2 + 12 * kEtaBuckets;
    static constexpr int kBallValues = kFlyingValues + 12 * kPoisedEtaBuckets;

    explicit EgoEncoder(bool withOpponent = false) : withOpponent_(withOpponent) {}

    int numStates() const override { return kBallValues * 16 * (withOpponent_ ? 12 : 1); }
    int encode(const core::World& world, int self) const override;
    std::string describe(int s) const override;
    int encodeWithReward(const core::World& after,
                         int self,
                         const RewardWeights& w,
                         double& reward) const override;
    bool threatened(int s) const override { return decode(s).ball != 0; }
    std::string_view name() const override { return "ego"; }
    bool withOpponent() const { return withOpponent_; }

    struct Features {
        int ball = 0;        ///< 0 none, 1 hit, else 2 + ... (>= 2: a threat)
        bool poised = false; ///< the threat is the opponent poised to throw, not a ball
        core::Dir ballDir = core::Dir::None;
        int offset = 0;
        int eta = 0;
        int walls = 0; ///< bit mask over N, E, S, W
        core::Dir opponentDir = core::Dir::N;
        int opponentBand = 0; ///< 0 near, 1 mid, 2 far
        friend bool operator==(const Features&, const Features&) = default;
    };
    int compose(const Features& f) const;
    Features decode(int s) const;
    /** The state seen after turning the world a quarter turn clockwise `quarterTurns` times (the
     *  arena's geometry as the state sees it: directions turn, and a horizontal ball's offset
     *  changes sign, a vertical one's does not). Ball physics do not care which way is north.
     *  Exact without the opponent features; with them, an opponent on a diagonal (whose
     *  dominant direction breaks the tie x first) turns only approximately. */
    int turned(int s, int quarterTurns) const;
    Features features(const core::World& world, int self) const;
    /** Cells along its line within which the opponent counts as poised: kPoisedEtaBuckets
     *  ticks of the ball's flight. */
    static int poisedWindow(const core::World& world) {
        return kPoisedEtaBuckets * std::max(1, world.config.ballSpeed);
    }
    /** The ego level's takeover condition: self was hit, a ball comes, or the opponent is
     *  poised to throw (the zone level's threat bit says the same). */
    static bool takeover(const core::World& world, int self);

private:
    bool withOpponent_;
};

} // namespace dodge::agent
