/** @file ValueIteration: Jacobi sweeps over the CSR model. */
#include "dodge/learning/value_iteration.hpp"

#include "learning/csr_kernel.hpp"
#include "learning/jacobi_engine.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <utility>

namespace dodge::learning {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
} // namespace

ValueIteration::ValueIteration(LaplaceModel model, Rewards R, ValueIterationSettings settings)
    : model_(std::move(model)), R_(std::move(R)), settings_(settings), residual_(kInf) {
    assert(settings_.gamma > 0.0 && settings_.gamma <= 1.0);
    assert(settings_.epsilon > 0.0);
    assert(static_cast<std::size_t>(R_.rows()) == model_.stateCount());
    assert(static_cast<std::size_t>(R_.cols()) == model_.actionCount());
    reset();
}

void ValueIteration::reset() {
    setValues(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(model_.stateCount())));
}

void ValueIteration::setValues(const Eigen::VectorXd& V) {
    assert(static_cast<std::size_t>(V.size()) == model_.stateCount());
    V_ = V;
    next_.resize(V_.size());
    Q_.setZero(R_.rows(), R_.cols());
    policy_.assign(model_.stateCount(), 0);
    sweeps_ = 0;
    residual_ = kInf;
    diverged_ = false;
    history_.clear();
}

double valueBound(double epsilon, double gamma) {
    return gamma >= 1.0 ? kInf : 2.0 * epsilon * gamma / (1.0 - gamma);
}

double spanThreshold(double epsilon, double gamma) {
    return epsilon * (1.0 - gamma) / gamma;
}

double stopThreshold(StopRule rule, double epsilon, double gamma) {
    return rule == StopRule::Span ? spanThreshold(epsilon, gamma) : epsilon;
}

double stopBound(StopRule rule, double epsilon, double gamma) {
    return rule == StopRule::Span ? epsilon : valueBound(epsilon, gamma);
}

double ValueIteration::bound() const {
    return valueBound(settings_.epsilon, settings_.gamma);
}

bool ValueIteration::step() {
    const std::size_t S = model_.stateCount();
    const std::size_t A = model_.actionCount();
    const double* v = V_.data();
    double* q = Q_.data();
    double* out = next_.data();
    // Two passes: every Q first (a branch-free stream over the CSR arrays), then max and argmax.
    detail::backupAll(model_, R_, settings_.gamma, v, q);
    double residual = 0.0;
    for (std::size_t s = 0; s < S; ++s) {
        const double* qs = q + s * A;
        double best = qs[0];
        std::size_t bestA = 0;
        for (std::size_t a = 1; a < A; ++a) {
            const bool better = qs[a] > best; // strict: ties keep the lowest index
            best = better ? qs[a] : best;
            bestA = better ? a : bestA;
        }
        out[s] = best;
        policy_[s] = bestA;
        residual = std::max(residual, std::abs(best - v[s]));
    }
    V_.swap(next_);
    ++sweeps_;
    residual_ = residual;
    history_.push_back(residual);
    diverged_ = !V_.allFinite();
    return converged();
}

bool ValueIteration::solve() {
    if (converged() || sweeps_ >= settings_.maxSweeps) {
        return converged();
    }
    // The same sweeps as step(), bit for bit, through the engine that skips the Q of actions
    // proven not to be the max; the last sweep's full Q (and its argmax) is computed once at the
    // end from V_{t-1}, which the swap leaves in next_.
    detail::JacobiEngine engine(model_, R_, settings_.gamma);
    while (!converged() && sweeps_ < settings_.maxSweeps) {
        const detail::JacobiEngine::Sweep sw = engine.sweep(V_.data(), next_.data());
        V_.swap(next_);
        ++sweeps_;
        residual_ = sw.residual();
        history_.push_back(residual_);
        if (!(residual_ >= 0.0 && residual_ < kInf) && !V_.allFinite()) {
            break; // inf or NaN reached V (a NaN makes the residual -inf or NaN)
        }
    }
    diverged_ = !V_.allFinite();
    detail::backupAll(model_, R_, settings_.gamma, next_.data(), Q_.data());
    policy_ = greedyPolicy(Q_);
    return converged();
}

} // namespace dodge::learning
