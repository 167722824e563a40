/** The learning NPC: an FSM while training, then the learned policy in the paper's modes. */
#pragma once

#include "dodge/agent/agent_config.hpp"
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
    void computePolicy(std::int64_t tick);
    bool hasPolicy() const;
    /** Forget everything learned (counts and policy). */
    void clearLearning();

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
    int optionTicks_ = 0;
    core::Dir lastMove_ = core::Dir::None;
    int calmTicks_ = 0;                 ///< ticks since either side last threw
    std::array<int, 2> lastCooldown_{}; ///< cooldowns seen last tick (a rise is a throw)
    std::int64_t ticksObserved_ = 0;
    std::int64_t policyMoves_ = 0;
    std::int64_t fallbackMoves_ = 0;
    double decayPerTick_ = 1.0;
};

} // namespace dodge::agent
