/** Scripted "human" styles that stand in for a player in tests and experiments. */
#pragma once

#include "dodge/control/controller.hpp"
#include "dodge/core/rng.hpp"

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace dodge::control {

/**
 * Dodges perpendicular to a ball on its line, taking its preferred side (north for a ball flying
 * east or west, west for one flying north or south) with probability `sidePreference`; otherwise
 * keeps a middle distance with short random strafes and throws when in line. Never steps into an
 * approaching ball's path.
 */
class Sidestepper final : public Controller {
public:
    explicit Sidestepper(std::uint64_t seed, double sidePreference = 0.7)
        : rng_(seed), preference_(sidePreference) {}
    core::Command decide(const core::World& world, int self) override;
    std::string_view name() const override { return "sidestepper"; }
    double sidePreference() const { return preference_; }

private:
    core::Rng rng_;
    double preference_;
    core::Dir strafe_ = core::Dir::N;
};

/** Holds a distance of about `range` cells and circles the opponent (clockwise, reversing when
 *  blocked), dodging balls on its line; throws when in line. */
class Kiter final : public Controller {
public:
    explicit Kiter(std::uint64_t seed, int range = 7) : rng_(seed), range_(range) {}
    core::Command decide(const core::World& world, int self) override;
    std::string_view name() const override { return "kiter"; }

private:
    core::Rng rng_;
    int range_;
    bool clockwise_ = true;
};

/** Closes in on the opponent and throws at every chance; dodges only balls about to arrive. */
class Charger final : public Controller {
public:
    explicit Charger(std::uint64_t seed) : rng_(seed) {}
    core::Command decide(const core::World& world, int self) override;
    std::string_view name() const override { return "charger"; }

private:
    core::Rng rng_;
};

/**
 * The throw rule a player has: a ball goes only the way the character faces after this tick's
 * move (the move's direction when it moves, else its current facing), and only when the
 * opponent is in line with a clear path within `range` cells of the cell the move lands on.
 * Returns the throw direction or None (also None while the cooldown runs).
 */
core::Dir facingThrow(const core::World& world, int self, core::Dir move, int range);

/**
 * Side-biased relative to the ball: when a ball comes along its line it dodges to its own left
 * as seen facing the ball (turnLeft(opposite(ballDir)), the frame of metrics::leftOfBall) with
 * probability `leftShare`, else to its right. In compass terms that is no preference at all.
 * Otherwise keeps about `range` cells (Manhattan) from the opponent, strafing sideways to it,
 * and throws by the player's rule (facingThrow), turning to the opponent when in line. Never
 * steps into an approaching ball's path.
 */
class Lefty final : public Controller {
public:
    explicit Lefty(std::uint64_t seed, int range = 7, double leftShare = 0.85)
        : rng_(seed), range_(range), leftShare_(leftShare) {}
    core::Command decide(const core::World& world, int self) override;
    std::string_view name() const override { return "lefty"; }
    double leftShare() const { return leftShare_; }

private:
    core::Rng rng_;
    int range_;
    double leftShare_;
    bool strafeLeft_ = true;
};

/**
 * Keeps far away (about `range` cells Manhattan) and stands still most ticks: it steps only to
 * restore its distance, to get a line on the opponent, to turn to it for a throw, or to dodge
 * (either side). Throws from any range along a clear line, by the player's facing rule.
 */
class Sniper final : public Controller {
public:
    explicit Sniper(std::uint64_t seed, int range = 14) : rng_(seed), range_(range) {}
    core::Command decide(const core::World& world, int self) override;
    std::string_view name() const override { return "sniper"; }

private:
    core::Rng rng_;
    int range_;
};

/**
 * Closes to about `range` cells and circles the opponent there counter-clockwise; throws at every
 * chance (turning to the opponent when in line). Reacts late: it notices a ball coming along its
 * line only after the ball has been there `reactionDelay` ticks, and until then neither dodges it
 * nor moves out of its path (it still never steps into a ball's path on purpose).
 */
class Brawler final : public Controller {
public:
    explicit Brawler(std::uint64_t seed, int range = 4, int reactionDelay = 3)
        : rng_(seed), range_(range), delay_(reactionDelay) {}
    core::Command decide(const core::World& world, int self) override;
    std::string_view name() const override { return "brawler"; }
    void reset() override {
        seenBall_ = -1;
        seenTicks_ = 0;
    }

private:
    core::Rng rng_;
    int range_;
    int delay_;
    int seenBall_ = -1; ///< id of the ball on its line it is watching
    int seenTicks_ = 0; ///< ticks that ball has been on its line
};

/**
 * Runs along the walls and obstacle edges (a wall follower, wall on its right hand at first),
 * keeping about `range` cells from the opponent: when the opponent blocks its way (its next step
 * along the wall brings it closer and inside range - 3 cells, or onto the opponent) it turns
 * round, at most once per 7 ticks, and follows the wall the other way. Dodges to the side that
 * keeps it by a wall when it can; throws by the player's facing rule, sometimes stepping off the
 * wall to face the opponent.
 */
class Wallrunner final : public Controller {
public:
    explicit Wallrunner(std::uint64_t seed, int range = 10) : rng_(seed), range_(range) {}
    core::Command decide(const core::World& world, int self) override;
    std::string_view name() const override { return "wallrunner"; }
    void reset() override {
        heading_ = core::Dir::N;
        rightHand_ = true;
        sinceReverse_ = 0;
    }

private:
    core::Rng rng_;
    int range_;
    core::Dir heading_ = core::Dir::N;
    bool rightHand_ = true; ///< the wall is on its right (else on its left)
    int sinceReverse_ = 0;
};

/**
 * Keeps about `cells` cells (Manhattan) from the opponent while playing a whole game (issue 16's
 * distance demonstrators, `keeperN`): dodges a ball on its line (either side, most often the one
 * that lands nearer its distance), throws by the player's facing rule when in line within
 * max(12, cells + 2) cells (turning to the opponent for it: mostly when at its distance or
 * farther, now and then while backing off), and when calm steers the distance: approaches when
 * farther than cells + 1 (mostly waiting instead while the opponent is coming anyway), retreats
 * when closer than cells - 1 (the step that gains most distance and room), and in the band backs
 * off or steps in towards the middle of it (answering the opponent's last step), strafes, wanders,
 * lines up for a throw or stands, at random. Cornered, when no step gains distance, it slides
 * along the wall (keeping one direction round the walls until its step gains distance again)
 * instead of standing in the corner. Never steps into an approaching ball's path. Deterministic
 * per seed.
 */
class Keeper final : public Controller {
public:
    static constexpr int kMinCells = 1;
    static constexpr int kMaxCells = 40;

    /** `cells` in kMinCells..kMaxCells. */
    Keeper(int cells, std::uint64_t seed);
    core::Command decide(const core::World& world, int self) override;
    std::string_view name() const override { return name_; }
    void reset() override {
        strafeLeft_ = true;
        slide_ = core::Dir::None;
        slideTicks_ = 0;
        lastOpponent_ = {-1, -1};
    }
    int cells() const { return cells_; }
    /** The farthest it throws from: max(12, cells + 2). */
    int throwRange() const;

private:
    core::Dir retreat(const core::World& world, int self);
    core::Dir inBand(const core::World& world, int self);
    /** How much closer the opponent's last step brought it (-1, 0 or 1; 0 on the first tick). */
    int closing(const core::World& world, int self) const;

    core::Rng rng_;
    int cells_;
    std::string name_;
    bool strafeLeft_ = true;
    core::Dir slide_ = core::Dir::None; ///< the wall slide it is on while cornered
    int slideTicks_ = 0;
    core::Vec2 lastOpponent_{-1, -1}; ///< the opponent's cell last tick (x < 0: none yet)
};

/** N for a name `keeperN` with N a decimal integer (no sign, no leading zero) in
 *  Keeper::kMinCells..kMaxCells; nullopt for any other name. */
std::optional<int> keeperCells(std::string_view name);

/** True when a 4-neighbour of `p` is a wall or an obstacle (not free). */
bool besideWall(const core::Arena& arena, core::Vec2 p);

/** The fixed demonstrator names: sidestepper, kiter, charger, random, lefty, sniper, brawler,
 *  wallrunner, keyboard (the default set of `dodgeball experiment`). The keepers (`keeperN`, a
 *  family) are not in it; see isDemonstratorName. */
std::vector<std::string_view> demonstratorNames();
/** The names as help text: the fixed names and "keeperN (N = 1..40)", comma-separated. */
std::string demonstratorNamesText();
/** True for a fixed name or a keeperN: exactly the names makeDemonstrator knows. */
bool isDemonstratorName(std::string_view name);
/** A demonstrator by name, or nullptr for an unknown name. */
std::unique_ptr<Controller> makeDemonstrator(std::string_view name, std::uint64_t seed);

} // namespace dodge::control
