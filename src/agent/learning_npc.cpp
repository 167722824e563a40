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
    lastGo_ = -1;
    calmTicks_ = 0;
    lastCooldown_ = {};
    engageTarget_.reset();
    playerSituation_ = -1;
    playerPrevious_ = CalmStyle::kStand;
    selfPos_.reset();
    opponentPos_.reset();
    opponentStill_ = 0;
    opponentMoved_ = Dir::None;
    selfPrevious_ = CalmStyle::kStand;
    selfMoved_ = Dir::None;
    zone_->breakSegments();
    if (ego_) {
        ego_->breakSegments();
    }
}

bool LearningNpc::hasPolicy() const {
    return zone_->solved().has_value() && (!ego_ || ego_->solved().has_value());
}

void LearningNpc::computePolicy(std::int64_t tick, int rewardIterations) {
    zone_->solve(tick, rewardIterations);
    if (ego_) {
        ego_->solve(tick);
    }
}

void LearningNpc::clearLearning() {
    zone_->clear();
    if (ego_) {
        ego_->clear();
    }
    style_.clear();
    ticksObserved_ = 0;
}

void LearningNpc::copyLearning(const LearningNpc& from) {
    const auto copyLevel = [](const MdpLevel& a, MdpLevel& b) {
        b.experience() = a.experience();
        b.setHumanActions(a.humanActions());
        b.optionStats() = a.optionStats();
        [[maybe_unused]] const bool ok = b.setPersistenceCounts(a.persistenceCounts());
        if (a.solved()) {
            b.setSolved(*a.solved());
        }
    };
    copyLevel(*from.zone_, *zone_);
    if (from.ego_ && ego_) {
        copyLevel(*from.ego_, *ego_);
    }
    style_ = from.style_;
    ticksObserved_ = from.ticksObserved_;
}

std::uint64_t LearningNpc::observations() const {
    return zone_->experience().recordCount() + (ego_ ? ego_->experience().recordCount() : 0);
}

void LearningNpc::beginTick(const core::World& world) {
    zone_->beginTick(world);
    if (ego_) {
        ego_->beginTick(world);
    }
    // The player's calm moves feed the style (role-swapped: its situation relative to the NPC).
    // Calm = what the NPC's own takeover rule would call calm for it.
    playerPos_ = world.chars[core::kPlayer].pos;
    const bool calm = ego_ ? !ego_->encoder().threatened(ego_->stateBefore(core::kPlayer))
                           : !core::nearestThreat(world, core::kPlayer, 8, 0).found;
    playerSituation_ = calm ? CalmStyle::situationOf(world, core::kPlayer) : -1;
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
        style_.decay(decayPerTick_);
    }
    const int playerMove =
        CalmStyle::moveIndex(CalmStyle::moved(playerPos_, world.chars[core::kPlayer].pos));
    if (playerSituation_ >= 0 && src != Source::Own) {
        style_.add(playerSituation_, playerPrevious_, playerMove);
    }
    playerPrevious_ = playerMove;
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
    const auto& zones = zoneEncoder().zones();
    const core::Vec2 pos = world.chars[static_cast<std::size_t>(self)].pos;
    const auto inZone = [&](Dir d) {
        return d != Dir::None && core::canMove(world, self, d) &&
               zones.zoneOf(core::stepFrom(pos, d)) == zone &&
               !core::inBallPath(world, self, core::stepFrom(pos, d), 2);
    };
    // The player's calm style, where enough of it has been seen: its move for this situation and
    // last move, among those that stay in the zone clear of balls and do not turn straight back
    // (standing always may): moving about, never jittering between two cells.
    if (config_->calmStyle && style_.total() >= kStyleMinimum) {
        std::array<double, CalmStyle::kMoves> p =
            style_.distribution(CalmStyle::situationOf(world, self), selfPrevious_);
        double z = 0;
        for (int m = 0; m < CalmStyle::kMoves; ++m) {
            if (m != CalmStyle::kStand) {
                const Dir d = core::dirFromIndex(m);
                if (!inZone(d) || (selfMoved_ != Dir::None && d == core::opposite(selfMoved_))) {
                    p[static_cast<std::size_t>(m)] = 0;
                }
            }
            z += p[static_cast<std::size_t>(m)];
        }
        double u = rng_.uniform() * z;
        for (int m = 0; m < CalmStyle::kMoves; ++m) {
            u -= p[static_cast<std::size_t>(m)];
            if (u < 0 || m == CalmStyle::kStand) {
                return m == CalmStyle::kStand ? Dir::None : core::dirFromIndex(m);
            }
        }
    }
    if (source_ == MoveSource::Hold) {
        source_ = MoveSource::Patrol;
    }
    // Else a patrol inside the zone: keep going the way it last went while that stays in the zone
    // and clear of balls; at the zone's edge (or an obstacle) turn, a perpendicular first in random
    // order, back only when boxed in; stand when nothing is safe. It covers the zone's cells and
    // turns back only at its edges (the FSM's wander inside a 5 x 3 zone reversed 20-35% of its
    // moves, a third to half of all the NPC's reversals against the sniper and the kiter).
    if (inZone(lastMove_)) {
        return lastMove_;
    }
    const Dir ahead =
        lastMove_ != Dir::None ? lastMove_ : core::kDirs[static_cast<std::size_t>(rng_.below(4))];
    std::array<Dir, 2> sides{core::turnLeft(ahead), core::turnRight(ahead)};
    if (rng_.chance(0.5)) {
        std::swap(sides[0], sides[1]);
    }
    for (const Dir d : {sides[0], sides[1], ahead, core::opposite(ahead)}) {
        if (inZone(d)) {
            return d;
        }
    }
    return Dir::None;
}

Dir LearningNpc::keepOffPointBlank(const core::World& world, int self, Dir move) const {
    // Throws from within one tick's flight were the close-range styles' hits (a brawler: every
    // ball thrown from 1 cell hit, 1 in 5 from 2, almost none from 3), and calm walks led in.
    const auto& me = world.chars[static_cast<std::size_t>(self)];
    const auto& them = world.chars[static_cast<std::size_t>(core::other(self))];
    const int reach = std::max(1, world.config.ballSpeed);
    if (them.cooldown > 1) { // it cannot throw before self could step away again
        return move;
    }
    const auto lands = [&](Dir d) {
        return d != Dir::None && core::canMove(world, self, d) ? core::stepFrom(me.pos, d) : me.pos;
    };
    // The opponent steps as self does: one cell more than the ball's reach.
    const auto clear = [&](Dir d) { return core::manhattan(lands(d), them.pos) > reach + 1; };
    if (clear(move)) {
        return move;
    }
    if (clear(Dir::None)) {
        return Dir::None;
    }
    for (const Dir d : core::kDirs) {
        if (clear(d) && control::safeMove(world, self, d, 2)) {
            return d;
        }
    }
    return move;
}

Dir LearningNpc::engageMove(const core::World& world, int self) {
    // Line up: walk to the nearest free cell that shares a row or column with the opponent, with
    // a clear path, between the FSM's near distance and its throwing range (the FSM's approach
    // walks at the opponent and wanders in between, reversing ~40% of its moves against a
    // retreating style). The target is kept while it stays such a cell, so a moving opponent
    // does not make the walk turn back and forth.
    const auto& me = world.chars[static_cast<std::size_t>(self)];
    const core::Vec2 them = world.chars[static_cast<std::size_t>(core::other(self))].pos;
    const int lo = config_->fsm.nearDistance;
    const int hi = config_->fsm.throwRange;
    const int apart = core::manhattan(me.pos, them);
    // A step towards `to` that is safe for 2 ticks, or standing.
    const auto safeStep = [&](core::Vec2 to) {
        const Dir d = control::stepToward(world, self, to, rng_);
        return d != Dir::None && control::safeMove(world, self, d, 2) ? d : Dir::None;
    };
    const bool standPhase = ((calmTicks_ - config_->engageTicks) / 30) % 2 == 1;
    if (standPhase && opponentStill_ < kStillTicks && apart >= lo) {
        // An opponent on the move does not stay on a line walked to (a circling style steps off
        // it every tick), but it crosses the lines of one who stands: stand, and let it come
        // into line (it throws, or the chance ripens).
        engageTarget_.reset();
        // Out of throwing range of it, though, its lines pass by too far away (a runner along
        // the far walls): wait at the middle of the arena, if its row and column reach every
        // wall within throwing range.
        const int w = world.arena.width();
        const int h = world.arena.height();
        const core::Vec2 mid{w / 2, h / 2};
        const bool reaches =
            std::max(mid.x, w - 1 - mid.x) <= hi && std::max(mid.y, h - 1 - mid.y) <= hi;
        if (reaches && apart > hi && core::manhattan(me.pos, mid) > 1) {
            return safeStep(mid);
        }
        return Dir::None;
    }
    const auto good = [&](core::Vec2 c) {
        if (!world.arena.free(c)) {
            return false;
        }
        const int d = core::manhattan(c, them);
        return (c.x == them.x || c.y == them.y) && d >= lo && d <= hi &&
               core::clearLine(world.arena, c, them);
    };
    if (!(engageTarget_ && good(*engageTarget_) && *engageTarget_ != me.pos)) {
        engageTarget_.reset();
        int best = 0;
        for (const Dir d : core::kDirs) {
            for (int k = lo; k <= hi; ++k) {
                const core::Vec2 step = core::delta(d);
                const core::Vec2 c{them.x + step.x * k, them.y + step.y * k};
                if (!good(c)) {
                    continue;
                }
                const int cost = core::manhattan(me.pos, c);
                if (!engageTarget_ || cost < best) {
                    engageTarget_ = c;
                    best = cost;
                }
            }
        }
    }
    if (!engageTarget_ || *engageTarget_ == me.pos) {
        return fsm_.chooseMove(world, self);
    }
    return safeStep(*engageTarget_);
}

std::optional<Dir> LearningNpc::keepLineMove(const core::World& world, int self) const {
    // A throwing chance (the opponent in line and in range, a ball ready) lasts only while the
    // line does, and a throw needs it for the reaction delay: keep the line meanwhile instead of
    // letting the option walk off it. Close range never gets here: the opponent poised to throw
    // is the ego level's takeover.
    const auto& me = world.chars[static_cast<std::size_t>(self)];
    if (me.cooldown > 0) {
        return std::nullopt;
    }
    const int range = config_->fsm.throwRange;
    const Dir aim = control::aimFrom(world, self, me.pos, range);
    if (aim == Dir::None) {
        return std::nullopt;
    }
    // The opponent moves as self does: one that stepped across the line (a strafe) is followed
    // side by side when the same step keeps self in line with where the strafe takes it. Most
    // of the FSM's throws at a kiting style came from such runs; standing let the line go
    // (docs/EXPERIMENTS.md, "Keeping a line").
    const Dir strafe = opponentMoved_;
    if (strafe != Dir::None && strafe != aim && strafe != core::opposite(aim)) {
        const int foe = core::other(self);
        const core::Vec2 them = world.chars[static_cast<std::size_t>(foe)].pos;
        if (core::canMove(world, foe, strafe) && control::safeMove(world, self, strafe, 2)) {
            const core::Vec2 c = core::stepFrom(me.pos, strafe);
            const core::Vec2 next = core::stepFrom(them, strafe);
            if (core::manhattan(c, next) <= range && core::inLine(world.arena, c, next)) {
                return strafe;
            }
        }
    }
    // Otherwise stand facing it, or step along the line to face it.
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
    const int toDue = std::max(0, reaction_ - fsm_.chanceTicks());
    const int speed = std::max(1, world.config.ballSpeed);
    const int window = (toDue + 2) * speed;
    const core::Threat ball = core::nearestThreat(world, self, window, 0);
    if (ball.found && ball.eta <= toDue + 1) {
        return false;
    }
    // And the ball the opponent could throw now, judged the same way (a looser rule, leaving
    // only a tick to see that ball, cost hits against close-range styles in a 4-seed trial).
    const core::Threat poised = core::poisedOpponent(world, self, window);
    if (config_->engageTicks > 0 && calmTicks_ > config_->engageTicks && poised.found &&
        poised.eta >= 2) {
        // Nobody has thrown for a while, and both wait in line for a chance: dodging a throw
        // not yet made is a stalemate. Its ball would still be seen a tick before it arrives.
        return true;
    }
    return !(poised.found && poised.offset == 0 && poised.eta <= toDue + 1);
}

Dir LearningNpc::optionMove(const core::World& world, int self) {
    // The option executor; its end rules are the ones MdpLevel cuts trajectories by.
    const auto& zones = zoneEncoder().zones();
    const core::Vec2 pos = world.chars[static_cast<std::size_t>(self)].pos;
    const int zone = zones.zoneOf(pos);
    if (option_ != -1 && (zone != optionZone_ || optionTicks_ >= config_->holdTicks)) {
        // A go that ended by entering its zone is the heading the next choice is weighed by.
        lastGo_ = option_ >= 0 && option_ < kHold && zone != optionZone_ ? option_ : -1;
        option_ = -1;
    }
    if (option_ == -1) {
        const int s = zone_->encoder().encode(world, self);
        const int a = zone_->chooseAction(s, config_->fallback, rng_, lastGo_);
        option_ = a < 0 ? kFsmOption : a;
        optionZone_ = zone;
        optionTicks_ = 0;
        goalZone_ = -1;
    }
    ++optionTicks_;
    if (option_ == kFsmOption) {
        ++fallbackMoves_;
        source_ = MoveSource::Fallback;
        return fsm_.chooseMove(world, self);
    }
    ++policyMoves_;
    if (option_ == kHold) {
        goalZone_ = zone;
        source_ = MoveSource::Hold;
        return holdMove(world, self, zone);
    }
    goalZone_ = zones.neighbour(optionZone_, core::dirFromIndex(option_));
    if (goalZone_ < 0) { // cannot happen: infeasible options are never chosen
        source_ = MoveSource::Hold;
        return holdMove(world, self, zone);
    }
    source_ = MoveSource::Go;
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
        source_ = MoveSource::Fallback;
        return fsm_.chooseMove(world, self);
    }
    ++policyMoves_;
    source_ = MoveSource::Goal;
    return control::stepToward(world, self, zones.target(goalZone_), rng_);
}

Dir LearningNpc::learnedMove(const core::World& world, int self) {
    if (!ego_) {
        // The paper's MDP steering: the zone policy's action, every tick.
        const int a =
            zone_->chooseAction(zone_->encoder().encode(world, self), config_->fallback, rng_);
        if (a < 0) {
            ++fallbackMoves_;
            source_ = MoveSource::Fallback;
            return fsm_.chooseMove(world, self);
        }
        ++policyMoves_;
        source_ = MoveSource::Policy;
        return core::dirFromIndex(a);
    }
    const int local = ego_->encoder().encode(world, self);
    if (ego_->encoder().threatened(local)) {
        option_ = -1; // the takeover ends the zone level's option
        lastGo_ = -1;
        if (config_->returnFire && holdFire(world, self)) {
            source_ = MoveSource::ReturnFire;
            return Dir::None;
        }
        const int a = ego_->chooseAction(local, config_->fallback, rng_);
        if (a < 0) {
            ++fallbackMoves_;
            source_ = MoveSource::Fallback;
            return fsm_.chooseMove(world, self);
        }
        ++policyMoves_;
        source_ = MoveSource::Policy;
        return core::dirFromIndex(a);
    }
    if (config_->zoneOptions()) {
        // Turn to throw as the player must (and as the FSM does): the throwing rule is shared,
        // not learned, so the learned NPC keeps attacking instead of drifting past its chances.
        if (const std::optional<Dir> turn = fsm_.aimMove(world, self)) {
            source_ = MoveSource::Aim;
            return *turn;
        }
        if (const std::optional<Dir> keep = keepLineMove(world, self)) {
            source_ = MoveSource::KeepLine;
            return *keep;
        }
        if (config_->engageTicks > 0 && calmTicks_ > config_->engageTicks) {
            // Nobody has thrown for a while: the FSM, which closes in and lines up, moves until
            // someone throws; the option level then chooses afresh.
            option_ = -1;
            lastGo_ = -1;
            goalZone_ = -1;
            ++fallbackMoves_;
            source_ = MoveSource::Engage;
            return keepOffPointBlank(world, self, engageMove(world, self));
        }
        return keepOffPointBlank(world, self, optionMove(world, self));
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
    const core::Vec2 here = world.chars[static_cast<std::size_t>(self)].pos;
    const Dir moved = selfPos_ ? CalmStyle::moved(*selfPos_, here) : Dir::None;
    selfPrevious_ = CalmStyle::moveIndex(moved);
    selfMoved_ = moved != Dir::None ? moved : selfMoved_;
    selfPos_ = here;
    const core::Vec2 there = world.chars[static_cast<std::size_t>(core::other(self))].pos;
    opponentStill_ = opponentPos_ && *opponentPos_ == there ? opponentStill_ + 1 : 0;
    opponentMoved_ = opponentPos_ ? CalmStyle::moved(*opponentPos_, there) : Dir::None;
    opponentPos_ = there;
    const Mode m = effectiveMode();
    // Dynamic difficulty (on while `mistakes` > 0, in the learned modes): the further the NPC
    // leads the match, the more it eases off. Its moves get the difficulty's mistakes (below)
    // and its FSM helper (fallback, engagement, steering) the FSM's own, each share doubled per
    // point of lead up to kMaxEaseLead and halved per point behind (the helper's never above
    // the FSM's), and its throws wait a tick longer per point of lead, up to kMaxEaseLead (a
    // player who stands still for minutes still gets thrown at). A player who leads must earn the
    // win, one who trails gets a way back. With `mistakes` 0 there is no difficulty: no mistakes of
    // its own, the helper is the FSM as it is (the paper's setting).
    const int lead = world.chars[static_cast<std::size_t>(self)].score -
                     world.chars[static_cast<std::size_t>(core::other(self))].score;
    const bool difficulty = m != Mode::Fsm && config_->mistakes > 0;
    const int easeLead = std::clamp(lead, -10, kMaxEaseLead);
    const double ease = std::exp2(static_cast<double>(easeLead));
    reaction_ = config_->reactionTicks() + (difficulty ? std::max(0, easeLead) : 0);
    fsm_.params().mistakeRate = config_->fsm.mistakeRate * (difficulty ? std::min(1.0, ease) : 1.0);
    Dir move = Dir::None;
    source_ = MoveSource::Fsm;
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
    if (difficulty && rng_.chance(std::min(1.0, config_->mistakes * ease))) {
        // A person's mistake, not a twitch: it reacts a tick late and does again what it did
        // last tick (stands if it stood, keeps its step if it moved, so a dodge comes late or a
        // walk overshoots). A random step instead reversed the last move a quarter of the time,
        // and the decided move then reversed it back: jitter, against every style.
        move =
            config_->randomMistakes ? core::kDirs[static_cast<std::size_t>(rng_.below(4))] : moved;
        source_ = MoveSource::Mistake;
    }
    if (move != Dir::None) {
        lastMove_ = move;
    }
    // Fair throwing: only the way it faces, after the reaction delay (issue 12), eased above.
    // A stand-off (nobody threw for twice engageTicks: the engagement walk had its turn): a
    // chance that flickers (the opponent stepping on and off the line every tick or two, each
    // side sidestepping the other's line, as the keyboard model did for 200 ticks, 14 times in
    // 10 seeds) is remembered, as a player sees it coming. From engageTicks on, the keyboard
    // model won 26 of its first 100 matches, below the fair 35 (docs/EXPERIMENTS.md).
    const bool standoff = m != Mode::Fsm && config_->zoneOptions() && config_->engageTicks > 0 &&
                          calmTicks_ > 2 * config_->engageTicks;
    return {move,
            fsm_.throwFor(world, self, move, reaction_, standoff ? config_->chanceMemory : 0)};
}

const char* moveSourceName(LearningNpc::MoveSource s) {
    using S = LearningNpc::MoveSource;
    switch (s) {
    case S::Fsm:
        return "fsm";
    case S::Policy:
        return "policy";
    case S::Fallback:
        return "fsm fallback (state barely seen)";
    case S::ReturnFire:
        return "return fire (stands to throw)";
    case S::Aim:
        return "aim (turns to throw)";
    case S::KeepLine:
        return "keep line (a throw ripens)";
    case S::Engage:
        return "engage (walks to a line)";
    case S::Go:
        return "go (to the next zone)";
    case S::Hold:
        return "hold (calm style)";
    case S::Goal:
        return "goal zone";
    case S::Mistake:
        return "late reaction (difficulty)";
    case S::Patrol:
        return "hold (patrols the zone)";
    }
    return "?";
}

} // namespace dodge::agent
