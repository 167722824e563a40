// Acting on a level's last solve (level_policy.hpp).
#include "dodge/agent/level_policy.hpp"

#include <algorithm>
#include <cmath>

namespace dodge::agent {

LevelPolicy::LevelPolicy(const AgentConfig& config,
                         RecordRule rule,
                         int actions,
                         const LevelRecorder& recorder)
    : config_(&config), rule_(rule), actions_(actions), recorder_(&recorder) {}

bool LevelPolicy::confident(int s) const {
    return solved_ && solved_->visits.row(s).sum() >= config_->confidence;
}

core::Dir LevelPolicy::act(int s, bool fallback) const {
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

std::array<double, kOptionActions> LevelPolicy::actionDistribution(int s, int previous) const {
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
    const auto A = static_cast<std::size_t>(actions_);
    std::array<double, kOptionActions> prior{};
    std::copy_n(spec.prior.data() + su * A, A, prior.begin());
    const double beta =
        config_->policyKind() == PolicyKind::Soft ? config_->imitationWeight() : 0.0;
    if (config_->persistence && previous >= 0 && previous < kHold && rule_ == RecordRule::Option &&
        beta > 0) {
        for (std::size_t a = 0; a < A; ++a) {
            prior[a] *= std::pow(
                recorder_->persistence(LevelRecorder::relation(previous, static_cast<int>(a))),
                beta);
        }
    }
    learning::actingDistribution({solved_->q.data() + su * A, A},
                                 {spec.allowed.data() + su * A, A},
                                 {prior.data(), A},
                                 spec.valueLoss,
                                 {out.data(), A});
    return out;
}

int LevelPolicy::chooseAction(int s, bool fallback, core::Rng& rng, int previous) const {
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
    for (int a = 0; a < actions_; ++a) {
        if (p[static_cast<std::size_t>(a)] > 0) {
            ++support;
            only = a;
        }
    }
    if (support <= 1) {
        return only;
    }
    double u = rng.uniform();
    for (int a = 0; a < actions_; ++a) {
        u -= p[static_cast<std::size_t>(a)];
        if (u < 0) {
            return a;
        }
    }
    return only; // rounding: the last action with mass
}

} // namespace dodge::agent
