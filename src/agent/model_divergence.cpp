// Exact visit-weighted KL between the model now and at the last solve.
#include "dodge/agent/model_divergence.hpp"

#include "dodge/learning/laplace_model.hpp"

#include <cmath>

namespace dodge::agent {

ModelDivergence::ModelDivergence(std::size_t S, std::size_t A) : S_(S), A_(A), slot_(S * A, -1) {}

void ModelDivergence::beforeRecord(const learning::Experience& e, std::size_t s, std::size_t a) {
    const std::size_t row = s * A_ + a;
    if (slot_[row] >= 0) {
        return;
    }
    slot_[row] = static_cast<std::int32_t>(changed_.size());
    Saved saved;
    saved.row = static_cast<std::uint32_t>(row);
    saved.first = static_cast<std::uint32_t>(oldSucc_.size());
    for (const auto succ : e.successors(s, a)) {
        oldSucc_.push_back(succ);
    }
    saved.count = static_cast<std::uint32_t>(oldSucc_.size() - saved.first);
    saved.visits = e.visits(s, a);
    changed_.push_back(saved);
}

double ModelDivergence::divergence(const learning::Experience& e, double alpha) const {
    const double S = static_cast<double>(S_);
    const double a0 = alpha > 0 ? alpha : learning::defaultAlpha(S_);
    const double total = static_cast<double>(e.recordCount());
    if (total <= 0) {
        return 0.0;
    }
    double D = 0;
    for (const Saved& saved : changed_) {
        const std::size_t s = saved.row / A_;
        const std::size_t a = saved.row % A_;
        const double nNow = e.visits(s, a);
        const double zNow = nNow + a0 * S;
        const double zThen = saved.visits + a0 * S;
        double kl = 0;
        std::size_t k = 0;
        for (const auto succ : e.successors(s, a)) {
            double old = 0;
            for (std::uint32_t i = 0; i < saved.count; ++i) {
                if (oldSucc_[saved.first + i].s1 == succ.s1) {
                    old = oldSucc_[saved.first + i].count;
                    break;
                }
            }
            const double p = (succ.count + a0) / zNow;
            const double q = (old + a0) / zThen;
            kl += p * std::log(p / q);
            ++k;
        }
        // Every successor observed in neither: p = a0 / zNow, q = a0 / zThen, (S - k) of them.
        kl += (S - static_cast<double>(k)) * (a0 / zNow) * std::log(zThen / zNow);
        D += nNow / total * kl;
    }
    return D;
}

void ModelDivergence::reset() {
    for (const Saved& saved : changed_) {
        slot_[saved.row] = -1;
    }
    changed_.clear();
    oldSucc_.clear();
}

} // namespace dodge::agent
