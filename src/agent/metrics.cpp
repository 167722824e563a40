// Behaviour metrics of the experiments (pure; see metrics.hpp for the definitions).
#include "dodge/agent/metrics.hpp"

#include "dodge/core/query.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

namespace dodge::agent::metrics {

double ratio(double num, double den) {
    return den != 0.0 ? num / den : kUndefined;
}

double hitRate(std::int64_t hitsTaken, std::int64_t ballsThrownAt) {
    return ratio(static_cast<double>(hitsTaken), static_cast<double>(ballsThrownAt));
}

double perThousandTicks(std::int64_t count, std::int64_t ticks) {
    return ratio(1000.0 * static_cast<double>(count), static_cast<double>(ticks));
}

DodgeCount countDodges(std::span<const core::BallEnd> ends, int target, int nearCells) {
    DodgeCount c;
    for (const core::BallEnd& e : ends) {
        if (e.owner != core::other(target) || e.closest > nearCells) {
            continue;
        }
        ++c.near;
        c.dodged += e.hit ? 0 : 1;
    }
    return c;
}

StuckCount stuckIndex(std::span<const int> zonePerTick) {
    StuckCount c;
    int current = kBreak; // zone now
    int left = kBreak;    // zone before it (the one just left), kBreak if none yet
    for (int z : zonePerTick) {
        if (z < 0) {
            current = kBreak;
            left = kBreak;
            continue;
        }
        if (current == kBreak) {
            current = z;
            continue;
        }
        if (z == current) {
            continue;
        }
        if (left != kBreak) {
            ++c.changes;
            c.returns += z == left ? 1 : 0;
        }
        left = current;
        current = z;
    }
    return c;
}

double coverage(std::span<const int> ids, int total) {
    if (total <= 0) {
        return kUndefined;
    }
    std::vector<int> v;
    v.reserve(ids.size());
    for (int id : ids) {
        if (id >= 0) {
            v.push_back(id);
        }
    }
    std::sort(v.begin(), v.end());
    const auto distinct = std::unique(v.begin(), v.end()) - v.begin();
    return static_cast<double>(distinct) / static_cast<double>(total);
}

double topTwoShare(std::span<const int> ids) {
    std::vector<int> v;
    v.reserve(ids.size());
    for (int id : ids) {
        if (id >= 0) {
            v.push_back(id);
        }
    }
    if (v.empty()) {
        return kUndefined;
    }
    std::sort(v.begin(), v.end());
    std::size_t first = 0;
    std::size_t second = 0;
    for (std::size_t i = 0; i < v.size();) {
        std::size_t j = i;
        while (j < v.size() && v[j] == v[i]) {
            ++j;
        }
        const std::size_t run = j - i;
        if (run > first) {
            second = first;
            first = run;
        } else if (run > second) {
            second = run;
        }
        i = j;
    }
    return static_cast<double>(first + second) / static_cast<double>(v.size());
}

double meanAbsDeviation(std::span<const int> distances, double safe) {
    if (distances.empty()) {
        return kUndefined;
    }
    double sum = 0;
    for (int d : distances) {
        sum += std::abs(static_cast<double>(d) - safe);
    }
    return sum / static_cast<double>(distances.size());
}

double mean(std::span<const int> values) {
    if (values.empty()) {
        return kUndefined;
    }
    double sum = 0;
    for (int v : values) {
        sum += v;
    }
    return sum / static_cast<double>(values.size());
}

void JitterCount::add(core::Dir move) {
    if (move == core::Dir::None) {
        return;
    }
    if (last != core::Dir::None) {
        ++moves;
        reversals += move == core::opposite(last) ? 1 : 0;
    }
    last = move;
}

JitterCount jitter(std::span<const core::Dir> movesPerTick) {
    JitterCount j;
    for (core::Dir d : movesPerTick) {
        j.add(d);
    }
    return j;
}

bool throwingLine(const core::World& world) {
    const core::Vec2 a = world.chars[0].pos;
    const core::Vec2 b = world.chars[1].pos;
    return core::manhattan(a, b) <= kLineRange && core::inLine(world.arena, a, b);
}

std::int64_t stalemates(std::span<const TickFlags> ticks, int window) {
    if (window <= 0) {
        return 0;
    }
    std::int64_t count = 0;
    int inWindow = 0;  // ticks of the current window so far (0 after a throw)
    bool line = false; // a line existed in the current window
    for (const TickFlags& f : ticks) {
        if (f.thrown) {
            inWindow = 0;
            line = false;
            continue;
        }
        ++inWindow;
        line = line || f.line;
        if (inWindow == window) {
            count += line ? 1 : 0;
            inWindow = 0;
            line = false;
        }
    }
    return count;
}

int distanceBand(int manhattan) {
    return manhattan <= 4 ? 0 : (manhattan <= 10 ? 1 : 2);
}

int situationIndex(core::Dir toOpponent, int band, bool threat) {
    const int d = toOpponent == core::Dir::None ? 0 : core::index(toOpponent);
    return (d * 3 + std::clamp(band, 0, 2)) * 2 + (threat ? 1 : 0);
}

core::Dir threatOnLine(const core::World& world, int self) {
    const core::Threat t = core::nearestThreat(world, self, kThreatWindow, 0);
    return t.found ? t.dir : core::Dir::None;
}

int situationOf(const core::World& world, int self) {
    const auto& me = world.chars[static_cast<std::size_t>(self)];
    const auto& them = world.chars[static_cast<std::size_t>(core::other(self))];
    return situationIndex(core::dominantDir(me.pos, them.pos),
                          distanceBand(core::manhattan(me.pos, them.pos)),
                          threatOnLine(world, self) != core::Dir::None);
}

void MoveCounts::add(int situation, core::Dir move) {
    if (situation < 0 || situation >= kSituations) {
        return;
    }
    const std::size_t m =
        move == core::Dir::None ? kStand : static_cast<std::size_t>(core::index(move));
    n[static_cast<std::size_t>(situation)][m] += 1.0;
}

double MoveCounts::total(int situation, std::size_t moves) const {
    const auto& row = n[static_cast<std::size_t>(situation)];
    double s = 0;
    for (std::size_t i = 0; i < std::min(moves, row.size()); ++i) {
        s += row[i];
    }
    return s;
}

double jensenShannon(std::span<const double> p, std::span<const double> q) {
    if (p.size() != q.size()) {
        return kUndefined;
    }
    double sp = 0;
    double sq = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        sp += p[i];
        sq += q[i];
    }
    if (sp <= 0 || sq <= 0) {
        return kUndefined;
    }
    double js = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double a = p[i] / sp;
        const double b = q[i] / sq;
        const double m = 0.5 * (a + b);
        if (a > 0) {
            js += 0.5 * a * std::log2(a / m);
        }
        if (b > 0) {
            js += 0.5 * b * std::log2(b / m);
        }
    }
    return std::max(0.0, js);
}

double imitationDistance(const MoveCounts& a, const MoveCounts& b, std::size_t moves) {
    moves = std::clamp<std::size_t>(moves, 1, MoveCounts::kStand + 1);
    double ta = 0;
    double tb = 0;
    for (int s = 0; s < kSituations; ++s) {
        ta += a.total(s, moves);
        tb += b.total(s, moves);
    }
    if (ta <= 0 || tb <= 0) {
        return kUndefined;
    }
    double weighted = 0;
    double weights = 0;
    for (int s = 0; s < kSituations; ++s) {
        const double na = a.total(s, moves);
        const double nb = b.total(s, moves);
        if (na <= 0 || nb <= 0) {
            continue;
        }
        const double w = 0.5 * (na / ta + nb / tb);
        const auto i = static_cast<std::size_t>(s);
        weighted += w * jensenShannon(std::span<const double>(a.n[i]).first(moves),
                                      std::span<const double>(b.n[i]).first(moves));
        weights += w;
    }
    return ratio(weighted, weights);
}

core::Dir preferredSide(core::Dir ballDir) {
    if (ballDir == core::Dir::None) {
        return core::Dir::None;
    }
    return core::isVertical(ballDir) ? core::Dir::W : core::Dir::N;
}

core::Dir leftOfBall(core::Dir ballDir) {
    return core::turnLeft(core::opposite(ballDir));
}

void StyleCount::add(core::Dir ballDir, core::Dir move) {
    if (ballDir == core::Dir::None || move == core::Dir::None) {
        return;
    }
    if (core::isVertical(ballDir) == core::isVertical(move)) {
        return; // along the ball's line: not a sidestep
    }
    ++dodges;
    preferred += move == preferredSide(ballDir) ? 1 : 0;
    ballLeft += move == leftOfBall(ballDir) ? 1 : 0;
}

Summary
summarize(const Trajectory& t, int self, const ZoneGrid& zones, int freeCells, double safeCells) {
    const int opp = core::other(self);
    const auto si = static_cast<std::size_t>(self);
    const auto oi = static_cast<std::size_t>(opp);
    const std::vector<Sample>& mine = t.samples[si];
    const std::vector<Sample>& theirs = t.samples[oi];

    Summary m;
    m.ticks = t.ticks;
    m.ballsAt = t.thrown[oi];
    m.hits = t.hitsTaken[si];
    m.hitRate = hitRate(m.hits, m.ballsAt);
    m.hitsPer1000 = perThousandTicks(m.hits, m.ticks);
    m.throws = t.thrown[si];
    m.opponentHitRate = hitRate(t.hitsTaken[oi], m.throws);
    m.dodges = countDodges(t.ballEnds, self);

    std::vector<int> zoneSeq;
    std::vector<int> cells;
    std::vector<int> zoneIds;
    std::vector<int> distances;
    zoneSeq.reserve(mine.size() + 64);
    cells.reserve(mine.size());
    zoneIds.reserve(mine.size());
    distances.reserve(mine.size());
    MoveCounts myMoves;
    MoveCounts theirMoves;
    std::int64_t stood = 0;
    for (std::size_t i = 0; i < mine.size(); ++i) {
        const Sample& s = mine[i];
        if (s.newMatch) {
            zoneSeq.push_back(kBreak);
            m.jitter.breakMatch();
        }
        m.jitter.add(core::dominantDir(s.before, s.pos));
        const int z = zones.zoneOf(s.pos);
        zoneSeq.push_back(z);
        zoneIds.push_back(z);
        cells.push_back(s.pos.y * 65536 + s.pos.x); // distinct per cell
        myMoves.add(s.situation, s.move);
        stood += s.move == core::Dir::None ? 1 : 0;
        m.style.add(s.threat, s.move);
        if (i < theirs.size()) {
            distances.push_back(core::manhattan(s.pos, theirs[i].pos));
        }
    }
    for (const Sample& s : theirs) {
        theirMoves.add(s.situation, s.move);
        m.opponentStyle.add(s.threat, s.move);
    }
    m.stuck = stuckIndex(zoneSeq);
    m.cellCoverage = coverage(cells, freeCells);
    m.zoneCoverage = coverage(zoneIds, zones.count());
    m.twoZoneShare = topTwoShare(zoneIds);
    m.imitation = imitationDistance(myMoves, theirMoves, 5);
    m.imitation4 = imitationDistance(myMoves, theirMoves, 4);
    m.distanceDeviation = meanAbsDeviation(distances, safeCells);
    m.meanDistance = mean(distances);
    m.ballsAtPer1000 = perThousandTicks(m.ballsAt, m.ticks);
    m.throwsPer1000 = perThousandTicks(m.throws, m.ticks);
    m.stalemates = stalemates(t.flags);
    m.standShare = ratio(static_cast<double>(stood), static_cast<double>(mine.size()));
    return m;
}

double tQuantile975(double df) {
    static constexpr std::array<double, 30> kSmall{
        12.7062, 4.3027, 3.1824, 2.7764, 2.5706, 2.4469, 2.3646, 2.3060, 2.2622, 2.2281,
        2.2010,  2.1788, 2.1604, 2.1448, 2.1314, 2.1199, 2.1098, 2.1009, 2.0930, 2.0860,
        2.0796,  2.0739, 2.0687, 2.0639, 2.0595, 2.0555, 2.0518, 2.0484, 2.0452, 2.0423};
    // Beyond 30: (df, t) knots, interpolated linearly in 1/df (exact enough: < 1e-3).
    static constexpr std::array<std::pair<double, double>, 5> kLarge{
        {{30, 2.0423}, {40, 2.0211}, {60, 2.0003}, {120, 1.9799}, {1e300, 1.95996}}};
    if (!(df >= 1)) {
        df = 1;
    }
    if (df <= 30) {
        const double lo = std::floor(df);
        const auto i = static_cast<std::size_t>(lo) - 1;
        if (lo == df || i + 1 >= kSmall.size()) {
            return kSmall[i];
        }
        // Interpolate in 1/df between the neighbouring integers.
        const double f = (1 / lo - 1 / df) / (1 / lo - 1 / (lo + 1));
        return kSmall[i] + f * (kSmall[i + 1] - kSmall[i]);
    }
    for (std::size_t k = 1; k < kLarge.size(); ++k) {
        const auto [d1, t1] = kLarge[k];
        if (df <= d1) {
            const auto [d0, t0] = kLarge[k - 1];
            const double f = (1 / d0 - 1 / df) / (1 / d0 - 1 / d1);
            return t0 + f * (t1 - t0);
        }
    }
    return kLarge.back().second;
}

namespace {
struct Moments {
    int n = 0;
    double mean = 0;
    double var = 0; // sample variance (n - 1)
};
Moments moments(std::span<const double> values) {
    Moments m;
    double sum = 0;
    for (double v : values) {
        if (!std::isnan(v)) {
            ++m.n;
            sum += v;
        }
    }
    if (m.n == 0) {
        return m;
    }
    m.mean = sum / m.n;
    double ss = 0;
    for (double v : values) {
        if (!std::isnan(v)) {
            ss += (v - m.mean) * (v - m.mean);
        }
    }
    m.var = m.n > 1 ? ss / (m.n - 1) : 0.0;
    return m;
}
} // namespace

MeanCi meanCi(std::span<const double> values) {
    const Moments mo = moments(values);
    MeanCi r;
    r.n = mo.n;
    if (mo.n == 0) {
        return r;
    }
    r.mean = mo.mean;
    if (mo.n >= 2) {
        r.sd = std::sqrt(mo.var);
        r.half = tQuantile975(mo.n - 1) * r.sd / std::sqrt(static_cast<double>(mo.n));
    }
    return r;
}

Welch welch(std::span<const double> a, std::span<const double> b) {
    const Moments ma = moments(a);
    const Moments mb = moments(b);
    Welch w;
    if (ma.n < 2 || mb.n < 2) {
        return w;
    }
    const double va = ma.var / ma.n;
    const double vb = mb.var / mb.n;
    const double diff = ma.mean - mb.mean;
    if (va + vb == 0) {
        w.t = diff == 0 ? 0.0 : std::copysign(std::numeric_limits<double>::infinity(), diff);
        w.df = ma.n + mb.n - 2;
        return w;
    }
    w.t = diff / std::sqrt(va + vb);
    w.df = (va + vb) * (va + vb) / (va * va / (ma.n - 1) + vb * vb / (mb.n - 1));
    return w;
}

} // namespace dodge::agent::metrics
