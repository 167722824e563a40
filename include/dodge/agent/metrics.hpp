/** Behaviour metrics of the experiments: pure functions over a recorded trajectory. No I/O. */
#pragma once

#include "dodge/agent/zones.hpp"
#include "dodge/core/geometry.hpp"
#include "dodge/core/world.hpp"

#include <array>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace dodge::agent::metrics {

/** Returned for a ratio whose denominator is zero (written as an empty CSV field). */
inline constexpr double kUndefined = std::numeric_limits<double>::quiet_NaN();

/** num / den, or kUndefined when den == 0. */
double ratio(double num, double den);

// --- Hits and dodges ---------------------------------------------------------------------------

/** Hits taken per ball the opponent threw; kUndefined when none was thrown. */
double hitRate(std::int64_t hitsTaken, std::int64_t ballsThrownAt);
/** Hits taken per 1000 ticks; kUndefined for zero ticks. */
double perThousandTicks(std::int64_t count, std::int64_t ticks);

/** A ball "came near" its target when its closest Manhattan distance was at most this. */
inline constexpr int kNearCells = 2;

struct DodgeCount {
    std::int64_t near = 0;   ///< balls thrown at the target that came within kNearCells of it
    std::int64_t dodged = 0; ///< of those, the ones that missed
    /** dodged / near, kUndefined when no ball came near. */
    double rate() const { return ratio(static_cast<double>(dodged), static_cast<double>(near)); }
};

/** Count the balls thrown at `target` (owner = the other side) that came near it, and the misses.
 */
DodgeCount countDodges(std::span<const core::BallEnd> ends, int target, int nearCells = kNearCells);

// --- Movement ----------------------------------------------------------------------------------

/** A zone sequence: one zone per tick; kBreak separates two unrelated stretches (a new match). */
inline constexpr int kBreak = -1;

struct StuckCount {
    std::int64_t changes = 0; ///< zone changes that have a zone before the one left (eligible)
    std::int64_t returns = 0; ///< of those, changes back to the zone just left (A -> B -> A)
    double index() const {
        return ratio(static_cast<double>(returns), static_cast<double>(changes));
    }
};

/**
 * The stuck index: the share of zone changes that return to the zone just left. Consecutive
 * repeats collapse (a character standing in one zone makes no change); the first change of each
 * stretch is not eligible (there is no zone "just left" before it). A pure A-B-A-B oscillation has
 * index 1; a walk that never turns back, 0.
 */
StuckCount stuckIndex(std::span<const int> zonePerTick);

/**
 * The share of samples spent in the two most frequent values of `ids` (negatives ignored): 1 for
 * a character that never leaves two zones (the paper's "never went elsewhere"); kUndefined when
 * empty.
 */
double topTwoShare(std::span<const int> ids);

/** Distinct values among `ids` (ignoring negatives) divided by `total`. */
double coverage(std::span<const int> ids, int total);

/** Mean |distance - safe| over the samples; kUndefined when empty. */
double meanAbsDeviation(std::span<const int> distances, double safe);

// --- Imitation ---------------------------------------------------------------------------------

/**
 * The relative situation a move is judged in: the dominant direction to the opponent (4) x the
 * Manhattan distance band to it (near <= 4, mid 5..10, far >= 11 cells: where the demonstrators
 * retreat, hold and approach) x whether an opponent ball is on self's line coming at it within
 * kThreatWindow cells (2). Index = (dir * 3 + band) * 2 + threat.
 */
inline constexpr int kSituations = 24;
inline constexpr int kThreatWindow = 8;
int distanceBand(int manhattan);
int situationIndex(core::Dir toOpponent, int band, bool threatOnLine);
/** The situation of `self` in `world` (before it moves). */
int situationOf(const core::World& world, int self);
/** The flight direction of the opponent ball on self's line within kThreatWindow, or None. */
core::Dir threatOnLine(const core::World& world, int self);

/** Move counts (N, E, S, W; standing still is not a move) per situation. */
struct MoveCounts {
    std::array<std::array<double, 4>, kSituations> n{};
    void add(int situation, core::Dir move);
    double total(int situation) const;
};

/** Jensen-Shannon divergence in bits (0 = identical, 1 = disjoint) of two count vectors, each
 *  normalised; kUndefined when either is all zero. */
double jensenShannon(std::span<const double> p, std::span<const double> q);

/**
 * Imitation distance: the JS divergence of a's and b's move distributions in each situation,
 * averaged with weight = the situation's mean frequency in a and b ((f_a + f_b) / 2), over the
 * situations both have moves in. kUndefined when there is no such situation.
 */
double imitationDistance(const MoveCounts& a, const MoveCounts& b);

// --- Style ------------------------------------------------------------------------------------

/** The sidestepper's preferred side: north for balls flying east or west, west for north/south. */
core::Dir preferredSide(core::Dir ballDir);

/** Dodges = moves perpendicular to a ball on self's line; the share taken to the preferred side. */
struct StyleCount {
    std::int64_t dodges = 0;
    std::int64_t preferred = 0;
    /** Count `move` made while a ball flying `ballDir` was on self's line (None: no ball). */
    void add(core::Dir ballDir, core::Dir move);
    double share() const {
        return ratio(static_cast<double>(preferred), static_cast<double>(dodges));
    }
};

// --- A whole trajectory -------------------------------------------------------------------------

/** One tick of one character, as the recorder saw it. */
struct Sample {
    core::Vec2 pos;                     ///< cell after the tick
    core::Dir move = core::Dir::None;   ///< commanded move
    int situation = 0;                  ///< situationOf before the tick
    core::Dir threat = core::Dir::None; ///< threatOnLine before the tick
    bool newMatch = false;              ///< a match (re)started before this tick
};

/** A recorded evaluation: per-tick samples of both sides and the event totals. */
struct Trajectory {
    std::array<std::vector<Sample>, 2> samples; ///< [side][tick]
    std::vector<core::BallEnd> ballEnds;
    std::array<std::int64_t, 2> thrown{};    ///< balls thrown by each side
    std::array<std::int64_t, 2> hitsTaken{}; ///< hits each side took
    std::int64_t ticks = 0;
};

/** Everything measured about one side (`self`) of a trajectory; `other` is its opponent. */
struct Summary {
    std::int64_t ticks = 0;
    std::int64_t ballsAt = 0; ///< balls the opponent threw
    std::int64_t hits = 0;    ///< hits self took
    double hitRate = kUndefined;
    double hitsPer1000 = kUndefined;
    std::int64_t throws = 0;             ///< balls self threw
    double opponentHitRate = kUndefined; ///< hits the opponent took per ball self threw
    DodgeCount dodges;
    StuckCount stuck;
    double cellCoverage = kUndefined;
    double zoneCoverage = kUndefined;
    double twoZoneShare = kUndefined; ///< share of ticks in self's two most visited zones
    double imitation = kUndefined;    ///< JS divergence of self's moves against the opponent's
    StyleCount style;                 ///< self's dodges
    StyleCount opponentStyle;         ///< the opponent's dodges
    double distanceDeviation = kUndefined;
};

/** Compute every metric for `self`. `freeCells` = the arena's free cells; `safeCells` the safe
 *  distance of the reward (AgentConfig::rewards.safeCells). */
Summary
summarize(const Trajectory& t, int self, const ZoneGrid& zones, int freeCells, double safeCells);

// --- Statistics over seeds -----------------------------------------------------------------------

/** The 0.975 quantile of Student's t with df degrees of freedom (df >= 1; table, then
 *  interpolation in 1/df; 1.96 in the limit). */
double tQuantile975(double df);

struct MeanCi {
    int n = 0; ///< defined values
    double mean = kUndefined;
    double sd = kUndefined;   ///< sample standard deviation (n - 1)
    double half = kUndefined; ///< 95% CI half-width: t(0.975, n-1) * sd / sqrt(n); needs n >= 2
};
/** Mean and 95% t interval of the defined (non-NaN) values. */
MeanCi meanCi(std::span<const double> values);

struct Welch {
    double t = kUndefined;  ///< (mean a - mean b) / sqrt(va/na + vb/nb)
    double df = kUndefined; ///< Welch-Satterthwaite degrees of freedom
};
/** Welch's unequal-variance t statistic for mean(a) - mean(b) (NaNs ignored). */
Welch welch(std::span<const double> a, std::span<const double> b);

} // namespace dodge::agent::metrics
