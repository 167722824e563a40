// The debug pane's computations: maps over the NPC's possible positions, solver status, stepping.
#include "dodge/agent/debug_view.hpp"

#include "dodge/agent/ego_encoder.hpp"
#include "dodge/agent/paper_encoder.hpp"
#include "dodge/learning/value_iteration.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>

namespace dodge::agent {

using core::Dir;
using core::kNpc;
using core::kPlayer;
using core::Vec2;

ValueStepper::ValueStepper(const MdpLevel& level, ViewLevel which)
    : vi_(level.model(), level.solverRewards(), level.solverSettings()), level_(which),
      observations_(level.experience().recordCount()),
      changed_(static_cast<std::size_t>(level.numStates()), 0), before_(vi_.policy()) {}

void ValueStepper::step() {
    before_ = vi_.policy();
    vi_.step();
    const learning::Policy& now = vi_.policy();
    for (std::size_t s = 0; s < now.size(); ++s) {
        changed_[s] = now[s] != before_[s] ? 1 : 0;
    }
}

std::size_t ValueStepper::solve() {
    std::size_t n = 0;
    while (!vi_.converged() && vi_.sweeps() < vi_.settings().maxSweeps) {
        step();
        ++n;
    }
    return n;
}

void ValueStepper::reset() {
    vi_.reset();
    std::fill(changed_.begin(), changed_.end(), 0);
    before_ = vi_.policy();
}

const MdpLevel& DebugView::levelOf(const LearningNpc& npc) const {
    if (level_ == ViewLevel::Ego && npc.egoLevel() != nullptr) {
        return *npc.egoLevel();
    }
    return npc.zoneLevel();
}

core::Vec2 DebugView::mapSize(const LearningNpc& npc, const core::World& world) const {
    if (level_ == ViewLevel::Ego && npc.egoLevel() != nullptr) {
        return {world.arena.width(), world.arena.height()};
    }
    const int G = npc.zoneEncoder().zones().G();
    return {G, G};
}

core::Vec2 DebugView::npcOnMap(const LearningNpc& npc, const core::World& world) const {
    const Vec2 pos = world.chars[kNpc].pos;
    if (level_ == ViewLevel::Ego && npc.egoLevel() != nullptr) {
        return pos;
    }
    const ZoneGrid& zones = npc.zoneEncoder().zones();
    const int z = zones.zoneOf(pos);
    return {zones.zx(z), zones.zy(z)};
}

bool DebugView::toggleLevel(const LearningNpc& npc) {
    if (npc.egoLevel() == nullptr) {
        return false;
    }
    level_ = level_ == ViewLevel::Zone ? ViewLevel::Ego : ViewLevel::Zone;
    follow();
    if (stepper_) {
        enterStep(npc);
    }
    return true;
}

void DebugView::moveCursor(core::Dir d, const LearningNpc& npc, const core::World& world) {
    const Vec2 size = mapSize(npc, world);
    Vec2 c = cursor_ ? *cursor_ : npcOnMap(npc, world);
    c = core::stepFrom(c, d);
    c.x = std::clamp(c.x, 0, size.x - 1);
    c.y = std::clamp(c.y, 0, size.y - 1);
    cursor_ = c;
}

bool DebugView::pinPlayer(const LearningNpc& npc, const core::World& world) {
    const Vec2 c = cursor_ ? *cursor_ : npcOnMap(npc, world);
    if (level_ == ViewLevel::Ego && npc.egoLevel() != nullptr && !world.arena.free(c)) {
        return false;
    }
    pinnedPlayer_ = c;
    return true;
}

BallSlice DebugView::cycleBall() {
    ball_ = ball_ == BallSlice::Live  ? BallSlice::Off
            : ball_ == BallSlice::Off ? BallSlice::On
                                      : BallSlice::Live;
    return ball_;
}

void DebugView::follow() {
    cursor_.reset();
    pinnedPlayer_.reset();
    ball_ = BallSlice::Live;
}

void DebugView::enterStep(const LearningNpc& npc) {
    const ViewLevel which =
        level_ == ViewLevel::Ego && npc.egoLevel() != nullptr ? ViewLevel::Ego : ViewLevel::Zone;
    stepper_.emplace(levelOf(npc), which);
}

void DebugView::stepOnce() {
    if (stepper_) {
        stepper_->step();
    }
}

std::size_t DebugView::stepToConvergence() {
    return stepper_ ? stepper_->solve() : 0;
}

void DebugView::resetStep() {
    if (stepper_) {
        stepper_->reset();
    }
}

namespace {

/** Where the values, Q and arrows come from: the stepped solver, the last solve, or nothing. */
struct ValueSource {
    const Eigen::VectorXd* values = nullptr;
    const learning::StateActionMatrix* q = nullptr;
    const learning::Policy* policy = nullptr;
    const std::vector<char>* changed = nullptr;
    bool stepping = false;
    bool arrows = false; ///< step mode before the first sweep has no argmax yet
};

void fillEntry(
    MapEntry& e, const MdpLevel& level, const ValueSource& src, bool fallback, bool egoLevel) {
    if (e.state < 0) {
        return;
    }
    const auto s = static_cast<std::size_t>(e.state);
    e.visits = level.stateVisits(e.state);
    if (src.values == nullptr || s >= static_cast<std::size_t>(src.values->size())) {
        return;
    }
    e.value = (*src.values)[static_cast<Eigen::Index>(s)];
    if (!src.arrows) {
        return;
    }
    // A tie for the best action (e.g. an unvisited state, where every action's row is the
    // prior) has no preferred action: its argmax would only be the tie broken to N.
    const auto row = static_cast<Eigen::Index>(s);
    const auto best = static_cast<Eigen::Index>((*src.policy)[s]);
    bool tie = false;
    for (Eigen::Index a = 0; a < src.q->cols(); ++a) {
        const double qb = (*src.q)(row, best);
        if (a != best && qb - (*src.q)(row, a) <= 1e-12 * (1.0 + std::abs(qb))) {
            tie = true;
        }
    }
    const Dir raw = tie ? Dir::None : core::dirFromIndex(static_cast<int>((*src.policy)[s]));
    if (src.stepping) {
        e.arrow = raw;
        e.sure = true;
        e.changed = (*src.changed)[s] != 0;
        return;
    }
    // The NPC consults the ego level only while a ball is coming (LearningNpc::learnedMove);
    // elsewhere the zone level decides, so the ego arrow there is not what the NPC does.
    const bool used = egoLevel ? level.encoder().threatened(e.state) : true;
    const Dir act = used ? level.act(e.state, fallback) : Dir::None;
    e.sure = act != Dir::None;
    // A never-visited state's argmax is a tie broken to N: no arrow says more.
    e.arrow = e.sure ? act : (e.visits > 0 && used ? raw : Dir::None);
}

} // namespace

DebugSnapshot DebugView::snapshot(const LearningNpc& npc, const core::World& world) const {
    DebugSnapshot snap;
    const bool ego = level_ == ViewLevel::Ego && npc.egoLevel() != nullptr;
    const MdpLevel& level = levelOf(npc);
    const ZoneGrid& zones = npc.zoneEncoder().zones();
    snap.hasEgo = npc.egoLevel() != nullptr;
    snap.playerPinned = pinnedPlayer_.has_value();
    snap.cursorFollows = !cursor_.has_value();
    snap.ball = ball_;
    snap.numbers = numbers_;
    snap.showVisits = visits_;
    snap.zones = zones.G();
    if (npc.effectiveMode() != Mode::Fsm) {
        snap.moveRule = moveSourceName(npc.lastSource());
    }
    if (const auto& zs = npc.zoneLevel().solved(); zs && zs->reward) {
        const LearnedReward& r = *zs->reward;
        snap.learnedReward.push_back(fmt::format("reward learned from {:.0f} options{}:",
                                                 r.observations,
                                                 r.converged ? "" : " (fitting)"));
        for (Eigen::Index k = 0; k < r.weights.size(); ++k) {
            const double moved = r.weights(k) - r.handSet(k);
            snap.learnedReward.push_back(fmt::format("{} {:.2f}{} ({:.2f})",
                                                     rewardFeatureName(static_cast<int>(k)),
                                                     r.weights(k),
                                                     moved > 0.05    ? "^"
                                                     : moved < -0.05 ? "v"
                                                                     : "",
                                                     r.handSet(k)));
        }
    }

    // The stepper belongs to the level it was made for; after a level switch it is rebuilt.
    const ValueStepper* stepper =
        stepper_ && (stepper_->level() == ViewLevel::Ego) == ego ? &*stepper_ : nullptr;
    ValueSource src;
    const std::optional<SolvedPolicy>& solved = level.solved();
    if (stepper != nullptr) {
        const learning::ValueIteration& vi = stepper->solver();
        src = {&vi.values(), &vi.q(), &vi.policy(), &stepper->changed(), true, vi.sweeps() > 0};
    } else if (solved) {
        src = {&solved->values, &solved->q, &solved->policy, nullptr, false, true};
    }

    ValueMap& map = snap.map;
    map.level = ego ? ViewLevel::Ego : ViewLevel::Zone;
    const Vec2 size = mapSize(npc, world);
    map.width = size.x;
    map.height = size.y;
    map.npc = npcOnMap(npc, world);
    map.cursor = cursor_ ? *cursor_ : map.npc;
    map.hasValues = src.values != nullptr;
    map.entries.assign(static_cast<std::size_t>(size.x * size.y), MapEntry{});
    const bool fallback = npc.config().fallback;

    if (!ego) {
        const int W = world.arena.width();
        const int H = world.arena.height();
        map.aspect =
            2.0 * (static_cast<double>(W) / zones.G()) / (static_cast<double>(H) / zones.G());
        const int liveZone = zones.zoneOf(world.chars[kPlayer].pos);
        const int playerZone =
            pinnedPlayer_ ? pinnedPlayer_->y * zones.G() + pinnedPlayer_->x : liveZone;
        map.player = {zones.zx(playerZone), zones.zy(playerZone)};
        snap.liveBall = PaperEncoder::ballNear(world, kNpc);
        const bool threat = ball_ == BallSlice::Live ? snap.liveBall : ball_ == BallSlice::On;
        const PaperEncoder& enc = npc.zoneEncoder();
        for (int z = 0; z < zones.count(); ++z) {
            MapEntry& e = map.entries[static_cast<std::size_t>(z)];
            e.state = enc.compose({z, playerZone, threat});
            fillEntry(e, level, src, fallback, ego);
        }
    } else {
        const auto& enc = static_cast<const EgoEncoder&>(level.encoder());
        core::World w = world;
        if (pinnedPlayer_) {
            w.chars[kPlayer].pos = *pinnedPlayer_;
        }
        map.player = w.chars[kPlayer].pos;
        snap.liveBall = enc.features(world, kNpc).ball >= 2;
        w.chars[kNpc].hit = false;
        for (int y = 0; y < size.y; ++y) {
            for (int x = 0; x < size.x; ++x) {
                MapEntry& e = map.entries[static_cast<std::size_t>(y * size.x + x)];
                const Vec2 c{x, y};
                if (!w.arena.free(c)) {
                    e.obstacle = true;
                    continue;
                }
                if (c == w.chars[kPlayer].pos) {
                    continue;
                }
                w.chars[kNpc].pos = c;
                EgoEncoder::Features f = enc.features(w, kNpc);
                if (ball_ == BallSlice::Off) {
                    f.ball = 0;
                    f.ballDir = Dir::None;
                    f.offset = 0;
                    f.eta = 0;
                } else if (ball_ == BallSlice::On) {
                    f.ball = 2;
                    f.ballDir = kSliceBallDir;
                    f.offset = 0;
                    f.eta = kSliceBallEta;
                }
                e.state = enc.compose(f);
                fillEntry(e, level, src, fallback, ego);
            }
        }
    }

    bool any = false;
    for (const MapEntry& e : map.entries) {
        if (e.state < 0) {
            continue;
        }
        map.maxVisits = std::max(map.maxVisits, e.visits);
        if (!map.hasValues) {
            continue;
        }
        map.minValue = any ? std::min(map.minValue, e.value) : e.value;
        map.maxValue = any ? std::max(map.maxValue, e.value) : e.value;
        any = true;
    }

    // The cursor's state: the NPC at the cursor, everything else as in the slice.
    CursorInfo& cur = snap.cursor;
    if (map.contains(map.cursor)) {
        const MapEntry& e = map.at(map.cursor.x, map.cursor.y);
        cur.state = e.state;
        if (e.state >= 0) {
            const auto s = static_cast<std::size_t>(e.state);
            cur.description = level.encoder().describe(e.state);
            cur.value = e.value;
            cur.arrow = e.arrow;
            cur.sure = e.sure;
            for (std::size_t a = 0; a < 4; ++a) {
                cur.visits[a] = level.experience().visits(s, a);
            }
            if (src.q != nullptr && static_cast<Eigen::Index>(s) < src.q->rows() &&
                (!src.stepping || src.arrows)) {
                cur.hasQ = true;
                for (std::size_t a = 0; a < 4; ++a) {
                    cur.q[a] = (*src.q)(static_cast<Eigen::Index>(s), static_cast<Eigen::Index>(a));
                }
            }
        }
    }

    SolverStatus& st = snap.solver;
    st.observations = level.experience().recordCount();
    st.states = level.numStates();
    const learning::ValueIterationSettings settings = level.solverSettings();
    st.epsilon = settings.epsilon;
    st.gamma = settings.gamma;
    if (stepper != nullptr) {
        const learning::ValueIteration& vi = stepper->solver();
        st.available = true;
        st.stepping = true;
        st.sweeps = vi.sweeps();
        st.residual = vi.residual();
        st.bound = vi.bound();
        st.epsilon = vi.settings().epsilon;
        st.gamma = vi.settings().gamma;
        st.converged = vi.converged();
        st.observationsAtSolve = stepper->observations();
        const std::vector<double>& h = vi.residualHistory();
        const std::size_t from = h.size() > kRecentResiduals ? h.size() - kRecentResiduals : 0;
        st.recentResiduals.assign(h.begin() + static_cast<std::ptrdiff_t>(from), h.end());
    } else if (solved) {
        st.available = true;
        st.sweeps = solved->sweeps;
        st.stopRule = solved->stopRule;
        st.residual = solved->residual;
        st.bound = solved->bound;
        st.converged = solved->converged;
        st.solveMs = solved->solveMs;
        st.tickAtSolve = solved->tickAtSolve;
        st.observationsAtSolve = solved->observationsAtSolve;
    } else {
        st.bound = learning::stopBound(st.stopRule, settings.epsilon, settings.gamma);
    }
    return snap;
}

} // namespace dodge::agent
