// The learning NPC: observation, policy computation, and the four modes.
#include "dodge/agent/learning_npc.hpp"

#include "dodge/agent/ego_encoder.hpp"
#include "dodge/control/navigate.hpp"
#include "dodge/core/query.hpp"

#include <cmath>

namespace dodge::agent {

using core::Dir;

LearningNpc::LearningNpc(const AgentConfig& config, const core::Arena& arena, std::uint64_t seed)
    : config_(std::make_unique<AgentConfig>(config)),
      fsm_(core::deriveSeed(seed, 0xf5), config.fsm), rng_(core::deriveSeed(seed, 0x1ea)) {
    zone_ = std::make_unique<MdpLevel>(
        std::make_unique<PaperEncoder>(arena,
                                       config.zones,
                                       config.zoneOptions() ? PaperEncoder::Threat::Incoming
                                                            : PaperEncoder::Threat::Near),
        config.zoneOptions()
            ? RecordRule::Option
            : (config.zoneRecordRule() == RecordRule::Option ? RecordRule::Change
                                                             : config.zoneRecordRule()),
        *config_);
    if (config.state == StateKind::Ego) {
        ego_ = std::make_unique<MdpLevel>(
            std::make_unique<EgoEncoder>(config.egoOpponent), config.egoRecord, *config_);
    }
    if (config.halfLife > 0) {
        decayPerTick_ = std::pow(0.5, 1.0 / config.halfLife);
    }
}

const PaperEncoder& LearningNpc::zoneEncoder() const {
    return static_cast<const PaperEncoder&>(zone_->encoder());
}

void LearningNpc::reset() {
    fsm_.reset();
    fsm_.setGoal(std::nullopt);
    goalZone_ = -1;
    goalTimer_ = 0;
    option_ = -1;
    calmTicks_ = 0;
    lastCooldown_ = {};
    zone_->breakSegments();
    if (ego_) {
        ego_->breakSegments();
    }
}

bool LearningNpc::hasPolicy() const {
    return zone_->solved().has_value() && (!ego_ || ego_->solved().has_value());
}

void LearningNpc::computePolicy(std::int64_t tick) {
    zone_->solve(tick);
    if (ego_) {
        ego_->solve(tick);
    }
}

void LearningNpc::clearLearning() {
    zone_->clear();
    if (ego_) {
        ego_->clear();
    }
    ticksObserved_ = 0;
}

std::uint64_t LearningNpc::observations() const {
    return zone_->experience().recordCount() + (ego_ ? ego_->experience().recordCount() : 0);
}

void LearningNpc::beginTick(const core::World& world) {
    zone_->beginTick(world);
    if (ego_) {
        ego_->beginTick(world);
    }
}

void LearningNpc::endTick(const core::World& world,
                          const std::array<core::Command, 2>& commands,
                          const core::TickEvents& events) {
    const std::array<Dir, 2> moves{commands[0].move, commands[1].move};
    const Source src = config_->source;
    const std::array<bool, 2> sides{src != Source::Own, src != Source::Human};
    if (decayPerTick_ < 1.0) {
        zone_->decay(decayPerTick_);
        if (ego_) {
            ego_->decay(decayPerTick_);
        }
    }
    zone_->endTick(world, moves, sides);
    if (ego_) {
        ego_->endTick(world, moves, sides);
    }
    ++ticksObserved_;
    if (events.matchOver) {
        reset();
    }
}

int LearningNpc::pickGoal(const core::World& world, int self) {
    const int s = zone_->encoder().encode(world, self);
    const int a = zone_->chooseAction(s, config_->fallback, rng_);
    const int here = zoneEncoder().zones().zoneOf(world.chars[static_cast<std::size_t>(self)].pos);
    if (a < 0) {
        return -1; // not confident here: let the FSM choose
    }
    if (a == kHold) {
        return here;
    }
    const int next = zoneEncoder().zones().neighbour(here, core::dirFromIndex(a));
    return next < 0 ? here : next;
}

Dir LearningNpc::holdMove(const core::World& world, int self, int zone) {
    // Keep moving sensibly inside the zone: the FSM's move (keeps its distance, wanders with
    // persistence) when it stays in the zone, else a move that does, else stand.
    const auto& zones = zoneEncoder().zones();
    const core::Vec2 pos = world.chars[static_cast<std::size_t>(self)].pos;
    const Dir m = fsm_.chooseMove(world, self);
    const auto inZone = [&](Dir d) {
        return core::canMove(world, self, d) && zones.zoneOf(core::stepFrom(pos, d)) == zone &&
               !core::inBallPath(world, self, core::stepFrom(pos, d), 2);
    };
    if (m == Dir::None || inZone(m)) {
        return m;
    }
    std::array<Dir, 4> order = core::kDirs;
    const int start = rng_.below(4);
    for (int i = 0; i < 4; ++i) {
        const Dir d = order[static_cast<std::size_t>((start + i) % 4)];
        if (d != core::opposite(lastMove_) && inZone(d)) {
            return d;
        }
    }
    return Dir::None;
}

std::optional<Dir> LearningNpc::keepLineMove(const core::World& world, int self) const {
    // A throwing chance (the opponent in line and in range, a ball ready) lasts only while the
    // line does, and a throw needs it for the reaction delay: keep the line meanwhile (stand,
    // or step along it) instead of letting the option walk off it. Close range never gets
    // here: the opponent poised to throw is the ego level's takeover.
    const auto& me = world.chars[static_cast<std::size_t>(self)];
    if (me.cooldown > 0) {
        return std::nullopt;
    }
    const Dir aim = control::aimFrom(world, self, me.pos, config_->fsm.throwRange);
    if (aim == Dir::None) {
        return std::nullopt;
    }
    return me.facing == aim || !core::canMove(world, self, aim) ? Dir::None : aim;
}

bool LearningNpc::holdFire(const core::World& world, int self) const {
    // Under threat, a throwing chance is kept (standing, facing the opponent) only while standing
    // is safe until the throw is due and one tick after, for the dodge: every ball that would hit
    // a standing self arrives later than that. Re-judged every tick.
    const auto& me = world.chars[static_cast<std::size_t>(self)];
    if (me.cooldown > 0 || me.hit) {
        return false;
    }
    const Dir aim = control::aimFrom(world, self, me.pos, config_->fsm.throwRange);
    if (aim == Dir::None || me.facing != aim) {
        return false;
    }
    const int toDue = std::max(0, config_->reactionTicks() - fsm_.chanceTicks());
    const int speed = std::max(1, world.config.ballSpeed);
    const int window = (toDue + 2) * speed;
    const core::Threat ball = core::nearestThreat(world, self, window, 0);
    if (ball.found && ball.eta <= toDue + 1) {
        return false;
    }
    // And the ball the opponent could throw now, judged the same way (a looser rule, leaving
    // only a tick to see that ball, cost hits against close-range styles in a 4-seed trial).
    const core::Threat poised = core::poisedOpponent(world, self, window);
    return !(poised.found && poised.offset == 0 && poised.eta <= toDue + 1);
}

Dir LearningNpc::optionMove(const core::World& world, int self) {
    // The option executor; its end rules are the ones MdpLevel cuts trajectories by.
    const auto& zones = zoneEncoder().zones();
    const core::Vec2 pos = world.chars[static_cast<std::size_t>(self)].pos;
    const int zone = zones.zoneOf(pos);
    if (option_ != -1 && (zone != optionZone_ || optionTicks_ >= config_->holdTicks)) {
        option_ = -1;
    }
    if (option_ == -1) {
        const int s = zone_->encoder().encode(world, self);
        const int a = zone_->chooseAction(s, config_->fallback, rng_);
        option_ = a < 0 ? kFsmOption : a;
        optionZone_ = zone;
        optionTicks_ = 0;
        goalZone_ = -1;
    }
    ++optionTicks_;
    if (option_ == kFsmOption) {
        ++fallbackMoves_;
        return fsm_.chooseMove(world, self);
    }
    ++policyMoves_;
    if (option_ == kHold) {
        goalZone_ = zone;
        return holdMove(world, self, zone);
    }
    goalZone_ = zones.neighbour(optionZone_, core::dirFromIndex(option_));
    if (goalZone_ < 0) { // cannot happen: infeasible options are never chosen
        return holdMove(world, self, zone);
    }
    return control::stepToward(world, self, zones.target(goalZone_), rng_);
}

Dir LearningNpc::zoneGoalMove(const core::World& world, int self) {
    const auto& zones = zoneEncoder().zones();
    const core::Vec2 pos = world.chars[static_cast<std::size_t>(self)].pos;
    if (goalZone_ < 0 || --goalTimer_ <= 0 || zones.zoneOf(pos) == goalZone_) {
        goalZone_ = pickGoal(world, self);
        goalTimer_ = config_->replan;
    }
    if (goalZone_ < 0 || (goalZone_ == zones.zoneOf(pos) && pos == zones.target(goalZone_))) {
        // No confident goal, or the policy keeps us in this zone and we stand at its centre:
        // the FSM moves about meanwhile (keeps its distance, wanders) instead of freezing.
        ++fallbackMoves_;
        return fsm_.chooseMove(world, self);
    }
    ++policyMoves_;
    return control::stepToward(world, self, zones.target(goalZone_), rng_);
}

Dir LearningNpc::learnedMove(const core::World& world, int self) {
    if (!ego_) {
        // The paper's MDP steering: the zone policy's action, every tick.
        const int a =
            zone_->chooseAction(zone_->encoder().encode(world, self), config_->fallback, rng_);
        if (a < 0) {
            ++fallbackMoves_;
            return fsm_.chooseMove(world, self);
        }
        ++policyMoves_;
        return core::dirFromIndex(a);
    }
    const int local = ego_->encoder().encode(world, self);
    if (ego_->encoder().threatened(local)) {
        option_ = -1; // the takeover ends the zone level's option
        if (config_->returnFire && holdFire(world, self)) {
            return Dir::None;
        }
        const int a = ego_->chooseAction(local, config_->fallback, rng_);
        if (a < 0) {
            ++fallbackMoves_;
            return fsm_.chooseMove(world, self);
        }
        ++policyMoves_;
        return core::dirFromIndex(a);
    }
    if (config_->zoneOptions()) {
        // Turn to throw as the player must (and as the FSM does): the throwing rule is shared,
        // not learned, so the learned NPC keeps attacking instead of drifting past its chances.
        if (const std::optional<Dir> turn = fsm_.aimMove(world, self)) {
            return *turn;
        }
        if (const std::optional<Dir> keep = keepLineMove(world, self)) {
            return *keep;
        }
        if (config_->engageTicks > 0 && calmTicks_ > config_->engageTicks) {
            // Nobody has thrown for a while: the FSM, which closes in and lines up, moves until
            // someone throws; the option level then chooses afresh.
            option_ = -1;
            goalZone_ = -1;
            ++fallbackMoves_;
            return fsm_.chooseMove(world, self);
        }
        return optionMove(world, self);
    }
    return zoneGoalMove(world, self);
}

core::Command LearningNpc::decide(const core::World& world, int self) {
    bool threw = false;
    for (std::size_t i = 0; i < 2; ++i) {
        threw = threw || world.chars[i].cooldown > lastCooldown_[i];
        lastCooldown_[i] = world.chars[i].cooldown;
    }
    calmTicks_ = threw ? 0 : calmTicks_ + 1;
    const Mode m = effectiveMode();
    Dir move = Dir::None;
    switch (m) {
    case Mode::Fsm:
        fsm_.setGoal(std::nullopt);
        move = fsm_.chooseMove(world, self);
        break;
    case Mode::Mdp:
        fsm_.setGoal(std::nullopt);
        move = learnedMove(world, self);
        break;
    case Mode::MdpFsm: {
        const core::Vec2 pos = world.chars[static_cast<std::size_t>(self)].pos;
        const auto& zones = zoneEncoder().zones();
        if (goalZone_ < 0 || --goalTimer_ <= 0 || zones.zoneOf(pos) == goalZone_) {
            goalZone_ = pickGoal(world, self);
            goalTimer_ = config_->replan;
        }
        fsm_.setGoal(goalZone_ >= 0 ? std::optional(zones.target(goalZone_)) : std::nullopt);
        move = fsm_.chooseMove(world, self);
        break;
    }
    case Mode::Hybrid:
        fsm_.setGoal(std::nullopt);
        move = rng_.chance(config_->mdpShare) ? learnedMove(world, self)
                                              : fsm_.chooseMove(world, self);
        break;
    }
    if (m != Mode::Fsm && config_->mistakes > 0 && rng_.chance(config_->mistakes)) {
        move = core::kDirs[static_cast<std::size_t>(rng_.below(4))];
    }
    if (move != Dir::None) {
        lastMove_ = move;
    }
    // Fair throwing: only the way it faces, after the difficulty's reaction delay (issue 12).
    return {move, fsm_.throwFor(world, self, move, config_->reactionTicks())};
}

} // namespace dodge::agent
