/**
 * The player's calm movement style: how it moves when no ball is coming, counted from its
 * (role-swapped) play. No I/O.
 *
 * A calm move is judged in a situation: the dominant direction to the opponent (4) x the
 * Manhattan distance to it in bands of kBandWidth cells (kBands, the last open) x the mover's
 * previous tick's move (N, E, S, W or stood: 5). Counts n(situation, previous, move) over five
 * moves (N, E, S, W, stand) give a first-order Markov model of the style: where it keeps its
 * distance, which way it wanders, how often it turns back or stands. distribution() backs off
 * from (situation, previous) to the situation alone, then to all calm moves, then to uniform
 * (additive smoothing with kBackoff pseudo-counts at each step), so a rarely seen situation
 * borrows the player's overall habits and a zero count never forbids a move.
 *
 * The option zone level's hold executes it (LearningNpc::holdMove): the zone level chooses where
 * to be, the style how to move about there.
 */
#pragma once

#include "dodge/core/geometry.hpp"
#include "dodge/core/world.hpp"

#include <array>
#include <cstddef>
#include <vector>

namespace dodge::agent {

class CalmStyle {
public:
    static constexpr int kBandWidth = 3;
    static constexpr int kBands = 6; ///< 0-2, 3-5, ..., 15+ cells
    static constexpr int kSituations = 4 * kBands;
    static constexpr int kMoves = 5; ///< N, E, S, W, stand (index 4)
    static constexpr int kStand = 4;
    static constexpr std::size_t kSize = static_cast<std::size_t>(kSituations * kMoves * kMoves);
    static constexpr double kBackoff = 2.0;

    /** The situation of `self` in `world` (before it moves). */
    static int situationOf(const core::World& world, int self);
    /** 0..3 for a move, kStand for Dir::None. */
    static int moveIndex(core::Dir d) { return d == core::Dir::None ? kStand : core::index(d); }
    /** The move between two cells one tick apart (None when it stood or was placed anew). */
    static core::Dir moved(core::Vec2 from, core::Vec2 to);

    void add(int situation, int previous, int move, double n = 1.0);
    /** P(move | situation, previous), backed off; sums to 1. */
    std::array<double, kMoves> distribution(int situation, int previous) const;
    /** Calm moves counted (faded with decay()). */
    double total() const { return total_; }
    void decay(double factor);
    void clear();

    /** The counts, index ((situation * kMoves) + previous) * kMoves + move (for saves). */
    const std::vector<double>& counts() const { return n_; }
    /** Replace the counts (a loader): false, and nothing changed, when the size is wrong or a
     *  count is negative or not finite. */
    bool assign(const std::vector<double>& counts);

private:
    std::vector<double> n_ = std::vector<double>(kSize, 0.0);
    double total_ = 0;
};

} // namespace dodge::agent
