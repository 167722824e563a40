/** @file Soft value iteration, the IRL log-posterior with its adjoint gradient, and the fit. */
#include "dodge/learning/irl.hpp"

#include "dodge/learning/experience.hpp"
#include "dodge/learning/option_stats.hpp"

#include <LBFGSB.h>
#include <algorithm>
#include <cassert>
#include <cmath>
#include <exception>
#include <limits>

namespace dodge::learning {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/** The spec's dimensions checked, and its defaults read cheaply. */
struct View {
    std::size_t S;
    std::size_t A;
    const double* discount;
    const double* allowed;  // null: all
    const double* logPrior; // null: 0
    const double* follow;   // null: never read
    const std::uint8_t* decide;
    const Eigen::VectorXd* tau;

    View(const LaplaceModel& model, const SoftSpec& spec)
        : S(model.stateCount()), A(model.actionCount()), discount(spec.discount.data()),
          allowed(spec.allowed.size() ? spec.allowed.data() : nullptr),
          logPrior(spec.logPrior.size() ? spec.logPrior.data() : nullptr),
          follow(spec.follow.size() ? spec.follow.data() : nullptr),
          decide(spec.decide.empty() ? nullptr : spec.decide.data()), tau(&spec.tau) {
        [[maybe_unused]] const auto Si = static_cast<Eigen::Index>(S);
        [[maybe_unused]] const auto Ai = static_cast<Eigen::Index>(A);
        assert(spec.discount.rows() == Si && spec.discount.cols() == Ai);
        assert(!allowed || (spec.allowed.rows() == Si && spec.allowed.cols() == Ai));
        assert(!logPrior || (spec.logPrior.rows() == Si && spec.logPrior.cols() == Ai));
        assert(spec.decide.empty() || spec.decide.size() == S);
        assert(spec.decide.empty() || (spec.follow.rows() == Si && spec.follow.cols() == Ai));
        assert(spec.tau.size() == 1 || spec.tau.size() == Si);
    }
    bool decides(std::size_t s) const { return !decide || decide[s]; }
    bool ok(std::size_t r) const { return !allowed || allowed[r] > 0; }
    double lp(std::size_t r) const { return logPrior ? logPrior[r] : 0.0; }
    double t(std::size_t s) const {
        return tau->size() == 1 ? (*tau)[0] : (*tau)[static_cast<Eigen::Index>(s)];
    }
};

/** Q = R + D (T V) for every row. */
void backup(const LaplaceModel& model, const View& v, const double* R, const double* V, double* Q) {
    const std::uint32_t* rowStart = model.rowStart().data();
    const std::uint32_t* cols = model.cols().data();
    const double* w = model.weights().data();
    const double* base = model.base().data();
    double sumV = 0;
    for (std::size_t s = 0; s < v.S; ++s) {
        sumV += V[s];
    }
    for (std::size_t r = 0; r < v.S * v.A; ++r) {
        double acc = 0;
        for (std::uint32_t k = rowStart[r]; k < rowStart[r + 1]; ++k) {
            acc += w[k] * V[cols[k]];
        }
        Q[r] = R[r] + v.discount[r] * (acc + base[r] * sumV);
    }
}

/** V(s) of one state from its Q row; writes pi(.|s) when `pi` is not null. */
double stateValue(const View& v, std::size_t s, const double* q, double* pi) {
    const std::size_t A = v.A;
    const std::size_t r0 = s * A;
    if (!v.decides(s)) {
        double val = 0;
        for (std::size_t a = 0; a < A; ++a) {
            val += v.follow[r0 + a] * q[a];
            if (pi) {
                pi[a] = v.follow[r0 + a];
            }
        }
        return val;
    }
    const double tau = v.t(s);
    double z[8];
    assert(A <= 8);
    double zmax = -kInf;
    for (std::size_t a = 0; a < A; ++a) {
        z[a] = v.ok(r0 + a) ? q[a] / tau + v.lp(r0 + a) : -kInf;
        zmax = std::max(zmax, z[a]);
    }
    if (zmax == -kInf) {
        if (pi) {
            std::fill(pi, pi + A, 0.0);
        }
        return 0.0;
    }
    double sum = 0;
    for (std::size_t a = 0; a < A; ++a) {
        z[a] = z[a] == -kInf ? 0.0 : std::exp(z[a] - zmax);
        sum += z[a];
    }
    if (pi) {
        for (std::size_t a = 0; a < A; ++a) {
            pi[a] = z[a] / sum;
        }
    }
    return tau * (zmax + std::log(sum));
}

} // namespace

FeatureMatrix meanFeatures(const Experience& experience) {
    const std::size_t S = experience.stateCount();
    const std::size_t A = experience.actionCount();
    const std::size_t K = experience.featureCount();
    FeatureMatrix phi =
        FeatureMatrix::Zero(static_cast<Eigen::Index>(S * A), static_cast<Eigen::Index>(K));
    for (std::size_t s = 0; s < S; ++s) {
        for (std::size_t a = 0; a < A; ++a) {
            const double n = experience.visits(s, a);
            if (!(n > 0)) {
                continue;
            }
            for (std::size_t k = 0; k < K; ++k) {
                phi(static_cast<Eigen::Index>(s * A + a), static_cast<Eigen::Index>(k)) =
                    experience.featureSum(s, a, k) / n;
            }
        }
    }
    return phi;
}

FeatureMatrix optionFeatures(const OptionStats& options, double gamma) {
    const std::size_t S = options.stateCount();
    const std::size_t A = options.optionCount();
    const std::size_t K = options.featureCount();
    FeatureMatrix phi(static_cast<Eigen::Index>(S * A), static_cast<Eigen::Index>(K));
    for (std::size_t r = 0; r < S * A; ++r) {
        options.discountedFeatures(r / A, r % A, gamma, {phi.data() + r * K, K});
    }
    return phi;
}

Rewards linearRewards(const FeatureMatrix& phi, std::size_t A, const Eigen::VectorXd& w) {
    assert(A > 0 && phi.rows() % static_cast<Eigen::Index>(A) == 0 && phi.cols() == w.size());
    const Eigen::VectorXd flat = phi * w;
    Rewards R(phi.rows() / static_cast<Eigen::Index>(A), static_cast<Eigen::Index>(A));
    std::copy(flat.data(), flat.data() + flat.size(), R.data());
    return R;
}

SoftSpec uniformSoftSpec(std::size_t S, std::size_t A, double discount, double tau) {
    SoftSpec spec;
    spec.discount = StateActionMatrix::Constant(
        static_cast<Eigen::Index>(S), static_cast<Eigen::Index>(A), discount);
    spec.tau = Eigen::VectorXd::Constant(1, tau);
    return spec;
}

IrlPrior gaussianPrior(const Eigen::VectorXd& mean, double sigma) {
    IrlPrior p;
    p.mean = mean;
    p.sigma = Eigen::VectorXd::Constant(mean.size(), sigma);
    return p;
}

SoftSolution solveSoft(const LaplaceModel& model,
                       const Rewards& R,
                       const SoftSpec& spec,
                       const Eigen::VectorXd& warm,
                       SoftSettings settings) {
    const View v(model, spec);
    const auto Si = static_cast<Eigen::Index>(v.S);
    const auto Ai = static_cast<Eigen::Index>(v.A);
    assert(R.rows() == Si && R.cols() == Ai);
    SoftSolution sol;
    sol.values = warm.size() == Si ? warm : Eigen::VectorXd::Zero(Si);
    sol.q.resize(Si, Ai);
    sol.residual = kInf;
    Eigen::VectorXd next(Si);
    while (sol.sweeps < settings.maxSweeps) {
        backup(model, v, R.data(), sol.values.data(), sol.q.data());
        double res = 0;
        for (std::size_t s = 0; s < v.S; ++s) {
            const auto i = static_cast<Eigen::Index>(s);
            next[i] = stateValue(v, s, sol.q.data() + s * v.A, nullptr);
            res = std::max(res, std::abs(next[i] - sol.values[i]));
        }
        sol.values.swap(next);
        ++sol.sweeps;
        sol.residual = res;
        if (!(res <= settings.epsilon)) {
            if (!std::isfinite(res)) {
                break;
            }
            continue;
        }
        sol.converged = true;
        break;
    }
    // Q of the final V and the policy the likelihood is taken under.
    backup(model, v, R.data(), sol.values.data(), sol.q.data());
    sol.policy.resize(Si, Ai);
    for (std::size_t s = 0; s < v.S; ++s) {
        stateValue(v, s, sol.q.data() + s * v.A, sol.policy.data() + s * v.A);
    }
    return sol;
}

IrlEvaluation evaluateIrl(const LaplaceModel& model,
                          const FeatureMatrix& phi,
                          const SoftSpec& spec,
                          const StateActionMatrix& counts,
                          const IrlPrior& prior,
                          const Eigen::VectorXd& w,
                          const IrlWarmStart& warm,
                          SoftSettings settings) {
    const View v(model, spec);
    const std::size_t S = v.S;
    const std::size_t A = v.A;
    const std::size_t rows = S * A;
    const Eigen::Index K = w.size();
    assert(phi.rows() == static_cast<Eigen::Index>(rows) && phi.cols() == K);
    assert(counts.rows() == static_cast<Eigen::Index>(S) &&
           counts.cols() == static_cast<Eigen::Index>(A));
    assert(prior.mean.size() == K && prior.sigma.size() == K);

    IrlEvaluation ev;
    ev.solution = solveSoft(model, linearRewards(phi, A, w), spec, warm.values, settings);
    const SoftSolution& sol = ev.solution;
    const double* q = sol.q.data();
    const double* pi = sol.policy.data();
    const double* V = sol.values.data();
    const double* n = counts.data();

    // The likelihood, and the adjoint's source c = (n - n(s) pi) / tau over decide states.
    std::vector<double> c(rows, 0.0);
    double cNorm = 0;
    for (std::size_t s = 0; s < S; ++s) {
        if (!v.decides(s)) {
            continue;
        }
        const double tau = v.t(s);
        double ns = 0;
        for (std::size_t a = 0; a < A; ++a) {
            const std::size_t r = s * A + a;
            if (v.ok(r) && n[r] > 0) {
                ns += n[r];
                ev.logLikelihood += n[r] * ((q[r] - V[s]) / tau + v.lp(r));
            }
        }
        if (ns == 0) {
            continue;
        }
        for (std::size_t a = 0; a < A; ++a) {
            const std::size_t r = s * A + a;
            if (v.ok(r)) {
                c[r] = ((n[r] > 0 ? n[r] : 0.0) - ns * pi[r]) / tau;
                cNorm += std::abs(c[r]);
            }
        }
    }

    // The adjoint: x = c + Pi^T (D T)^T x, i.e. rho(s1) = sum_r x_r d_r T(s1 | r) and then
    // x(s1, a1) = c(s1, a1) + pi(a1 | s1) rho(s1). The L1 norm contracts by max d T <= gamma.
    const std::uint32_t* rowStart = model.rowStart().data();
    const std::uint32_t* cols = model.cols().data();
    const double* tw = model.weights().data();
    const double* base = model.base().data();
    std::vector<double> x = c;
    if (warm.adjoint.size() == static_cast<Eigen::Index>(rows)) {
        std::copy(warm.adjoint.data(), warm.adjoint.data() + rows, x.data());
    }
    std::vector<double> rho(S);
    const double tol = settings.epsilon * std::max(cNorm, 1e-300);
    if (cNorm > 0) {
        while (ev.adjointSweeps < settings.maxSweeps) {
            std::fill(rho.begin(), rho.end(), 0.0);
            double uniform = 0;
            for (std::size_t r = 0; r < rows; ++r) {
                const double xd = x[r] * v.discount[r];
                if (xd == 0) {
                    continue;
                }
                for (std::uint32_t k = rowStart[r]; k < rowStart[r + 1]; ++k) {
                    rho[cols[k]] += xd * tw[k];
                }
                uniform += xd * base[r];
            }
            double change = 0;
            for (std::size_t s = 0; s < S; ++s) {
                const double rs = rho[s] + uniform;
                for (std::size_t a = 0; a < A; ++a) {
                    const std::size_t r = s * A + a;
                    const double nx = c[r] + pi[r] * rs;
                    change += std::abs(nx - x[r]);
                    x[r] = nx;
                }
            }
            ++ev.adjointSweeps;
            if (change <= tol) {
                ev.adjointConverged = true;
                break;
            }
            if (!std::isfinite(change)) {
                break;
            }
        }
    } else {
        std::fill(x.begin(), x.end(), 0.0); // no data: x = 0 whatever the warm start
        ev.adjointConverged = true;
    }
    ev.adjoint = Eigen::Map<const Eigen::VectorXd>(x.data(), static_cast<Eigen::Index>(rows));
    ev.gradient = phi.transpose() * ev.adjoint;

    for (Eigen::Index k = 0; k < K; ++k) {
        const double sigma = prior.sigma[k];
        if (std::isfinite(sigma)) {
            const double d = w[k] - prior.mean[k];
            ev.logPrior -= d * d / (2 * sigma * sigma);
            ev.gradient[k] -= d / (sigma * sigma);
        }
    }
    return ev;
}

namespace {

/** The objective LBFGSpp minimises: -log posterior per observation, warm-starting each
 *  soft solve from the last, and remembering the best point seen. */
struct Objective {
    const LaplaceModel& model;
    const FeatureMatrix& phi;
    const SoftSpec& spec;
    const StateActionMatrix& counts;
    const IrlPrior& prior;
    SoftSettings soft;
    double scale;
    IrlWarmStart warm;
    int evaluations = 0;
    double bestF = kInf;
    Eigen::VectorXd bestW;
    IrlEvaluation best;

    double operator()(const Eigen::VectorXd& w, Eigen::VectorXd& grad) {
        IrlEvaluation ev = evaluateIrl(model, phi, spec, counts, prior, w, warm, soft);
        ++evaluations;
        const double f = -ev.objective() / scale;
        grad = -ev.gradient / scale;
        if (ev.solution.converged && ev.adjointConverged) {
            warm.values = ev.solution.values;
            warm.adjoint = ev.adjoint;
        }
        if (f < bestF) {
            bestF = f;
            bestW = w;
            best = std::move(ev);
        }
        return f;
    }
};

} // namespace

IrlResult fitIrl(const LaplaceModel& model,
                 const FeatureMatrix& phi,
                 const SoftSpec& spec,
                 const StateActionMatrix& counts,
                 const IrlPrior& prior,
                 IrlSettings settings,
                 const Eigen::VectorXd& start,
                 const IrlWarmStart& warm) {
    const Eigen::Index K = prior.mean.size();
    const Eigen::VectorXd lower =
        prior.lower.size() ? prior.lower : Eigen::VectorXd::Constant(K, -kInf);
    const Eigen::VectorXd upper =
        prior.upper.size() ? prior.upper : Eigen::VectorXd::Constant(K, kInf);
    assert(lower.size() == K && upper.size() == K);
    assert((prior.mean.array() >= lower.array()).all() &&
           (prior.mean.array() <= upper.array()).all());

    double total = 0;
    for (Eigen::Index i = 0; i < counts.size(); ++i) {
        total += std::max(counts.data()[i], 0.0);
    }
    Objective f{model,
                phi,
                spec,
                counts,
                prior,
                settings.soft,
                std::max(total, 1.0),
                warm,
                0,
                kInf,
                Eigen::VectorXd(),
                IrlEvaluation()};

    LBFGSpp::LBFGSBParam<double> param;
    param.m = settings.memory;
    param.epsilon = settings.gradientTolerance;
    param.epsilon_rel = 0;
    param.max_iterations = settings.maxIterations;
    // Stop once the objective's relative decrease over the last 3 iterations is negligible.
    param.past = 3;
    param.delta = 1e-12;
    LBFGSpp::LBFGSBSolver<double> solver(param);

    Eigen::VectorXd w = start.size() == K ? start : prior.mean;
    w = w.cwiseMax(lower).cwiseMin(upper);
    // The projected gradient (of the minimised -objective / scale) at the best point seen.
    const auto projected = [&] {
        const Eigen::VectorXd g = -f.best.gradient / f.scale;
        return ((f.bestW - g).cwiseMax(lower).cwiseMin(upper) - f.bestW).cwiseAbs().maxCoeff();
    };
    IrlResult result;
    // LBFGSpp's line search throws when it cannot make progress (near the optimum, where the
    // objective's rounding dominates, or on a bad curvature estimate): restart from the best
    // point with a fresh memory, a few times, and judge convergence by the projected gradient.
    for (int attempt = 0; attempt < 4; ++attempt) {
        double fx = 0;
        try {
            result.iterations += solver.minimize(f, w, fx, lower, upper);
            result.stopReason.clear();
        } catch (const std::exception& e) {
            result.stopReason = e.what();
        }
        result.projectedGradient = projected();
        const bool capped =
            settings.maxIterations > 0 && result.iterations >= settings.maxIterations;
        if (result.projectedGradient <= settings.gradientTolerance || capped ||
            result.stopReason.empty()) {
            break;
        }
        w = f.bestW;
    }
    result.converged = result.projectedGradient <= settings.gradientTolerance;
    result.weights = f.bestW;
    result.objective = f.best.objective();
    result.logLikelihood = f.best.logLikelihood;
    result.evaluations = f.evaluations;
    result.warm.values = f.best.solution.values;
    result.warm.adjoint = f.best.adjoint;
    result.solution = std::move(f.best.solution);
    return result;
}

Eigen::VectorXd evaluatePolicy(const LaplaceModel& model,
                               const Rewards& R,
                               const StateActionMatrix& discount,
                               const StateActionMatrix& policy,
                               SoftSettings settings) {
    SoftSpec spec;
    spec.discount = discount;
    spec.tau = Eigen::VectorXd::Ones(1);
    spec.decide.assign(model.stateCount(), 0);
    spec.follow = policy;
    return solveSoft(model, R, spec, Eigen::VectorXd(), settings).values;
}

} // namespace dodge::learning
