// capture() and restore(): between a LearningNpc and the plain SaveData.
#include "dodge/persist/save_data.hpp"

#include "dodge/agent/agent_settings.hpp"
#include "dodge/agent/ego_encoder.hpp"
#include "dodge/learning/value_iteration.hpp"
#include "dodge/version.hpp"

#include <cassert>
#include <limits>

namespace dodge::persist {

namespace {

SavedLevel captureLevel(const agent::MdpLevel& level, LevelKind kind) {
    const learning::Experience& x = level.experience();
    SavedLevel out;
    out.kind = kind;
    out.states = static_cast<std::uint32_t>(x.stateCount());
    out.actions = static_cast<std::uint32_t>(x.actionCount());
    out.records = x.recordCount();
    const std::size_t S = x.stateCount();
    const std::size_t A = x.actionCount();
    out.pairs.reserve(x.distinctPairs());
    for (std::size_t s = 0; s < S; ++s) {
        for (std::size_t a = 0; a < A; ++a) {
            const auto range = x.successors(s, a);
            if (range.empty()) {
                continue;
            }
            SavedPair p;
            p.row = static_cast<std::uint32_t>(s * A + a);
            p.rewardSum = x.rewardSum(s, a);
            p.successors.reserve(range.size());
            for (const learning::Experience::Successor succ : range) {
                p.successors.push_back({static_cast<std::uint32_t>(succ.s1), succ.count});
            }
            out.pairs.push_back(std::move(p));
        }
    }
    const learning::StateActionMatrix h = level.humanActions();
    for (Eigen::Index s = 0; s < h.rows(); ++s) {
        for (Eigen::Index a = 0; a < h.cols(); ++a) {
            if (h(s, a) != 0.0) {
                out.human.push_back({static_cast<std::uint32_t>(static_cast<std::size_t>(s) * A +
                                                                static_cast<std::size_t>(a)),
                                     h(s, a)});
            }
        }
    }
    const learning::OptionStats& os = level.optionStats();
    if (os.stateCount() > 0) {
        const std::size_t H = os.maxTicks();
        for (std::size_t s = 0; s < S; ++s) {
            for (std::size_t a = 0; a < A; ++a) {
                for (std::size_t k = 0; k < H; ++k) {
                    const auto cell = static_cast<std::uint32_t>((s * A + a) * H + k);
                    if (const double n = os.executions(s, a, k + 1); n != 0.0) {
                        out.optionExecutions.push_back({cell, n});
                    }
                    if (const double r = os.rewardAt(s, a, k); r != 0.0) {
                        out.optionRewards.push_back({cell, r});
                    }
                    for (std::size_t f = 0; f < os.featureCount(); ++f) {
                        if (const double v = os.featureAt(s, a, k, f); v != 0.0) {
                            out.optionFeatures.push_back(
                                {static_cast<std::uint32_t>(cell * os.featureCount() + f), v});
                        }
                    }
                }
            }
        }
    }
    if (const auto& solved = level.solved()) {
        SavedPolicy p;
        if (solved->acting()) {
            p.acting = true;
            p.valueLoss = solved->spec.valueLoss;
            const auto sparse = [A](const learning::StateActionMatrix& m) {
                std::vector<SavedEntry> v;
                for (Eigen::Index s = 0; s < m.rows(); ++s) {
                    for (Eigen::Index a = 0; a < m.cols(); ++a) {
                        if (m(s, a) != 0.0) {
                            v.push_back(
                                {static_cast<std::uint32_t>(static_cast<std::size_t>(s) * A +
                                                            static_cast<std::size_t>(a)),
                                 m(s, a)});
                        }
                    }
                }
                return v;
            };
            p.allowed = sparse(solved->spec.allowed);
            p.prior = sparse(solved->spec.prior);
            p.follow = sparse(solved->spec.follow);
        }
        p.values.assign(solved->values.data(), solved->values.data() + solved->values.size());
        p.policy.reserve(solved->policy.size());
        for (const std::size_t action : solved->policy) {
            p.policy.push_back(static_cast<std::uint8_t>(action));
        }
        p.q.assign(solved->q.data(), solved->q.data() + solved->q.size());
        for (Eigen::Index s = 0; s < solved->visits.rows(); ++s) {
            for (Eigen::Index a = 0; a < solved->visits.cols(); ++a) {
                if (solved->visits(s, a) != 0.0) {
                    p.visits.push_back({static_cast<std::uint32_t>(static_cast<std::size_t>(s) * A +
                                                                   static_cast<std::size_t>(a)),
                                        solved->visits(s, a)});
                }
            }
        }
        p.sweeps = solved->sweeps;
        p.residual = solved->residual;
        p.converged = solved->converged;
        p.solveMs = solved->solveMs;
        p.observationsAtSolve = solved->observationsAtSolve;
        p.tickAtSolve = solved->tickAtSolve;
        if (const auto& r = solved->reward) {
            p.rewardWeights.assign(r->weights.data(), r->weights.data() + r->weights.size());
            p.rewardHandSet.assign(r->handSet.data(), r->handSet.data() + r->handSet.size());
            p.rewardLogLikelihood = r->logLikelihood;
            p.rewardObservations = r->observations;
            p.rewardIterations = static_cast<std::uint32_t>(r->iterations);
            p.rewardEvaluations = static_cast<std::uint32_t>(r->evaluations);
            p.rewardConverged = r->converged;
        }
        out.solved = std::move(p);
    }
    return out;
}

void restoreLevel(const SavedLevel& in, agent::MdpLevel& level, const agent::AgentConfig& config) {
    learning::Experience& x = level.experience();
    const std::size_t A = x.actionCount();
    assert(in.states == x.stateCount() && in.actions == A);
    for (const SavedPair& p : in.pairs) {
        const std::size_t s = p.row / A;
        const std::size_t a = p.row % A;
        for (const SavedSuccessor& succ : p.successors) {
            x.addCount(s, a, succ.s1, succ.n);
        }
        x.addRewardSum(s, a, p.rewardSum);
    }
    x.setRecordCount(in.records);
    learning::StateActionMatrix h = learning::StateActionMatrix::Zero(
        static_cast<Eigen::Index>(in.states), static_cast<Eigen::Index>(A));
    for (const SavedEntry& e : in.human) {
        h(static_cast<Eigen::Index>(e.row / A), static_cast<Eigen::Index>(e.row % A)) = e.value;
    }
    level.setHumanActions(h);
    learning::OptionStats& os = level.optionStats();
    if (os.stateCount() > 0) {
        const std::size_t H = os.maxTicks();
        for (const SavedEntry& e : in.optionExecutions) {
            os.addExecutions(e.row / H / A, (e.row / H) % A, e.row % H + 1, e.value);
        }
        for (const SavedEntry& e : in.optionRewards) {
            os.addRewardAt(e.row / H / A, (e.row / H) % A, e.row % H, e.value);
        }
        // The decoder checked that features come only with a learned reward (the level then
        // keeps agent::kRewardFeatures of them).
        if (const std::size_t K = os.featureCount(); K > 0) {
            for (const SavedEntry& e : in.optionFeatures) {
                const std::size_t cell = e.row / K;
                os.addFeatureAt(cell / H / A, (cell / H) % A, cell % H, e.row % K, e.value);
            }
        }
    }
    if (!in.solved) {
        return;
    }
    const SavedPolicy& p = *in.solved;
    const auto S = static_cast<Eigen::Index>(in.states);
    const auto cols = static_cast<Eigen::Index>(A);
    agent::SolvedPolicy out;
    out.values = Eigen::Map<const Eigen::VectorXd>(p.values.data(), S);
    out.q = Eigen::Map<const learning::StateActionMatrix>(p.q.data(), S, cols);
    out.policy.assign(p.policy.begin(), p.policy.end());
    out.visits = learning::StateActionMatrix::Zero(S, cols);
    for (const SavedEntry& e : p.visits) {
        out.visits(static_cast<Eigen::Index>(e.row / A), static_cast<Eigen::Index>(e.row % A)) =
            e.value;
    }
    out.sweeps = static_cast<std::size_t>(p.sweeps);
    out.stopRule = savedStopRule(p);
    out.residual = p.residual;
    out.bound = learning::stopBound(out.stopRule, config.epsilon, config.gamma);
    out.converged = p.converged;
    out.solveMs = p.solveMs;
    out.observationsAtSolve = p.observationsAtSolve;
    out.tickAtSolve = p.tickAtSolve;
    if (!p.rewardWeights.empty()) {
        agent::LearnedReward r;
        r.weights = Eigen::Map<const Eigen::VectorXd>(
            p.rewardWeights.data(), static_cast<Eigen::Index>(p.rewardWeights.size()));
        r.handSet = Eigen::Map<const Eigen::VectorXd>(
            p.rewardHandSet.data(), static_cast<Eigen::Index>(p.rewardHandSet.size()));
        r.logLikelihood = p.rewardLogLikelihood;
        r.observations = p.rewardObservations;
        r.iterations = static_cast<int>(p.rewardIterations);
        r.evaluations = static_cast<int>(p.rewardEvaluations);
        r.converged = p.rewardConverged;
        out.reward = std::move(r);
    }
    if (p.acting) {
        learning::ActingSpec& spec = out.spec;
        const auto dense = [&](const std::vector<SavedEntry>& v) {
            learning::StateActionMatrix m = learning::StateActionMatrix::Zero(S, cols);
            for (const SavedEntry& e : v) {
                m(static_cast<Eigen::Index>(e.row / A), static_cast<Eigen::Index>(e.row % A)) =
                    e.value;
            }
            return m;
        };
        spec.allowed = dense(p.allowed);
        spec.prior = dense(p.prior);
        spec.follow = dense(p.follow);
        spec.decide.assign(static_cast<std::size_t>(S), 0);
        for (Eigen::Index s = 0; s < S; ++s) {
            spec.decide[static_cast<std::size_t>(s)] = spec.allowed.row(s).sum() > 0 ? 1 : 0;
        }
        spec.valueLoss = p.valueLoss;
    }
    level.setSolved(std::move(out));
}

} // namespace

std::size_t SavedLevel::nonZeros() const {
    std::size_t n = 0;
    for (const SavedPair& p : pairs) {
        n += p.successors.size();
    }
    return n;
}

std::uint64_t SaveData::observations() const {
    std::uint64_t n = 0;
    for (const SavedLevel& l : levels) {
        n += l.records;
    }
    return n;
}

bool sameAgentConfig(const agent::AgentConfig& a, const agent::AgentConfig& b) {
    for (const agent::AgentSetting& s : agent::kAgentSettings) {
        if ((s.use & agent::kAgentSave) != 0 && !agent::sameAgentSetting(s, a, b)) {
            return false;
        }
    }
    return true;
}

std::uint64_t legacyEgoStates(const agent::AgentConfig& config) {
    return static_cast<std::uint64_t>(agent::EgoEncoder::kFlyingValues) * 16 *
           (config.egoOpponent ? 12 : 1);
}

std::uint64_t expectedStates(LevelKind kind, const agent::AgentConfig& config) {
    if (kind == LevelKind::Ego) {
        return static_cast<std::uint64_t>(agent::EgoEncoder(config.egoOpponent).numStates());
    }
    const auto g2 =
        static_cast<std::uint64_t>(config.zones) * static_cast<std::uint64_t>(config.zones);
    return 2 * g2 * g2;
}

SaveData capture(const agent::LearningNpc& npc, const core::GameConfig& game) {
    SaveData d;
    d.meta.program = kVersion;
    d.meta.ticksObserved = npc.ticksObserved();
    d.game = game;
    d.agent = npc.config();
    d.levels.push_back(captureLevel(npc.zoneLevel(), LevelKind::Zone));
    if (const agent::MdpLevel* ego = npc.egoLevel()) {
        d.levels.push_back(captureLevel(*ego, LevelKind::Ego));
    }
    const std::vector<double>& style = npc.calmStyle().counts();
    for (std::size_t i = 0; i < style.size(); ++i) {
        if (style[i] > 0) {
            d.style.push_back({static_cast<std::uint32_t>(i), style[i]});
        }
    }
    d.persistence = npc.zoneLevel().persistenceCounts();
    return d;
}

std::unique_ptr<agent::LearningNpc>
restore(const SaveData& data, const core::Arena& arena, std::uint64_t seed) {
    auto npc = std::make_unique<agent::LearningNpc>(data.agent, arena, seed);
    for (const SavedLevel& level : data.levels) {
        agent::MdpLevel* target =
            level.kind == LevelKind::Zone ? &npc->zoneLevel() : npc->egoLevel();
        assert(target != nullptr);
        restoreLevel(level, *target, npc->config());
    }
    std::vector<double> style(agent::CalmStyle::kSize, 0.0);
    for (const SavedEntry& e : data.style) {
        style[e.row] = e.value; // rows and values checked by the decoder
    }
    [[maybe_unused]] const bool styleOk = npc->calmStyle().assign(style);
    [[maybe_unused]] const bool persistOk = npc->zoneLevel().setPersistenceCounts(data.persistence);
    assert(styleOk && persistOk);
    npc->setTicksObserved(data.meta.ticksObserved);
    return npc;
}

learning::StopRule savedStopRule(const SavedPolicy& p) {
    if (p.acting) {
        return learning::StopRule::MaxNorm;
    }
    const std::size_t S = p.values.size();
    const std::size_t A = S > 0 ? p.q.size() / S : 0;
    for (std::size_t s = 0; s < S && A > 0; ++s) {
        double best = p.q[s * A];
        for (std::size_t a = 1; a < A; ++a) {
            best = p.q[s * A + a] > best ? p.q[s * A + a] : best;
        }
        if (best != p.values[s]) {
            return learning::StopRule::Span;
        }
    }
    return learning::StopRule::MaxNorm;
}

} // namespace dodge::persist
