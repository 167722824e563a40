// One learned MDP level: the composition of its parts, and the shape of its states.
#include "dodge/agent/mdp_level.hpp"

#include "dodge/agent/ego_encoder.hpp"
#include "dodge/agent/paper_encoder.hpp"
#include "dodge/learning/laplace_model.hpp"

namespace dodge::agent {

MdpLevel::MdpLevel(std::unique_ptr<StateEncoder> encoder,
                   RecordRule rule,
                   const AgentConfig& config)
    : encoder_(std::move(encoder)), rule_(rule), shape_(makeShape(*encoder_, rule)),
      config_(&config), counts_(static_cast<std::size_t>(encoder_->numStates()),
                                static_cast<std::size_t>(numActions())),
      recorder_(*encoder_, rule, config, shape_), policy_(config, rule, numActions(), recorder_),
      divergence_(static_cast<std::size_t>(encoder_->numStates()),
                  static_cast<std::size_t>(numActions())) {
    if (rule_ == RecordRule::Option) {
        counts_.hasOptions = true;
        counts_.options = learning::OptionStats(static_cast<std::size_t>(numStates()),
                                                static_cast<std::size_t>(numActions()),
                                                static_cast<std::size_t>(config.holdTicks));
        if (config.rewardLearned()) {
            counts_.options.setFeatureCount(kRewardFeatures);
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

void MdpLevel::apply(const JournalEntry& entry) {
    divergence_.beforeApply(counts_.experience, entry);
    if (journal_ != nullptr) {
        journal_->push_back(entry);
        journal_->back().level = levelIndex_;
    }
    counts_.apply(entry);
}

double MdpLevel::alpha() const {
    return learning::alphaOr(config_->alpha, static_cast<std::size_t>(numStates()));
}

void MdpLevel::breakSegments() {
    recorder_.breakSegments();
    cache_.reset();
}

learning::Rewards MdpLevel::solverRewards() const {
    const double lambda = config_->rewardImitation();
    return learning::buildRewards(counts_.experience,
                                  lambda,
                                  lambda != 0.0 ? counts_.humanActions.values()
                                                : learning::StateActionMatrix());
}

learning::LaplaceModel MdpLevel::model() const {
    return {counts_.experience, alpha()};
}

learning::ValueIterationSettings MdpLevel::solverSettings() const {
    learning::ValueIterationSettings s;
    s.gamma = config_->gamma;
    s.epsilon = config_->epsilon;
    return s;
}

void MdpLevel::solve(std::int64_t tick, int rewardIterations) {
    markSolving();
    policy_.set(solveExperience(counts_.experience,
                                counts_.humanActions.values(),
                                *config_,
                                false,
                                nullptr,
                                tick,
                                nullptr,
                                &shape_,
                                counts_.optionsOrNull(),
                                solved() && solved()->reward ? &*solved()->reward : nullptr,
                                rewardIterations));
}

learning::LevelSolveSettings solveSettings(const AgentConfig& config) {
    learning::LevelSolveSettings s;
    s.gamma = config.gamma;
    s.epsilon = config.epsilon;
    s.alpha = config.alpha;
    s.rewardImitation = config.rewardImitation();
    s.acting = config.actingSolver();
    s.soft = config.policyKind() == PolicyKind::Soft;
    s.imitationWeight = config.imitationWeight();
    s.valueLoss = config.valueLoss;
    s.fallback = config.fallback;
    s.confidence = config.confidence;
    s.symmetryPrior = config.symmetryPrior;
    s.rewardLearned = config.rewardLearned();
    if (s.rewardLearned) {
        s.handSet = handSetWeights(config.rewards);
        s.rewardPrior = config.rewardPrior;
        s.rewardTemperature = config.rewardTemperature;
        s.rewardUpper = rewardUpperBounds(s.handSet);
    }
    return s;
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
    return learning::solveExperience(experience,
                                     humanActions,
                                     solveSettings(config),
                                     fast,
                                     warm,
                                     tick,
                                     prebuilt,
                                     shape,
                                     options,
                                     previousReward,
                                     rewardIterations);
}

double MdpLevel::stateVisits(int s) const {
    double n = 0;
    for (int a = 0; a < numActions(); ++a) {
        n += counts_.experience.visits(static_cast<std::size_t>(s), static_cast<std::size_t>(a));
    }
    return n;
}

void MdpLevel::clear() {
    apply({JournalEntry::Kind::Clear, 0, 0, 0, 0, 0, 0.0});
    divergence_.reset();
    recorder_.clear();
    cache_.reset();
    policy_.reset();
}

void MdpLevel::decay(double factor) {
    apply({JournalEntry::Kind::Decay, 0, 0, 0, 0, 0, factor});
    recorder_.decay(factor);
}

} // namespace dodge::agent
