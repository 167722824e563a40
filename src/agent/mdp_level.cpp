// One learned MDP level: recording rules, solving, confident actions.
#include "dodge/agent/mdp_level.hpp"

#include "dodge/agent/ego_encoder.hpp"
#include "dodge/agent/paper_encoder.hpp"
#include "dodge/learning/laplace_model.hpp"
#include "dodge/learning/policy_solver.hpp"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>

namespace dodge::agent {

RewardWeights MdpLevel::levelRewards() const {
    RewardWeights w = config_->rewards;
    w.throwRange = config_->fsm.throwRange;
    if (rule_ != RecordRule::Option) {
        w.line = 0.0; // the throwing-chance bonus is the option zone level's (RewardWeights::line)
    }
    return w;
}

MdpLevel::MdpLevel(std::unique_ptr<StateEncoder> encoder,
                   RecordRule rule,
                   const AgentConfig& config)
    : encoder_(std::move(encoder)), rule_(rule), shape_(makeShape(*encoder_, rule)),
      config_(&config), experience_(static_cast<std::size_t>(encoder_->numStates()),
                                    static_cast<std::size_t>(numActions())),
      humanActions_(encoder_->numStates(), numActions()),
      divergence_(static_cast<std::size_t>(encoder_->numStates()),
                  static_cast<std::size_t>(numActions())) {
    if (rule_ == RecordRule::Option) {
        options_ = learning::OptionStats(static_cast<std::size_t>(numStates()),
                                         static_cast<std::size_t>(numActions()),
                                         static_cast<std::size_t>(config.holdTicks));
        if (config.rewardLearned()) {
            options_.setFeatureCount(kRewardFeatures);
        }
    }
}

LevelShape MdpLevel::makeShape(const StateEncoder& encoder, RecordRule rule) {
    LevelShape sh;
    sh.states = encoder.numStates();
    sh.actions = rule == RecordRule::Option ? kOptionActions : kActions;
    const auto S = static_cast<std::size_t>(sh.states);
    const auto A = static_cast<std::size_t>(sh.actions);
    sh.feasible.assign(S * A, 1);
    sh.role.assign(S, LevelShape::Decide);
    sh.situation.assign(S, 0);
    if (const auto* ego = dynamic_cast<const EgoEncoder*>(&encoder)) {
        // Ball features only (walls and opponent dropped): side preferences relative to the
        // ball's flight survive the back-off, blocked moves are masked anyway.
        sh.situations = EgoEncoder::kBallValues;
        if (A == kActions) {
            sh.turned.resize(S * 3);
            for (std::size_t s = 0; s < S; ++s) {
                for (int g = 1; g <= 3; ++g) {
                    sh.turned[s * 3 + static_cast<std::size_t>(g - 1)] =
                        ego->turned(static_cast<int>(s), g);
                }
            }
        }
        for (std::size_t s = 0; s < S; ++s) {
            const EgoEncoder::Features f = ego->decode(static_cast<int>(s));
            sh.situation[s] = f.ball;
            sh.role[s] = f.ball != 0 ? LevelShape::Decide : LevelShape::Follow;
            for (std::size_t a = 0; a < A; ++a) {
                sh.feasible[s * A + a] = ((f.walls >> a) & 1) == 0 ? 1 : 0;
            }
        }
    } else if (const auto* zone = dynamic_cast<const PaperEncoder*>(&encoder)) {
        // The opponent's zone relative to self's (dx, dy): "towards / away from the opponent"
        // is what a player's zone-level style is about.
        const ZoneGrid& zg = zone->zones();
        const int G = zg.G();
        sh.situations = (2 * G - 1) * (2 * G - 1);
        for (std::size_t s = 0; s < S; ++s) {
            const PaperEncoder::Features f = zone->decode(static_cast<int>(s));
            const int dx = zg.zx(f.opponentZone) - zg.zx(f.selfZone) + G - 1;
            const int dy = zg.zy(f.opponentZone) - zg.zy(f.selfZone) + G - 1;
            sh.situation[s] = dy * (2 * G - 1) + dx;
            if (rule != RecordRule::Option) {
                continue;
            }
            for (std::size_t a = 0; a < kActions; ++a) {
                sh.feasible[s * A + a] =
                    zg.neighbour(f.selfZone, core::dirFromIndex(static_cast<int>(a))) >= 0 ? 1 : 0;
            }
            if (f.threat) {
                sh.role[s] = LevelShape::Forced;
                for (std::size_t a = 0; a < A; ++a) {
                    sh.feasible[s * A + a] = a == kHold ? 1 : 0;
                }
            }
        }
    }
    return sh;
}

void MdpLevel::record(int s, int a, int s1, double reward) {
    divergence_.beforeRecord(experience_, static_cast<std::size_t>(s), static_cast<std::size_t>(a));
    experience_.record(static_cast<std::size_t>(s),
                       static_cast<std::size_t>(a),
                       static_cast<std::size_t>(s1),
                       reward);
    journal(JournalEntry::Kind::Transition, s, a, s1, reward);
}

double MdpLevel::alpha() const {
    return learning::alphaOr(config_->alpha, static_cast<std::size_t>(numStates()));
}

bool MdpLevel::EncodedAfter::matches(const core::World& w) const {
    return valid && tick == w.tick && matchTick == w.matchTick && match == w.match &&
           pos[0] == w.chars[0].pos && pos[1] == w.chars[1].pos && balls == w.balls.size();
}

void MdpLevel::beginTick(const core::World& world) {
    const bool reuse = after_.matches(world);
    for (int side = 0; side < 2; ++side) {
        const auto i = static_cast<std::size_t>(side);
        before_[i] =
            reuse && after_.state[i] >= 0 ? after_.state[i] : encoder_->encode(world, side);
    }
    after_.valid = false;
}

void MdpLevel::endTick(const core::World& world,
                       const std::array<core::Dir, 2>& moves,
                       const std::array<bool, 2>& observeSide) {
    after_ = EncodedAfter{true,
                          world.tick,
                          world.matchTick,
                          world.match,
                          {world.chars[0].pos, world.chars[1].pos},
                          world.balls.size(),
                          {-1, -1}};
    const RewardWeights weights = levelRewards();
    for (int side = 0; side < 2; ++side) {
        const auto i = static_cast<std::size_t>(side);
        if (!observeSide[i] || before_[i] < 0) {
            continue;
        }
        const int s0 = before_[i];
        const core::Dir move = moves[i];
        if (rule_ == RecordRule::Option) {
            double r = 0;
            after_.state[i] = encoder_->encodeWithReward(world, side, weights, r);
            recordOptionTick(side, s0, after_.state[i], r, move, world);
            continue;
        }
        if (side == core::kPlayer && move != core::Dir::None) {
            humanActions_.add(s0, core::index(move), 1.0);
            journal(JournalEntry::Kind::HumanAction, s0, core::index(move), 0, 1.0);
        }
        if (rule_ == RecordRule::Tick) {
            // Only a move is recorded: without one, neither the next state nor the reward is
            // needed (both are pure functions of the world).
            if (move != core::Dir::None) {
                double r = 0;
                after_.state[i] = encoder_->encodeWithReward(world, side, weights, r);
                record(s0, core::index(move), after_.state[i], r);
            }
            continue;
        }
        double r = 0;
        const int s1 = encoder_->encodeWithReward(world, side, weights, r);
        after_.state[i] = s1;
        const bool hit = world.chars[i].hit;
        Segment& seg = segments_[i];
        if (seg.start < 0) {
            seg = Segment{s0, -1, 0, 0, 0};
        }
        if (move != core::Dir::None) {
            seg.action = core::index(move);
        }
        ++seg.ticks;
        (hit ? seg.hitReward : seg.rewardSum) += r;
        if (s1 != seg.start) {
            if (seg.action >= 0) {
                record(seg.start, seg.action, s1, seg.rewardSum / seg.ticks + seg.hitReward);
            }
            seg = Segment{s1, -1, 0, 0, 0};
        }
    }
}

void MdpLevel::recordOptionTick(
    int side, int s0, int s1, double r, core::Dir move, const core::World& world) {
    // The executor's own end rules (LearningNpc runs the same ones): a go-d ends at the first
    // zone change, a hold after holdTicks in the zone or when a ball comes (the takeover), a
    // takeover when the ball has passed or after holdTicks. Whoever moved, a stretch that ends
    // so is an execution of that option ("intra-option" data: the FSM's and the player's alike).
    const auto& zoneEnc = static_cast<const PaperEncoder&>(*encoder_);
    OptionSegment& seg = optionSegments_[static_cast<std::size_t>(side)];
    if (seg.start < 0) {
        const PaperEncoder::Features f = zoneEnc.decode(s0);
        seg.start = s0;
        seg.zone = f.selfZone;
        seg.takeover = f.threat;
        seg.lastMove = -1;
        seg.ticks = 0;
    }
    seg.rewards[static_cast<std::size_t>(seg.ticks)] = r;
    ++seg.ticks;
    if (move != core::Dir::None) {
        seg.lastMove = core::index(move);
    }
    const PaperEncoder::Features f1 = zoneEnc.decode(s1);
    if (options_.featureCount() > 0) {
        // The option level's threat bit is the takeover condition (Threat::Incoming).
        assert(zoneEnc.threatRule() == PaperEncoder::Threat::Incoming);
        const auto t = static_cast<std::size_t>(seg.ticks - 1);
        rewardFeatures(world,
                       side,
                       move == core::Dir::None,
                       f1.threat,
                       config_->fsm.throwRange,
                       zoneEnc.zones(),
                       std::span<double, kRewardFeatures>(seg.features.data() + t * kRewardFeatures,
                                                          kRewardFeatures));
    }
    const bool full = seg.ticks >= config_->holdTicks;
    int option = -1;
    if (seg.takeover) {
        if (!f1.threat || full) {
            option = kHold;
        }
    } else if (f1.selfZone != seg.zone) {
        const ZoneGrid& zg = zoneEnc.zones();
        for (core::Dir d : core::kDirs) {
            if (zg.neighbour(seg.zone, d) == f1.selfZone) {
                option = core::index(d);
            }
        }
        if (option < 0) { // not a neighbour (cannot happen by walking): drop the stretch
            seg.start = -1;
            return;
        }
    } else if (f1.threat) {
        // A ball comes: the takeover ends the option. The stretch is attributed to the way
        // self was heading (the go-d it is consistent with), or to a hold if it stood.
        option = seg.lastMove >= 0 ? seg.lastMove : kHold;
    } else if (full) {
        option = kHold;
    }
    if (option < 0) {
        return;
    }
    recordOption(side, seg.start, option, s1, seg);
    seg.start = -1;
}

void MdpLevel::recordOption(int side, int s, int o, int s1, const OptionSegment& seg) {
    const std::span<const double> rewards(seg.rewards.data(), static_cast<std::size_t>(seg.ticks));
    double sum = 0;
    for (const double r : rewards) {
        sum += r;
    }
    record(s, o, s1, sum);
    options_.add(static_cast<std::size_t>(s), static_cast<std::size_t>(o), rewards);
    for (std::size_t t = 0; t < rewards.size(); ++t) {
        journal(JournalEntry::Kind::OptionReward, s, o, static_cast<int>(t), rewards[t]);
    }
    if (options_.featureCount() > 0) {
        const std::span<const double> phi(seg.features.data(), rewards.size() * kRewardFeatures);
        options_.addFeatures(static_cast<std::size_t>(s), static_cast<std::size_t>(o), phi);
        for (std::size_t i = 0; i < phi.size(); ++i) {
            if (phi[i] != 0.0) { // one-hot bands and rare events: a few entries per tick
                journal(JournalEntry::Kind::OptionFeature,
                        s,
                        o,
                        static_cast<int>(i / kRewardFeatures),
                        phi[i],
                        static_cast<int>(i % kRewardFeatures));
            }
        }
    }
    journal(JournalEntry::Kind::OptionEnd, s, o, seg.ticks, 1.0);
    if (side == core::kPlayer) {
        if (playerLastGo_ >= 0 && !seg.takeover) {
            // Persistence: this option after a go, against what the per-state habits predict.
            const std::uint8_t* feasible =
                shape_.feasible.data() + static_cast<std::size_t>(s) * kOptionActions;
            std::array<double, kOptionActions> p{};
            double z = 0;
            for (int b = 0; b < kOptionActions; ++b) {
                p[static_cast<std::size_t>(b)] = feasible[b] ? humanActions_(s, b) + 1.0 : 0.0;
                z += p[static_cast<std::size_t>(b)];
            }
            for (int b = 0; b < kOptionActions && z > 0; ++b) {
                persist_[kRelations + relation(playerLastGo_, b)] +=
                    p[static_cast<std::size_t>(b)] / z;
            }
            persist_[relation(playerLastGo_, o)] += 1.0;
        }
        playerLastGo_ = !seg.takeover && o != kHold ? o : -1;
        humanActions_.add(s, o, 1.0);
        journal(JournalEntry::Kind::HumanAction, s, o, 0, 1.0);
    }
}

MdpLevel::Relation MdpLevel::relation(int previous, int option) {
    if (option == kHold) {
        return Stop;
    }
    if (option == previous) {
        return Same;
    }
    return core::dirFromIndex(option) == core::opposite(core::dirFromIndex(previous)) ? Back : Turn;
}

double MdpLevel::persistence(Relation rel) const {
    return (persist_[rel] + 1.0) / (persist_[kRelations + rel] + 1.0);
}

bool MdpLevel::setPersistenceCounts(const std::array<double, 2 * kRelations>& counts) {
    for (const double c : counts) {
        if (!(c >= 0) || !std::isfinite(c)) {
            return false;
        }
    }
    persist_ = counts;
    return true;
}

void MdpLevel::breakSegments() {
    optionSegments_ = {};
    playerLastGo_ = -1;
    segments_ = {};
    before_ = {-1, -1};
    after_ = {};
}

learning::Rewards MdpLevel::solverRewards() const {
    const double lambda = config_->rewardImitation();
    return learning::buildRewards(experience_,
                                  lambda,
                                  lambda != 0.0 ? humanActions_.values()
                                                : learning::StateActionMatrix());
}

learning::LaplaceModel MdpLevel::model() const {
    return {experience_, alpha()};
}

learning::ValueIterationSettings MdpLevel::solverSettings() const {
    learning::ValueIterationSettings s;
    s.gamma = config_->gamma;
    s.epsilon = config_->epsilon;
    return s;
}

void MdpLevel::solve(std::int64_t tick, int rewardIterations) {
    markSolving();
    solved_ = solveExperience(experience_,
                              humanActions_.values(),
                              *config_,
                              false,
                              nullptr,
                              tick,
                              nullptr,
                              &shape_,
                              rule_ == RecordRule::Option ? &options_ : nullptr,
                              solved_ && solved_->reward ? &*solved_->reward : nullptr,
                              rewardIterations);
}

namespace {

/** Pseudo-count of each back-off level: a state's own counts outweigh it after a few visits. */
constexpr double kBackoff = 2.0;

/**
 * Smoothed frequencies of `counts` per state, backing off to the state's situation, then to
 * all states, then to uniform: (n(s,a) + k b(a|c)) / (n(s) + k), b(a|c) = (n_c(a) + k g(a)) /
 * (n_c + k), g(a) = (n(a) + 1) / (n + A). Never zero.
 */
learning::StateActionMatrix backedOff(const learning::StateActionMatrix& counts,
                                      const LevelShape& shape) {
    const Eigen::Index S = counts.rows();
    const Eigen::Index A = counts.cols();
    Eigen::MatrixXd bySituation = Eigen::MatrixXd::Zero(shape.situations, A);
    for (Eigen::Index s = 0; s < S; ++s) {
        bySituation.row(shape.situation[static_cast<std::size_t>(s)]) += counts.row(s);
    }
    const Eigen::RowVectorXd overall = bySituation.colwise().sum();
    const Eigen::RowVectorXd g = (overall.array() + 1.0) / (overall.sum() + static_cast<double>(A));
    Eigen::MatrixXd b(shape.situations, A);
    for (int c = 0; c < shape.situations; ++c) {
        b.row(c) = (bySituation.row(c) + kBackoff * g) / (bySituation.row(c).sum() + kBackoff);
    }
    learning::StateActionMatrix out(S, A);
    for (Eigen::Index s = 0; s < S; ++s) {
        const auto c = shape.situation[static_cast<std::size_t>(s)];
        out.row(s) = (counts.row(s) + kBackoff * b.row(c)) / (counts.row(s).sum() + kBackoff);
    }
    return out;
}

} // namespace

learning::ActingSpec actingSpec(const learning::Experience& experience,
                                const learning::StateActionMatrix& humanActions,
                                const AgentConfig& config,
                                const LevelShape& shape,
                                const learning::OptionStats* options) {
    const auto S = static_cast<Eigen::Index>(shape.states);
    const auto A = static_cast<Eigen::Index>(shape.actions);
    learning::StateActionMatrix own(S, A);
    for (Eigen::Index s = 0; s < S; ++s) {
        for (Eigen::Index a = 0; a < A; ++a) {
            own(s, a) = std::max(
                0.0,
                experience.visits(static_cast<std::size_t>(s), static_cast<std::size_t>(a)) -
                    humanActions(s, a));
        }
    }
    const learning::StateActionMatrix player = backedOff(humanActions, shape);
    const learning::StateActionMatrix fsm = backedOff(own, shape);
    const double beta = config.policyKind() == PolicyKind::Soft ? config.imitationWeight() : 0.0;
    learning::ActingSpec spec;
    spec.allowed = learning::StateActionMatrix::Zero(S, A);
    spec.prior = learning::StateActionMatrix::Zero(S, A);
    spec.follow = learning::StateActionMatrix::Zero(S, A);
    spec.decide.assign(static_cast<std::size_t>(S), 0);
    // The budget is per tick of play: a one-tick level spends it per decision, the option
    // level per option, i.e. times the options' mean duration (ticks).
    double ticksPerDecision = 1.0;
    if (options != nullptr) {
        double n = 0;
        double k = 0;
        for (std::size_t st = 0; st < options->stateCount(); ++st) {
            for (std::size_t o = 0; o < options->optionCount(); ++o) {
                for (std::size_t d = 1; d <= options->maxTicks(); ++d) {
                    const double e = options->executions(st, o, d);
                    n += e;
                    k += e * static_cast<double>(d);
                }
            }
        }
        ticksPerDecision = n > 0 ? k / n : 0.5 * static_cast<double>(options->maxTicks());
    }
    spec.valueLoss =
        config.policyKind() == PolicyKind::Soft ? config.valueLoss * ticksPerDecision : 0.0;
    for (Eigen::Index s = 0; s < S; ++s) {
        const auto su = static_cast<std::size_t>(s);
        const std::uint8_t* feasible = shape.feasible.data() + su * static_cast<std::size_t>(A);
        double visits = 0;
        for (Eigen::Index a = 0; a < A; ++a) {
            visits += experience.visits(su, static_cast<std::size_t>(a));
        }
        bool decide = shape.role[su] == LevelShape::Decide &&
                      (!config.fallback || visits >= config.confidence);
        if (decide) {
            for (Eigen::Index a = 0; a < A; ++a) {
                const bool tried = experience.visits(su, static_cast<std::size_t>(a)) > 0;
                if (feasible[a] && (!config.fallback || tried)) {
                    spec.allowed(s, a) = 1.0;
                    spec.prior(s, a) = beta == 0.0 ? 1.0 : std::pow(player(s, a), beta);
                }
            }
            decide = spec.allowed.row(s).sum() > 0;
        }
        spec.decide[su] = decide ? 1 : 0;
        if (decide) {
            continue;
        }
        // Follow: what moves the NPC here (its own observed moves), over the feasible actions.
        double z = 0;
        for (Eigen::Index a = 0; a < A; ++a) {
            spec.follow(s, a) = feasible[a] ? fsm(s, a) : 0.0;
            z += spec.follow(s, a);
        }
        if (z > 0) {
            spec.follow.row(s) /= z;
        }
    }
    return spec;
}

learning::StateActionMatrix levelDiscounts(const learning::Experience& experience,
                                           const learning::OptionStats* options,
                                           double gamma,
                                           double alpha) {
    const auto S = experience.stateCount();
    const auto A = experience.actionCount();
    learning::StateActionMatrix g(static_cast<Eigen::Index>(S), static_cast<Eigen::Index>(A));
    if (options == nullptr) {
        g.setConstant(gamma);
        return g;
    }
    // E[gamma^k] with the Laplace prior's mass given the option's mean duration seen anywhere:
    // otherwise an untried option would be discounted by gamma^1 against gamma^k of tried ones.
    const double aS = alpha * static_cast<double>(S);
    const double unseen = std::pow(gamma, 0.5 * static_cast<double>(options->maxTicks()));
    for (std::size_t o = 0; o < A; ++o) {
        const double prior = options->meanDiscount(o, gamma, unseen);
        for (std::size_t s = 0; s < S; ++s) {
            const double n = options->count(s, o);
            const double sum = n > 0 ? n * options->discount(s, o, gamma, 0.0) : 0.0;
            const double den = n + aS;
            g(static_cast<Eigen::Index>(s), static_cast<Eigen::Index>(o)) =
                den > 0 ? (sum + aS * prior) / den : prior;
        }
    }
    return g;
}

learning::Experience
withSymmetryPrior(const learning::Experience& e, const LevelShape& shape, double weight) {
    // Each (s, a) gets up to `weight` pseudo-observations: what followed the same situation
    // turned a quarter, a half and three quarters (the images' successors turned back), in
    // proportion to how often each image was seen. A pair seen often keeps its own counts; one
    // never seen borrows the turned experience. Turns keep handedness: a side preference
    // relative to the ball's flight survives, a compass one is only a prior.
    learning::Experience out = e;
    if (weight <= 0 || shape.turned.empty()) {
        return out;
    }
    const std::size_t S = e.stateCount();
    const std::size_t A = e.actionCount();
    const auto image = [&](std::size_t s, int g) {
        return static_cast<std::size_t>(shape.turned[s * 3 + static_cast<std::size_t>(g - 1)]);
    };
    for (std::size_t s = 0; s < S; ++s) {
        for (std::size_t a = 0; a < A; ++a) {
            double pooled = 0;
            for (int g = 1; g <= 3; ++g) {
                pooled += e.visits(image(s, g), (a + static_cast<std::size_t>(g)) % A);
            }
            if (pooled <= 0) {
                continue;
            }
            const double c = std::min(1.0, weight / pooled);
            for (int g = 1; g <= 3; ++g) {
                const std::size_t sg = image(s, g);
                const std::size_t ag = (a + static_cast<std::size_t>(g)) % A;
                if (e.visits(sg, ag) <= 0) {
                    continue;
                }
                for (const learning::Experience::Successor& x : e.successors(sg, ag)) {
                    out.addCount(s, a, image(x.s1, 4 - g), c * x.count);
                }
                out.addRewardSum(s, a, c * e.rewardSum(sg, ag));
            }
        }
    }
    return out;
}

SolvedPolicy solveExperience(const learning::Experience& experience,
                             const learning::StateActionMatrix& humanActions,
                             const AgentConfig& config,
                             bool fast,
                             const Eigen::VectorXd* warm,
                             std::int64_t tick,
                             const learning::LaplaceModel* prebuilt,
                             const LevelShape* shape,
                             const learning::OptionStats* options,
                             const LearnedReward* previousReward,
                             int rewardIterations) {
    // The ego level's rotation prior (withSymmetryPrior) replaces the counts it is solved from;
    // a model prebuilt from the raw counts does not fit them.
    std::optional<learning::Experience> pooled;
    if (config.symmetryPrior > 0 && shape != nullptr && !shape->turned.empty()) {
        pooled.emplace(withSymmetryPrior(experience, *shape, config.symmetryPrior));
        prebuilt = nullptr;
    }
    const learning::Experience& ex = pooled ? *pooled : experience;
    const auto S = static_cast<int>(ex.stateCount());
    const double alpha = learning::alphaOr(config.alpha, ex.stateCount());
    const auto t0 = std::chrono::steady_clock::now();
    assert(prebuilt == nullptr ||
           (prebuilt->alpha() == alpha && prebuilt->stateCount() == ex.stateCount()));
    std::optional<learning::LaplaceModel> built;
    if (prebuilt == nullptr) {
        built.emplace(ex, alpha);
    }
    const learning::LaplaceModel& model = prebuilt != nullptr ? *prebuilt : *built;
    const double lambda = config.rewardImitation();
    learning::Rewards R = learning::buildRewards(
        ex, lambda, lambda != 0.0 ? humanActions : learning::StateActionMatrix());
    SolvedPolicy p;
    if (config.actingSolver() && shape != nullptr) {
        // Back up what is acted on: the acting set, the fallback's moves, the soft policy,
        // the options' folded discounts (learning::solveActing, max-norm stopping).
        learning::Rewards RA(R.rows(), R.cols());
        const learning::StateActionMatrix g = levelDiscounts(ex, options, config.gamma, alpha);
        if (options != nullptr && config.rewardLearned() &&
            options->featureCount() == static_cast<std::size_t>(kRewardFeatures)) {
            const learning::FeatureMatrix phi = learning::optionFeatures(*options, config.gamma);
            p.reward = fitLevelReward(
                model, humanActions, config, *shape, phi, g, previousReward, rewardIterations);
            RA =
                learning::linearRewards(phi, static_cast<std::size_t>(R.cols()), p.reward->weights);
        } else if (options != nullptr) {
            for (Eigen::Index s = 0; s < R.rows(); ++s) {
                for (Eigen::Index a = 0; a < R.cols(); ++a) {
                    RA(s, a) = options->discountedReward(
                        static_cast<std::size_t>(s), static_cast<std::size_t>(a), config.gamma);
                }
            }
        } else {
            RA = learning::meanRewards(ex);
        }
        if (lambda != 0.0) {
            RA += lambda * learning::imitationLogPolicy(humanActions);
        }
        p.spec = actingSpec(ex, humanActions, config, *shape, options);
        learning::ActingSettings settings;
        settings.epsilon = config.epsilon;
        learning::ActingSolution sol =
            learning::solveActing(model,
                                  RA,
                                  g,
                                  p.spec,
                                  warm != nullptr && warm->size() == S ? *warm : Eigen::VectorXd(),
                                  settings);
        p.values = std::move(sol.values);
        p.q = std::move(sol.q);
        p.policy = std::move(sol.policy);
        p.sweeps = sol.sweeps;
        p.stopRule = learning::StopRule::MaxNorm;
        p.residual = sol.residual;
        p.bound = learning::stopBound(p.stopRule, config.epsilon, config.gamma);
        p.converged = sol.converged;
    } else if (fast) {
        learning::PolicySolverSettings settings;
        settings.gamma = config.gamma;
        settings.epsilon = config.epsilon;
        learning::PolicySolution sol = learning::solvePolicy(
            model, R, warm != nullptr && warm->size() == S ? *warm : Eigen::VectorXd(), settings);
        p.q = std::move(sol.q); // bellmanQ(model, R, gamma, sol.values), computed once
        p.values = std::move(sol.values);
        p.policy = std::move(sol.policy);
        p.sweeps = sol.sweeps;
        p.stopRule = learning::StopRule::Span;
        p.residual = sol.span;
        p.bound = learning::stopBound(p.stopRule, config.epsilon, config.gamma);
        p.converged = sol.converged;
    } else {
        learning::ValueIterationSettings settings;
        settings.gamma = config.gamma;
        settings.epsilon = config.epsilon;
        learning::ValueIteration vi(built ? std::move(*built) : model, std::move(R), settings);
        vi.solve();
        p.values = vi.values();
        p.q = vi.q();
        p.policy = vi.policy();
        p.sweeps = vi.sweeps();
        p.stopRule = learning::StopRule::MaxNorm;
        p.residual = vi.residual();
        p.bound = vi.bound();
        p.converged = vi.converged();
    }
    const auto A = static_cast<int>(ex.actionCount());
    p.visits = learning::StateActionMatrix::Zero(S, A);
    for (int st = 0; st < S; ++st) {
        for (int a = 0; a < A; ++a) {
            p.visits(st, a) = ex.visits(static_cast<std::size_t>(st), static_cast<std::size_t>(a));
        }
    }
    p.solveMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    p.observationsAtSolve = ex.recordCount();
    p.tickAtSolve = tick;
    return p;
}

LearnedReward fitLevelReward(const learning::LaplaceModel& model,
                             const learning::StateActionMatrix& humanActions,
                             const AgentConfig& config,
                             const LevelShape& shape,
                             const learning::FeatureMatrix& phi,
                             const learning::StateActionMatrix& discounts,
                             const LearnedReward* previous,
                             int maxIterations) {
    const auto S = static_cast<Eigen::Index>(shape.states);
    const auto A = static_cast<Eigen::Index>(shape.actions);
    learning::SoftSpec spec;
    spec.discount = discounts;
    spec.allowed = learning::StateActionMatrix::Zero(S, A);
    for (Eigen::Index s = 0; s < S; ++s) {
        for (Eigen::Index a = 0; a < A; ++a) {
            spec.allowed(s, a) = shape.feasible[static_cast<std::size_t>(s * A + a)];
        }
    }
    spec.tau = Eigen::VectorXd::Constant(S, config.rewardTemperature);
    LearnedReward out;
    out.handSet = handSetWeights(config.rewards);
    learning::IrlPrior prior = learning::gaussianPrior(out.handSet, config.rewardPrior);
    prior.lower =
        Eigen::VectorXd::Constant(kRewardFeatures, -std::numeric_limits<double>::infinity());
    prior.upper = rewardUpperBounds(out.handSet);
    learning::IrlSettings settings;
    const bool warm = previous != nullptr && previous->weights.size() == kRewardFeatures &&
                      previous->handSet == out.handSet;
    // A cold fit runs to convergence (about 30 evaluations at 5 x 5 zones, docs/IRL.md); an
    // update continues from the last fit with a budget, an anytime refinement.
    settings.maxIterations = maxIterations >= 0 ? maxIterations
                             : warm             ? kWarmIrlIterations
                                                : kColdIrlIterations;
    const learning::IrlResult fit =
        learning::fitIrl(model,
                         phi,
                         spec,
                         humanActions,
                         prior,
                         settings,
                         warm ? previous->weights : Eigen::VectorXd(),
                         warm ? previous->warm : learning::IrlWarmStart{});
    out.weights = fit.weights;
    out.logLikelihood = fit.logLikelihood;
    out.iterations = fit.iterations;
    out.evaluations = fit.evaluations;
    out.converged = fit.converged;
    out.warm = fit.warm;
    for (Eigen::Index s = 0; s < S; ++s) {
        for (Eigen::Index a = 0; a < A; ++a) {
            if (spec.allowed(s, a) > 0) {
                out.observations += humanActions(s, a);
            }
        }
    }
    return out;
}

void applyJournal(const JournalEntry& e,
                  learning::Experience& experience,
                  FadingCounts& humanActions,
                  learning::OptionStats* options) {
    switch (e.kind) {
    case JournalEntry::Kind::OptionReward:
        if (options != nullptr) {
            options->addRewardAt(e.s, e.a, e.s1, e.value);
        }
        break;
    case JournalEntry::Kind::OptionEnd:
        if (options != nullptr) {
            options->addExecutions(e.s, e.a, e.s1, e.value);
        }
        break;
    case JournalEntry::Kind::OptionFeature:
        if (options != nullptr && e.feature < options->featureCount()) {
            options->addFeatureAt(e.s, e.a, e.s1, e.feature, e.value);
        }
        break;
    case JournalEntry::Kind::Transition:
        experience.record(e.s, e.a, e.s1, e.value);
        break;
    case JournalEntry::Kind::HumanAction:
        humanActions.add(static_cast<Eigen::Index>(e.s), static_cast<Eigen::Index>(e.a), e.value);
        break;
    case JournalEntry::Kind::Decay:
        experience.decay(e.value);
        humanActions.decay(e.value);
        if (options != nullptr) {
            options->decay(e.value);
        }
        break;
    case JournalEntry::Kind::Clear:
        experience.clear();
        humanActions.clear();
        if (options != nullptr) {
            options->clear();
        }
        break;
    }
}

double MdpLevel::stateVisits(int s) const {
    double n = 0;
    for (int a = 0; a < numActions(); ++a) {
        n += experience_.visits(static_cast<std::size_t>(s), static_cast<std::size_t>(a));
    }
    return n;
}

bool MdpLevel::confident(int s) const {
    return solved_ && solved_->visits.row(s).sum() >= config_->confidence;
}

core::Dir MdpLevel::act(int s, bool fallback) const {
    if (!solved_) {
        return core::Dir::None;
    }
    if (!fallback) {
        return core::dirFromIndex(static_cast<int>(solved_->policy[static_cast<std::size_t>(s)]));
    }
    if (!confident(s)) {
        return core::Dir::None;
    }
    int best = -1;
    for (int a = 0; a < kActions; ++a) {
        if (solved_->visits(s, a) > 0 && (best < 0 || solved_->q(s, a) > solved_->q(s, best))) {
            best = a;
        }
    }
    return core::dirFromIndex(best);
}

std::array<double, kOptionActions> MdpLevel::actionDistribution(int s, int previous) const {
    std::array<double, kOptionActions> out{};
    if (!solved_ || !solved_->acting()) {
        const core::Dir d = act(s, config_->fallback);
        if (d != core::Dir::None) {
            out[static_cast<std::size_t>(core::index(d))] = 1.0;
        }
        return out;
    }
    const learning::ActingSpec& spec = solved_->spec;
    const auto su = static_cast<std::size_t>(s);
    if (!spec.decide[su]) {
        return out;
    }
    const auto A = static_cast<std::size_t>(numActions());
    std::array<double, kOptionActions> prior{};
    std::copy_n(spec.prior.data() + su * A, A, prior.begin());
    const double beta =
        config_->policyKind() == PolicyKind::Soft ? config_->imitationWeight() : 0.0;
    if (config_->persistence && previous >= 0 && previous < kHold && rule_ == RecordRule::Option &&
        beta > 0) {
        for (std::size_t a = 0; a < A; ++a) {
            prior[a] *= std::pow(persistence(relation(previous, static_cast<int>(a))), beta);
        }
    }
    learning::actingDistribution({solved_->q.data() + su * A, A},
                                 {spec.allowed.data() + su * A, A},
                                 {prior.data(), A},
                                 spec.valueLoss,
                                 {out.data(), A});
    return out;
}

int MdpLevel::chooseAction(int s, bool fallback, core::Rng& rng, int previous) const {
    if (!solved_) {
        return -1;
    }
    if (!solved_->acting()) {
        const core::Dir d = act(s, fallback);
        return d == core::Dir::None ? -1 : core::index(d);
    }
    const std::array<double, kOptionActions> p = actionDistribution(s, previous);
    int support = 0;
    int only = -1;
    for (int a = 0; a < numActions(); ++a) {
        if (p[static_cast<std::size_t>(a)] > 0) {
            ++support;
            only = a;
        }
    }
    if (support <= 1) {
        return only;
    }
    double u = rng.uniform();
    for (int a = 0; a < numActions(); ++a) {
        u -= p[static_cast<std::size_t>(a)];
        if (u < 0) {
            return a;
        }
    }
    return only; // rounding: the last action with mass
}

void MdpLevel::clear() {
    journal(JournalEntry::Kind::Clear, 0, 0, 0, 0);
    divergence_.reset();
    experience_.clear();
    humanActions_.clear();
    options_.clear();
    persist_ = {};
    breakSegments();
    solved_.reset();
}

void MdpLevel::decay(double factor) {
    journal(JournalEntry::Kind::Decay, 0, 0, 0, factor);
    experience_.decay(factor);
    humanActions_.decay(factor);
    options_.decay(factor);
    for (double& c : persist_) {
        c *= factor;
    }
}

} // namespace dodge::agent
