// One learned MDP level: recording rules, solving, confident actions.
#include "dodge/agent/mdp_level.hpp"

#include "dodge/learning/laplace_model.hpp"
#include "dodge/learning/policy_solver.hpp"

#include <cassert>
#include <chrono>
#include <optional>

namespace dodge::agent {

MdpLevel::MdpLevel(std::unique_ptr<StateEncoder> encoder,
                   RecordRule rule,
                   const AgentConfig& config)
    : encoder_(std::move(encoder)), rule_(rule), config_(&config),
      experience_(static_cast<std::size_t>(encoder_->numStates()), kActions),
      humanActions_(learning::StateActionMatrix::Zero(encoder_->numStates(), kActions)),
      divergence_(static_cast<std::size_t>(encoder_->numStates()), kActions) {}

void MdpLevel::record(int s, int a, int s1, double reward) {
    divergence_.beforeRecord(experience_, static_cast<std::size_t>(s), static_cast<std::size_t>(a));
    experience_.record(static_cast<std::size_t>(s),
                       static_cast<std::size_t>(a),
                       static_cast<std::size_t>(s1),
                       reward);
    journal(JournalEntry::Kind::Transition, s, a, s1, reward);
}

double MdpLevel::alpha() const {
    return config_->alpha ? *config_->alpha : 1.0 / static_cast<double>(numStates());
}

bool MdpLevel::EncodedAfter::matches(const core::World& w) const {
    return world == &w && tick == w.tick && matchTick == w.matchTick && match == w.match &&
           pos[0] == w.chars[0].pos && pos[1] == w.chars[1].pos && balls == w.balls.size();
}

void MdpLevel::beginTick(const core::World& world) {
    const bool reuse = after_.matches(world);
    for (int side = 0; side < 2; ++side) {
        const auto i = static_cast<std::size_t>(side);
        before_[i] =
            reuse && after_.state[i] >= 0 ? after_.state[i] : encoder_->encode(world, side);
    }
    after_.world = nullptr;
}

void MdpLevel::endTick(const core::World& world,
                       const std::array<core::Dir, 2>& moves,
                       const std::array<bool, 2>& observeSide) {
    after_ = EncodedAfter{&world,
                          world.tick,
                          world.matchTick,
                          world.match,
                          {world.chars[0].pos, world.chars[1].pos},
                          world.balls.size(),
                          {-1, -1}};
    for (int side = 0; side < 2; ++side) {
        const auto i = static_cast<std::size_t>(side);
        if (!observeSide[i] || before_[i] < 0) {
            continue;
        }
        const int s0 = before_[i];
        const core::Dir move = moves[i];
        if (side == core::kPlayer && move != core::Dir::None) {
            humanActions_(s0, core::index(move)) += 1.0;
            journal(JournalEntry::Kind::HumanAction, s0, core::index(move), 0, 1.0);
        }
        if (rule_ == RecordRule::Tick) {
            // Only a move is recorded: without one, neither the next state nor the reward is
            // needed (both are pure functions of the world).
            if (move != core::Dir::None) {
                double r = 0;
                after_.state[i] = encoder_->encodeWithReward(world, side, config_->rewards, r);
                record(s0, core::index(move), after_.state[i], r);
            }
            continue;
        }
        double r = 0;
        const int s1 = encoder_->encodeWithReward(world, side, config_->rewards, r);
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

void MdpLevel::breakSegments() {
    segments_ = {};
    before_ = {-1, -1};
    after_ = {};
}

learning::Rewards MdpLevel::solverRewards() const {
    return learning::buildRewards(experience_,
                                  config_->imitation,
                                  config_->imitation != 0.0 ? humanActions_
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

void MdpLevel::solve(std::int64_t tick) {
    markSolving();
    solved_ = solveExperience(experience_, humanActions_, *config_, false, nullptr, tick);
}

SolvedPolicy solveExperience(const learning::Experience& experience,
                             const learning::StateActionMatrix& humanActions,
                             const AgentConfig& config,
                             bool fast,
                             const Eigen::VectorXd* warm,
                             std::int64_t tick,
                             const learning::LaplaceModel* prebuilt) {
    const auto S = static_cast<int>(experience.stateCount());
    const double alpha = config.alpha ? *config.alpha : 1.0 / S;
    const auto t0 = std::chrono::steady_clock::now();
    assert(prebuilt == nullptr ||
           (prebuilt->alpha() == alpha && prebuilt->stateCount() == experience.stateCount()));
    std::optional<learning::LaplaceModel> built;
    if (prebuilt == nullptr) {
        built.emplace(experience, alpha);
    }
    const learning::LaplaceModel& model = prebuilt != nullptr ? *prebuilt : *built;
    learning::Rewards R = learning::buildRewards(
        experience,
        config.imitation,
        config.imitation != 0.0 ? humanActions : learning::StateActionMatrix());
    SolvedPolicy p;
    if (fast) {
        learning::PolicySolverSettings settings;
        settings.gamma = config.gamma;
        settings.epsilon = config.epsilon;
        learning::PolicySolution sol = learning::solvePolicy(
            model, R, warm != nullptr && warm->size() == S ? *warm : Eigen::VectorXd(), settings);
        p.q = std::move(sol.q); // bellmanQ(model, R, gamma, sol.values), computed once
        p.values = std::move(sol.values);
        p.policy = std::move(sol.policy);
        p.sweeps = sol.sweeps;
        p.residual = sol.span;
        p.bound = 2 * config.epsilon * config.gamma / (1 - config.gamma);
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
        p.residual = vi.residual();
        p.bound = vi.bound();
        p.converged = vi.converged();
    }
    p.visits = learning::StateActionMatrix::Zero(S, kActions);
    for (int st = 0; st < S; ++st) {
        for (int a = 0; a < kActions; ++a) {
            p.visits(st, a) =
                experience.visits(static_cast<std::size_t>(st), static_cast<std::size_t>(a));
        }
    }
    p.solveMs =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    p.observationsAtSolve = experience.recordCount();
    p.tickAtSolve = tick;
    return p;
}

void applyJournal(const JournalEntry& e,
                  learning::Experience& experience,
                  learning::StateActionMatrix& humanActions) {
    switch (e.kind) {
    case JournalEntry::Kind::Transition:
        experience.record(e.s, e.a, e.s1, e.value);
        break;
    case JournalEntry::Kind::HumanAction:
        humanActions(static_cast<Eigen::Index>(e.s), static_cast<Eigen::Index>(e.a)) += e.value;
        break;
    case JournalEntry::Kind::Decay:
        experience.decay(e.value);
        humanActions *= e.value;
        break;
    case JournalEntry::Kind::Clear:
        experience.clear();
        humanActions.setZero();
        break;
    }
}

double MdpLevel::stateVisits(int s) const {
    double n = 0;
    for (int a = 0; a < kActions; ++a) {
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

void MdpLevel::clear() {
    journal(JournalEntry::Kind::Clear, 0, 0, 0, 0);
    divergence_.reset();
    experience_.clear();
    humanActions_.setZero();
    breakSegments();
    solved_.reset();
}

void MdpLevel::decay(double factor) {
    journal(JournalEntry::Kind::Decay, 0, 0, 0, factor);
    experience_.decay(factor);
    humanActions_ *= factor;
}

} // namespace dodge::agent
