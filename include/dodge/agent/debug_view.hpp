/** What the debug pane shows, computed without a terminal: value, policy and visit maps over
 *  where the NPC could be, the solver's status, and value iteration stepped sweep by sweep. */
#pragma once

#include "dodge/agent/learning_npc.hpp"
#include "dodge/core/world.hpp"
#include "dodge/learning/value_iteration.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace dodge::agent {

/** Which of the NPC's levels the pane looks at. Zone always exists; Ego only for --state ego. */
enum class ViewLevel { Zone, Ego };

/**
 * What the map assumes about balls. Live: as they are now. Off: no ball. On: a ball that matters
 * (zone level: the threat bit set; ego level: a ball coming from the east on self's line, two
 * ticks away, i.e. flying W with offset 0 and eta 2 -- the situation where the dodge is decided).
 */
enum class BallSlice { Live, Off, On };

/** One place on the map: a zone (zone level) or a cell (ego level) the NPC could stand in. */
struct MapEntry {
    int state = -1;        ///< state of the NPC standing here; -1: it cannot stand here
    bool obstacle = false; ///< ego level: an obstacle cell (state -1)
    double value = 0;      ///< V(state): the solved policy's, or the stepped solver's V_t
    double visits = 0;     ///< sum_a N(state, a) observed so far
    /** The action shown. None: no policy or no sweep yet; a tie for the best action (e.g. a
     *  state never visited: its argmax would only be the tie broken to N); or, live on the ego
     *  level, a state without an incoming ball, where the zone level steers instead. */
    core::Dir arrow = core::Dir::None;
    /** True when the NPC follows `arrow` here. False when the state was visited fewer than
     *  `confidence` times, so the FSM decides and `arrow` is only the raw argmax. Always true
     *  in step mode (the arrow is the stepped solver's argmax). */
    bool sure = false;
    bool changed = false; ///< step mode: the argmax changed in the last sweep
};

/** A width x height map of entries, row-major (y * width + x). */
struct ValueMap {
    ViewLevel level = ViewLevel::Zone;
    int width = 0;
    int height = 0;
    /** Terminal columns per row that make one entry look as it does in the arena (2 per cell). */
    double aspect = 2.0;
    std::vector<MapEntry> entries;
    core::Vec2 npc{-1, -1};    ///< where the NPC really is, in map coordinates
    core::Vec2 player{-1, -1}; ///< the slice's player (live or pinned), in map coordinates
    core::Vec2 cursor{-1, -1}; ///< the cursor (the NPC's position while it follows the game)
    bool hasValues = false;    ///< a policy exists, or step mode is on
    double minValue = 0;       ///< over the entries with a state (0 when none)
    double maxValue = 0;
    double maxVisits = 0;

    const MapEntry& at(int x, int y) const {
        return entries[static_cast<std::size_t>(y * width + x)];
    }
    bool contains(core::Vec2 p) const {
        return p.x >= 0 && p.y >= 0 && p.x < width && p.y < height;
    }
};

/** The state under the cursor, with all four actions. */
struct CursorInfo {
    int state = -1;
    std::string description; ///< StateEncoder::describe()
    bool hasQ = false;
    double value = 0;
    std::array<double, 4> q{};      ///< Q(state, a), a = N E S W
    std::array<double, 4> visits{}; ///< N(state, a)
    core::Dir arrow = core::Dir::None;
    bool sure = false;
};

/** Solver figures for the level shown: the last solve's, or the stepped solver's. */
struct SolverStatus {
    bool available = false; ///< a solve exists, or step mode is on
    bool stepping = false;
    std::size_t sweeps = 0; ///< t
    /** MaxNorm: residual is max_s |V_t - V_t-1| (+inf before the first sweep) and bound is on
     *  |V - V*|; Span (a background solve): residual is span(V_t - V_t-1) and bound is on the
     *  policy's loss. bound = learning::stopBound(stopRule, epsilon, gamma). */
    learning::StopRule stopRule = learning::StopRule::MaxNorm;
    double residual = 0;
    double bound = 0;
    double epsilon = 0;
    double gamma = 0;
    bool converged = false;
    double solveMs = 0;                    ///< wall-clock of the last solve (live only)
    std::int64_t tickAtSolve = -1;         ///< live only
    std::uint64_t observations = 0;        ///< recorded into this level so far
    std::uint64_t observationsAtSolve = 0; ///< in the solve (live) or the snapshot (step mode)
    int states = 0;
    std::vector<double> recentResiduals; ///< step mode: the last few sweeps, oldest first
};

/** Everything the pane draws, for one frame. */
struct DebugSnapshot {
    ValueMap map;
    CursorInfo cursor;
    SolverStatus solver;
    bool hasEgo = false;
    bool playerPinned = false;
    bool cursorFollows = true; ///< the cursor sits on the NPC (no cursor key pressed yet)
    BallSlice ball = BallSlice::Live;
    bool liveBall = false; ///< what Live means now: the NPC's threat bit / an incoming ball
    bool numbers = false;
    bool showVisits = false;
    int zones = 0; ///< G
    /** What moved the NPC last (moveSourceName), empty while the FSM trains. */
    std::string moveRule;
    /** The zone level's learned reward (--reward learned), empty otherwise: a heading, then
     *  "feature learned (hand-set)" items, marked ^ or v where it moved by more than 0.05. */
    std::vector<std::string> learnedReward;
};

/**
 * Value iteration on a snapshot of one level's model (MdpLevel::model(), solverRewards(),
 * solverSettings()), from V = 0, one Jacobi sweep at a time: the paper's Figure 1 as the pane
 * steps it. Remembers which argmax changed in the last sweep (sweep 1 compares with the
 * solver's initial policy, action 0 everywhere).
 */
class ValueStepper {
public:
    ValueStepper(const MdpLevel& level, ViewLevel which);

    /** One sweep. */
    void step();
    /** Sweeps until converged (or maxSweeps); returns the number of sweeps run. */
    std::size_t solve();
    /** V = 0, t = 0, nothing changed. */
    void reset();

    const learning::ValueIteration& solver() const { return vi_; }
    /** Per state: the argmax changed in the last sweep. */
    const std::vector<char>& changed() const { return changed_; }
    ViewLevel level() const { return level_; }
    std::uint64_t observations() const { return observations_; }

private:
    learning::ValueIteration vi_;
    ViewLevel level_;
    std::uint64_t observations_;
    std::vector<char> changed_;
    learning::Policy before_;
};

/**
 * The pane's state (level, slice, cursor, toggles, step mode) and the computations behind it.
 *
 * The map: for every zone (zone level) or cell (ego level) c, the state the NPC would be in at c
 * with everything else as in the slice, and its value and policy action. The slice follows the
 * live game until a key pins it: the player's position (zone or cell) to the cursor, the ball
 * to Off or On. Zone level: s(c) = compose(zone c, player's zone, threat), threat being the NPC's
 * live threat bit (or the slice's). Ego level: s(c) = encode(world with the NPC at cell c, its
 * hit flag cleared), the ball feature replaced when the ball is not Live; obstacle cells and the
 * player's cell have no state. So the ego map varies with walls, obstacles, the player and live
 * balls near c, which is what the egocentric state sees.
 *
 * Everything reads the NPC and world passed in (nothing is kept between frames but the stepper's
 * snapshot), so a re-solve or a restart shows up on the next frame.
 */
class DebugView {
public:
    static constexpr std::size_t kRecentResiduals = 6;

    ViewLevel level() const { return level_; }
    /** Zone <-> ego; false (and nothing changes) when the NPC has no ego level. Resets the
     *  cursor and the slice (their coordinates differ); in step mode, re-snapshots. */
    bool toggleLevel(const LearningNpc& npc);

    /** Move the cursor one place (from the NPC's position the first time), clamped to the map. */
    void moveCursor(core::Dir d, const LearningNpc& npc, const core::World& world);
    /** Pin the slice's player to the cursor; false when the cursor is on an obstacle. */
    bool pinPlayer(const LearningNpc& npc, const core::World& world);
    /** Live -> Off -> On -> Live. */
    BallSlice cycleBall();
    /** Follow the live game again: no pinned player, the live ball, the cursor on the NPC. */
    void follow();
    void toggleNumbers() { numbers_ = !numbers_; }
    void toggleVisits() { visits_ = !visits_; }
    bool numbers() const { return numbers_; }
    bool showVisits() const { return visits_; }

    bool stepping() const { return stepper_.has_value(); }
    /** Snapshot the current level's model and start from V = 0. */
    void enterStep(const LearningNpc& npc);
    void leaveStep() { stepper_.reset(); }
    void stepOnce();
    /** Returns the sweeps run. */
    std::size_t stepToConvergence();
    void resetStep();
    const ValueStepper* stepper() const { return stepper_ ? &*stepper_ : nullptr; }

    DebugSnapshot snapshot(const LearningNpc& npc, const core::World& world) const;
    /** Map size for the level shown (G x G, or the arena's cells). */
    core::Vec2 mapSize(const LearningNpc& npc, const core::World& world) const;

private:
    const MdpLevel& levelOf(const LearningNpc& npc) const;
    core::Vec2 npcOnMap(const LearningNpc& npc, const core::World& world) const;

    ViewLevel level_ = ViewLevel::Zone;
    std::optional<core::Vec2> cursor_;
    std::optional<core::Vec2> pinnedPlayer_;
    BallSlice ball_ = BallSlice::Live;
    bool numbers_ = false;
    bool visits_ = false;
    std::optional<ValueStepper> stepper_;
};

/** The ego level's On ball (see BallSlice): flying W (coming from the east), offset 0, eta 2. */
inline constexpr core::Dir kSliceBallDir = core::Dir::W;
inline constexpr int kSliceBallEta = 2;

} // namespace dodge::agent
