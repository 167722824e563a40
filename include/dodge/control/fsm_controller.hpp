/** The FSM opponent: the NPC's training-phase brain (wander / approach / retreat / dodge / goal).
 */
#pragma once

#include "dodge/control/controller.hpp"
#include "dodge/core/rng.hpp"

#include <optional>

namespace dodge::control {

/**
 * A small, readable state machine. Every tick it re-evaluates, in priority order:
 *
 *   any state --(an opponent ball on my row/column, coming at me, <= threatWindow cells)--> Dodge
 *   Dodge     --(no ball on my line any more)------------------------> re-evaluate below
 *   --(a goal cell is set, by the mdp-fsm mode)-----------------------> Goal (walk to it)
 *   --(opponent farther than farDistance)------------------------------> Approach
 *   --(opponent closer than nearDistance)------------------------------> Retreat
 *   --(otherwise)-------------------------------------------------------> Wander
 *
 *   --(not dodging, the opponent in line within throwRange, the cooldown over and the reaction
 *      delay spent)---------------------------------------------------> Aim (face them, throw)
 *
 * Dodge steps perpendicular to the ball (a random safe side); every move, in every state, is
 * refused if it lands in the path of an approaching ball (without that rule a simulated FSM was hit
 * more often than a random walker). `mistakeRate` replaces the chosen move by a uniformly random
 * one (the deliberate mistakes that make it beatable). Every switch records a reason.
 *
 * Throwing follows the player's rules (issue 12, "fair throwing"): a throw goes only the way the
 * NPC faces after this tick's move (the move when moving, else its facing: ScriptCommand::resolve's
 * rule for the keyboard), so turning costs it a step that way, as it costs the player; and a chance
 * (the opponent in line with a clear path within throwRange) must have been in sight for more than
 * `reactionTicks` consecutive ticks before it is taken: the human's reaction time. The rule lives
 * here, in the controller, not in the engine, so scripts and recordings keep their meaning.
 */
class FsmController final : public Controller {
public:
    enum class State { Wander, Approach, Retreat, Dodge, Goal, Aim };

    struct Params {
        int threatWindow = 8; ///< cells ahead of a ball at which it is dodged
        int nearDistance = 4; ///< Manhattan; closer than this: retreat
        int farDistance = 9;  ///< farther than this: approach
        int throwRange = 12;
        double mistakeRate = 0.2;
        double throwProbability = 1.0; ///< chance to take an available throw
        int wanderPersistence = 4;     ///< ticks a wander direction is kept (on average)
        /** Ticks between first seeing a throw chance and taking it (3 = 300 ms at 10 tps, a
         *  human's reaction; the learning NPC adds its difficulty, see AgentConfig). */
        int reactionTicks = 3;
        friend bool operator==(const Params&, const Params&) = default;
    };

    explicit FsmController(std::uint64_t seed);
    FsmController(std::uint64_t seed, Params params);

    core::Command decide(const core::World& world, int self) override;
    std::string_view name() const override { return "fsm"; }
    void reset() override;

    /** The mdp-fsm mode's goal: walk to this cell (dodging on the way); nullopt to clear. */
    void setGoal(std::optional<core::Vec2> goal) { goal_ = goal; }
    std::optional<core::Vec2> goal() const { return goal_; }

    /** The move this FSM would make without throwing (used by hybrid modes). */
    core::Dir chooseMove(const core::World& world, int self);

    /**
     * The FSM's throwing rule for a tick in which self makes `move` (None = no throw): the
     * direction it faces after the move, if the opponent is in line that way and the chance has
     * been in sight for more than `reaction` ticks (params().reactionTicks in the first form).
     * Call it once per tick: it counts the ticks a chance has been in sight. With `memory` > 0,
     * a chance out of sight for at most `memory` ticks in a row is remembered: the count is kept
     * (not raised) meanwhile, so one that flickers (the opponent stepping on and off the line)
     * ripens too; the throw itself still needs the opponent in line. As for any throw, that
     * line is judged from where this tick's move lands, so a remembered chance may be taken by
     * stepping onto the line and throwing in one tick, as the player may (the keyboard rule).
     */
    core::Dir throwFor(const core::World& world, int self, core::Dir move);
    core::Dir
    throwFor(const core::World& world, int self, core::Dir move, int reaction, int memory = 0);

    /** The move that turns self to throw when a throw is due this tick (the chance in sight
     *  longer than the reaction, cooldown over): None to stand when already facing the
     *  opponent, else the step towards them; nullopt when no throw is due. The FSM's Aim
     *  state; the learning NPC uses it too, so both sides turn to throw as the player must. */
    std::optional<core::Dir> aimMove(const core::World& world, int self) const;
    /** Ticks (up to the last throwFor) in which a throw chance was in sight, consecutive but
     *  for the gaps throwFor's `memory` bridges. */
    int chanceTicks() const { return chanceTicks_; }

    State state() const { return state_; }
    const char* reason() const { return reason_; }
    const Params& params() const { return params_; }
    Params& params() { return params_; }

private:
    void enter(State s, const char* why);
    core::Dir dodgeMove(const core::World& world, int self, core::Dir ballDir);
    core::Dir wanderMove(const core::World& world, int self);

    core::Rng rng_;
    Params params_;
    State state_ = State::Wander;
    const char* reason_ = "start";
    core::Dir wanderDir_ = core::Dir::None;
    std::optional<core::Vec2> goal_;
    int chanceTicks_ = 0;   ///< see chanceTicks()
    int unseenTicks_ = 0;   ///< ticks in a row the remembered chance has been out of sight
    int lastReaction_ = -1; ///< the reaction throwFor last used (-1: params_.reactionTicks)
};

const char* stateName(FsmController::State s);

} // namespace dodge::control
