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

/** Mean of the samples (e.g. Manhattan distances to the opponent); kUndefined when empty. */
double mean(std::span<const int> values);

/**
 * Jitter: the share of moves that reverse the previous move. A move is a tick on which the
 * character changed cell (its direction, N/E/S/W); standing ticks (Dir::None) are skipped, so a
 * move is compared with the last actual move before it, and breakMatch() forgets that move (the
 * first move of a match has nothing to reverse and is not eligible). A pure A-B-A-B walk has
 * jitter 1; a walk that never turns straight back, 0.
 */
struct JitterCount {
    std::int64_t moves = 0;     ///< moves that have a previous move in the match (eligible)
    std::int64_t reversals = 0; ///< of those, the ones opposite to the previous move
    core::Dir last = core::Dir::None;
    void add(core::Dir move);
    void breakMatch() { last = core::Dir::None; }
    double share() const {
        return ratio(static_cast<double>(reversals), static_cast<double>(moves));
    }
};
/** Jitter of one stretch of per-tick moves (None = stood). */
JitterCount jitter(std::span<const core::Dir> movesPerTick);

// --- Engagement --------------------------------------------------------------------------------

/** The throw range of the stalemate rule: the FSM's (FsmController::Params::throwRange). */
inline constexpr int kLineRange = 12;
/** Ticks without a throw that make one stalemate. */
inline constexpr int kStalemateTicks = 200;

/** A throwing line exists: the two characters share a row or column with a clear path between
 *  them and are at most kLineRange cells apart (symmetric: either one could throw). */
bool throwingLine(const core::World& world);

/** What the engagement metrics need from one tick. */
struct TickFlags {
    bool thrown = false; ///< either side threw this tick
    bool line = false;   ///< throwingLine() after the tick
};

/**
 * Stalemates: cut the ticks into maximal stretches in which neither side threw; cut each stretch,
 * from its start, into disjoint windows of `window` consecutive ticks (a stretch of length L has
 * floor(L / window) of them; the remainder is not counted); a window is a stalemate when a
 * throwing line existed on at least one of its ticks.
 */
std::int64_t stalemates(std::span<const TickFlags> ticks, int window = kStalemateTicks);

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

/** Move counts per situation over five moves: N, E, S, W and standing still (index 4). */
struct MoveCounts {
    static constexpr std::size_t kStand = 4;
    std::array<std::array<double, 5>, kSituations> n{};
    void add(int situation, core::Dir move);
    /** Count of the first `moves` entries (4: moves only, 5: standing included). */
    double total(int situation, std::size_t moves = 5) const;
};

/** Jensen-Shannon divergence in bits (0 = identical, 1 = disjoint) of two count vectors, each
 *  normalised; kUndefined when either is all zero. */
double jensenShannon(std::span<const double> p, std::span<const double> q);

/**
 * Imitation distance: the JS divergence of a's and b's move distributions in each situation,
 * averaged with weight = the situation's mean frequency in a and b ((f_a + f_b) / 2), over the
 * situations both have moves in. `moves` = 5 counts standing as a fifth move (the
 * `imitation_jsd` column); 4 ignores standing ticks altogether (`imitation_jsd4`, the figure of
 * earlier runs). kUndefined when there is no such situation.
 */
double imitationDistance(const MoveCounts& a, const MoveCounts& b, std::size_t moves = 5);

// --- Style ------------------------------------------------------------------------------------

/** The sidestepper's preferred side: north for balls flying east or west, west for north/south.
 *  The compass frame (`side_compass`). */
core::Dir preferredSide(core::Dir ballDir);

/**
 * The left of the ball's flight as seen by its target facing the ball: the ball comes from
 * opposite(ballDir), so this is turnLeft(opposite(ballDir)) (a ball flying east comes from the
 * west; facing west, left is south). The ball-relative frame (`side_ball`); the lefty
 * demonstrator dodges to this side. None for None.
 */
core::Dir leftOfBall(core::Dir ballDir);

/**
 * Dodges = moves perpendicular to a ball on self's line (commanded moves, the ball as seen before
 * the tick); the share taken to the compass-preferred side (share(), `side_compass`, the old
 * `style_share`) and to the left of the ball (shareBall(), `side_ball`).
 */
struct StyleCount {
    std::int64_t dodges = 0;
    std::int64_t preferred = 0;
    std::int64_t ballLeft = 0;
    /** Count `move` made while a ball flying `ballDir` was on self's line (None: no ball). */
    void add(core::Dir ballDir, core::Dir move);
    double share() const {
        return ratio(static_cast<double>(preferred), static_cast<double>(dodges));
    }
    double shareBall() const {
        return ratio(static_cast<double>(ballLeft), static_cast<double>(dodges));
    }
};

// --- A whole trajectory -------------------------------------------------------------------------

/** One tick of one character, as the recorder saw it. */
struct Sample {
    core::Vec2 pos;                     ///< cell after the tick
    core::Vec2 before;                  ///< cell before the tick
    core::Dir move = core::Dir::None;   ///< commanded move
    int situation = 0;                  ///< situationOf before the tick
    core::Dir threat = core::Dir::None; ///< threatOnLine before the tick
    bool newMatch = false;              ///< a match (re)started before this tick
};

/** A recorded evaluation: per-tick samples of both sides and the event totals. */
struct Trajectory {
    std::array<std::vector<Sample>, 2> samples; ///< [side][tick]
    std::vector<core::BallEnd> ballEnds;
    std::vector<TickFlags> flags;            ///< [tick] (empty: no stalemate count)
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
    double imitation = kUndefined;    ///< JS divergence of self's moves against the opponent's (5)
    double imitation4 = kUndefined;   ///< the same over the four moves only
    StyleCount style;                 ///< self's dodges
    StyleCount opponentStyle;         ///< the opponent's dodges
    double distanceDeviation = kUndefined;
    JitterCount jitter;                 ///< self's actual moves (cell changes)
    double ballsAtPer1000 = kUndefined; ///< balls the opponent threw per 1000 ticks
    double throwsPer1000 = kUndefined;  ///< balls self threw per 1000 ticks
    std::int64_t stalemates = 0;        ///< of the whole trajectory (the same for both sides)
    double meanDistance = kUndefined;   ///< mean Manhattan distance to the opponent after a tick
    double standShare = kUndefined;     ///< share of ticks self commanded no move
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
