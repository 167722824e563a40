/** The learning NPC: an FSM while training, then the learned policy in the paper's modes. */
#pragma once

#include "dodge/agent/agent_config.hpp"
#include "dodge/agent/calm_style.hpp"
#include "dodge/agent/mdp_level.hpp"
#include "dodge/agent/paper_encoder.hpp"
#include "dodge/control/controller.hpp"
#include "dodge/control/fsm_controller.hpp"

#include <memory>
#include <optional>

namespace dodge::agent {

/**
 * A Controller for the NPC that also watches every tick. Levels:
 *   - state paper: one level, the paper's zone state; in mdp mode its action is taken every tick.
 *   - state ego (default): a zone level (the paper's state, recorded on zone change) picks a goal
 *     zone every `replan` ticks, walked to cell by cell ("MDP reasoning"); an egocentric cell
 *     level decides every move while a ball is coming ("MDP steering" of the dodge).
 * Modes: fsm (training), mdp, mdp-fsm (the zone policy picks goals, the FSM walks and dodges),
 * hybrid (each tick the mdp move with probability mdpShare, else the FSM's). Before a policy has
 * been computed every mode plays as fsm. Throwing always follows the FSM's throwing rule.
 *
 * Per tick the driver (agent::TickDriver) calls: decide() (the NPC's command), beginTick(world),
 * core::step, endTick(world, commands, events).
 */
class LearningNpc final : public control::Controller {
public:
    /** Which rule produced the last decided move (for the debug pane and diagnostics). */
    enum class MoveSource : std::uint8_t {
        Fsm,        ///< fsm mode, or the fsm share of hybrid / mdp-fsm steering
        Policy,     ///< the paper level's action, or the ego level's dodge
        Fallback,   ///< a level had no confident action here: the FSM moved
        ReturnFire, ///< under threat, stood to keep a ripening throwing chance
        Aim,        ///< turned to face the opponent in line (the shared throwing rule)
        KeepLine,   ///< kept a throwing chance while calm
        Engage,     ///< nobody threw for engageTicks: the FSM closes in
        Go,         ///< option: walking to the neighbouring zone
        Hold,       ///< option: moving about inside the zone
        Goal,       ///< the one-tick zone level's goal zone, walked to
        Mistake, ///< the difficulty's late reaction (last tick's move again) replaced the decided
                 ///< one
        Patrol,  ///< option: a hold before the player's calm style is known (or it is off)
    };

    LearningNpc(const AgentConfig& config, const core::Arena& arena, std::uint64_t seed);

    core::Command decide(const core::World& world, int self) override;
    std::string_view name() const override { return "learning-npc"; }
    void reset() override;

    void beginTick(const core::World& world);
    void endTick(const core::World& world,
                 const std::array<core::Command, 2>& commands,
                 const core::TickEvents& events);

    /** The world was edited between ticks: each level encodes the next state afresh (the
     *  driver calls this, agent::TickDriver). */
    void forgetEncoding() {
        zone_->forgetEncoding();
        if (ego_) {
            ego_->forgetEncoding();
        }
    }

    /** Solve every level from what was observed so far. */
    /** Solve both levels now. `rewardIterations`: the learned reward's fit budget (-1 = to
     *  convergence from scratch, or an update after an earlier fit; see MdpLevel::solve). */
    void computePolicy(std::int64_t tick, int rewardIterations = -1);
    bool hasPolicy() const;
    /** Forget everything learned (counts and policy). */
    void clearLearning();
    /** Take over everything `from` learned (every level's counts, option statistics and solved
     *  policy, the calm style, the option persistence, ticks observed); same configuration. */
    void copyLearning(const LearningNpc& from);

    Mode mode() const { return mode_; }
    /** The mode that actually drives now (fsm while there is no policy). */
    Mode effectiveMode() const { return hasPolicy() ? mode_ : Mode::Fsm; }
    void setMode(Mode m) { mode_ = m; }

    const AgentConfig& config() const { return *config_; }
    AgentConfig& mutableConfig() { return *config_; }
    MdpLevel& zoneLevel() { return *zone_; }
    const MdpLevel& zoneLevel() const { return *zone_; }
    /** The egocentric level, or nullptr for the paper's state. */
    MdpLevel* egoLevel() { return ego_.get(); }
    const MdpLevel* egoLevel() const { return ego_.get(); }
    const PaperEncoder& zoneEncoder() const;
    const control::FsmController& fsm() const { return fsm_; }

    /** Observations recorded, all levels. */
    std::uint64_t observations() const;
    /** Ticks observed since the start (or the last clear). */
    std::int64_t ticksObserved() const { return ticksObserved_; }
    /** For a loader restoring a saved NPC (persist::restore). */
    void setTicksObserved(std::int64_t ticks) { ticksObserved_ = ticks; }
    /** Moves decided by the learned policy / by the FSM fallback since the last reset. */
    std::int64_t policyMoves() const { return policyMoves_; }
    std::int64_t fallbackMoves() const { return fallbackMoves_; }
    /** The current goal zone of the zone level (-1 = none). */
    int goalZone() const { return goalZone_; }
    /** The player's calm movement style, as counted so far (the hold option executes it). */
    const CalmStyle& calmStyle() const { return style_; }
    CalmStyle& calmStyle() { return style_; }
    /** Calm moves the style needs before the hold follows it (else the hold patrols). */
    static constexpr double kStyleMinimum = 100;
    /** The engagement walk counts an opponent as on the move until it has stood this long. */
    static constexpr int kStillTicks = 10;
    /** The dynamic difficulty eases off for a lead of up to this many points (decide()). */
    static constexpr int kMaxEaseLead = 2;
    /** The rule behind the last decide()'s move. */
    MoveSource lastSource() const { return source_; }

private:
    core::Dir learnedMove(const core::World& world, int self);
    core::Dir zoneGoalMove(const core::World& world, int self);
    int pickGoal(const core::World& world, int self);
    /** The option zone level's executor (config.zoneOptions()). */
    core::Dir optionMove(const core::World& world, int self);
    std::optional<core::Dir> keepLineMove(const core::World& world, int self) const;
    /** Under threat: keep a throwing chance (stand, facing the opponent) while standing stays
     *  safe until the throw is due and one tick after (AgentConfig::returnFire). */
    bool holdFire(const core::World& world, int self) const;
    core::Dir holdMove(const core::World& world, int self, int zone);
    /** The engagement rule's walk: to a cell in line with the opponent, in throwing range;
     *  against an opponent on the move, alternate 30-tick phases of standing (at the middle of
     *  the arena when out of range). */
    core::Dir engageMove(const core::World& world, int self);
    /** `move`, unless it ends within point-blank range of an opponent who can throw (a ball
     *  from there hits before any dodge): then a move that stays out of it, or standing. */
    core::Dir keepOffPointBlank(const core::World& world, int self, core::Dir move) const;
    static constexpr int kFsmOption = -2; ///< option_: the FSM moves (fallback) until it ends

    std::unique_ptr<AgentConfig> config_; // stable address: levels keep a pointer to it
    std::unique_ptr<MdpLevel> zone_;
    std::unique_ptr<MdpLevel> ego_;
    control::FsmController fsm_;
    core::Rng rng_;
    Mode mode_ = Mode::Mdp;
    int goalZone_ = -1;
    int goalTimer_ = 0;
    int option_ = -1; ///< the option being executed (-1 none, kFsmOption, 0..3 go, kHold)
    int optionZone_ = -1;
    int lastGo_ = -1; ///< the go option that just ended by entering this zone (-1: none)
    int optionTicks_ = 0;
    core::Dir lastMove_ = core::Dir::None;
    MoveSource source_ = MoveSource::Fsm;
    std::optional<core::Vec2> engageTarget_; ///< engageMove's line-up cell
    CalmStyle style_;
    int playerSituation_ = -1; ///< the player's calm situation at beginTick (-1: not calm)
    core::Vec2 playerPos_{};   ///< the player's cell at beginTick
    int playerPrevious_ = CalmStyle::kStand;    ///< the player's last tick's move
    std::optional<core::Vec2> selfPos_;         ///< self's cell at the last decide()
    int selfPrevious_ = CalmStyle::kStand;      ///< self's last tick's move
    core::Dir selfMoved_ = core::Dir::None;     ///< self's last actual move (standing skipped)
    int calmTicks_ = 0;                         ///< ticks since either side last threw
    std::optional<core::Vec2> opponentPos_;     ///< the opponent's cell at the last decide()
    int opponentStill_ = 0;                     ///< ticks the opponent has not moved
    core::Dir opponentMoved_ = core::Dir::None; ///< the opponent's last tick's move
    int reaction_ = 0; ///< this tick's throw reaction delay (the difficulty's, plus the lead)
    std::array<int, 2> lastCooldown_{}; ///< cooldowns seen last tick (a rise is a throw)
    std::int64_t ticksObserved_ = 0;
    std::int64_t policyMoves_ = 0;
    std::int64_t fallbackMoves_ = 0;
    double decayPerTick_ = 1.0;
};

/** The rule's name for the debug pane: "hold (calm style)", "engage (walk to a line)", ... */
const char* moveSourceName(LearningNpc::MoveSource s);

} // namespace dodge::agent
