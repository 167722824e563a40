// Exact visit-weighted KL between the model now and at the last solve.
#include "dodge/learning/model_divergence.hpp"

#include "dodge/learning/laplace_model.hpp"

#include <cmath>

namespace dodge::learning {

ModelDivergence::ModelDivergence(std::size_t S, std::size_t A) : S_(S), A_(A), changed_(S, A) {}

void ModelDivergence::beforeApply(const Experience& e, const JournalEntry& entry) {
    if (!changed_.note(entry)) {
        return;
    }
    const std::size_t s = entry.s;
    const std::size_t a = entry.a;
    Saved saved;
    saved.first = static_cast<std::uint32_t>(oldSucc_.size());
    for (const auto succ : e.successors(s, a)) {
        oldSucc_.push_back(succ);
    }
    saved.count = static_cast<std::uint32_t>(oldSucc_.size() - saved.first);
    saved.visits = e.visits(s, a);
    saved_.push_back(saved);
}

double ModelDivergence::divergence(const Experience& e, double alpha) const {
    const double S = static_cast<double>(S_);
    const double a0 = alpha > 0 ? alpha : defaultAlpha(S_);
    const double total = static_cast<double>(e.recordCount());
    if (total <= 0) {
        return 0.0;
    }
    double D = 0;
    const std::span<const std::uint32_t> rows = changed_.rows();
    for (std::size_t j = 0; j < rows.size(); ++j) {
        const Saved& saved = saved_[j];
        const std::size_t s = rows[j] / A_;
        const std::size_t a = rows[j] % A_;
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
    changed_.clear();
    saved_.clear();
    oldSucc_.clear();
}

} // namespace dodge::learning
