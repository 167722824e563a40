/** @file `dodgeball mdp solve`: file in, values and policy out. */
#include "dodge/app/mdp_solve.hpp"

#include "dodge/app/budget.hpp"
#include "dodge/core/budget.hpp"
#include "dodge/core/limits.hpp"
#include "dodge/learning/laplace_model.hpp"
#include "dodge/learning/mdp_file.hpp"
#include "dodge/learning/value_iteration.hpp"
#include "dodge/persist/atomic_file.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fmt/format.h>
#include <ostream>
#include <string>
#include <utility>

namespace dodge::app {

namespace {

constexpr const char* kPrefix = "dodgeball mdp solve: ";

/**
 * Sweeps value iteration can take: V starts at 0 and every sweep shrinks the max change by gamma,
 * so sweep t changes V by at most gamma^(t-1) * max|R|; it stops once that is <= epsilon (plus two
 * for rounding), and never after maxSweeps. At gamma = 1 only maxSweeps bounds it.
 */
std::uint64_t sweepsBound(double gamma, double epsilon, double maxReward, std::uint64_t maxSweeps) {
    if (!(maxReward > epsilon)) {
        return std::min<std::uint64_t>(2, maxSweeps);
    }
    if (gamma >= 1.0) {
        return maxSweeps;
    }
    const double t = 1.0 + std::log(epsilon / maxReward) / std::log(gamma) + 2.0;
    if (!(t < static_cast<double>(maxSweeps))) {
        return maxSweeps;
    }
    return static_cast<std::uint64_t>(std::ceil(t));
}

/** Checks one flag against the file format's range; empty string when fine. */
std::string checkFlag(const char* name, const std::optional<double>& v) {
    if (!v) {
        return {};
    }
    const double x = *v;
    const std::string name_s(name);
    if (!std::isfinite(x)) {
        return fmt::format("--{} {}: expected a finite number", name, x);
    }
    if (name_s == "gamma" && !(x > 0.0 && x <= 1.0)) {
        return fmt::format("--gamma {} out of range (0, 1]", x);
    }
    if (name_s == "alpha" && !(x >= 0.0)) {
        return fmt::format("--alpha {} out of range, expected alpha >= 0", x);
    }
    if (name_s == "epsilon" && !(x > 0.0)) {
        return fmt::format("--epsilon {} out of range, expected epsilon > 0", x);
    }
    return {};
}

} // namespace

int runMdpSolve(const MdpSolveOptions& options, std::ostream& out, std::ostream& err) {
    const std::string shown = options.file == "-" ? "<stdin>" : options.file;
    for (const auto& [name, value] : {std::pair{"gamma", options.gamma},
                                      std::pair{"epsilon", options.epsilon},
                                      std::pair{"alpha", options.alpha}}) {
        if (std::string problem = checkFlag(name, value); !problem.empty()) {
            err << kPrefix << problem << '\n';
            return 2;
        }
    }
    if (options.maxSweeps < 0) {
        err << kPrefix << "--max-sweeps " << options.maxSweeps << " out of range, expected >= 0\n";
        return 2;
    }

    // Bounded read: a regular file or stdin, at most what the memory budget allows.
    const std::uint64_t limit = inputByteLimit(core::kBytesPerMdpFileByte);
    persist::ReadResult read = persist::readInput(options.file, limit);
    if (read.status == persist::ReadResult::Status::TooLarge) {
        err << kPrefix << shown << ": larger than " << formatBytes(limit)
            << ", the most a model file may be under the memory budget of "
            << formatBytes(core::budget().memoryBytes) << " (raise it with --max-memory)\n";
        return 2;
    }
    if (read.status != persist::ReadResult::Status::Ok) {
        err << kPrefix << shown << ": " << read.error << '\n';
        return read.ioFailure ? 1 : 2; // a read that failed mid-file is an I/O error
    }
    const std::string text = std::move(read.bytes);
    learning::MdpParseResult parsed =
        learning::parseMdp(std::string_view(text), core::budget().memoryBytes);
    if (!parsed.ok()) {
        err << kPrefix << shown << ": " << parsed.error << '\n';
        return 2;
    }
    learning::MdpFile& mdp = parsed.mdp;
    learning::ValueIterationSettings settings;
    settings.gamma = options.gamma.value_or(mdp.gamma.value_or(learning::MdpFile::kDefaultGamma));
    settings.epsilon =
        options.epsilon.value_or(mdp.epsilon.value_or(learning::MdpFile::kDefaultEpsilon));
    settings.maxSweeps = static_cast<std::size_t>(options.maxSweeps);
    const double alpha =
        options.alpha.value_or(mdp.alpha.value_or(learning::MdpFile::kDefaultAlpha));

    // The work budget, estimated before solving: sweeps x (pairs + counts).
    const double maxReward = mdp.rewards.size() == 0 ? 0.0 : mdp.rewards.cwiseAbs().maxCoeff();
    const std::uint64_t sweeps =
        sweepsBound(settings.gamma, settings.epsilon, maxReward, settings.maxSweeps);
    const std::uint64_t perSweep =
        static_cast<std::uint64_t>(mdp.states) * mdp.actions + mdp.counts.size();
    const std::uint64_t work =
        perSweep > UINT64_MAX / std::max<std::uint64_t>(sweeps, 1) ? UINT64_MAX : sweeps * perSweep;
    if (work > core::budget().work) {
        err << kPrefix << shown << ": solving may take up to " << sweeps << " sweeps x " << perSweep
            << " entries = " << fmt::format("{:.3g}", static_cast<double>(work))
            << " updates (gamma " << settings.gamma << ", max |R| " << maxReward
            << "), over the work budget of "
            << fmt::format("{:.3g}", static_cast<double>(core::budget().work))
            << "; lower --max-sweeps, or raise the budget with --max-work\n";
        return 2;
    }

    const auto start = std::chrono::steady_clock::now();
    learning::ValueIteration vi(learning::LaplaceModel(mdp.states, mdp.actions, mdp.counts, alpha),
                                std::move(mdp.rewards),
                                settings);
    const bool converged = vi.solve();
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    if (vi.diverged()) {
        err << kPrefix << shown << ": the values overflowed to inf or NaN by sweep " << vi.sweeps()
            << ": the rewards are too large for gamma " << settings.gamma
            << " (|R| / (1 - gamma) must stay far below 1.8e308); no policy written\n";
        return 2;
    }

    std::string text_out;
    if (options.trace) {
        const std::vector<double>& history = vi.residualHistory();
        for (std::size_t t = 0; t < history.size(); ++t) {
            text_out += fmt::format("# sweep {} residual {:.9g}\n", t + 1, history[t]);
        }
    }
    const Eigen::VectorXd& V = vi.values();
    const learning::Policy& pi = vi.policy();
    for (std::size_t s = 0; s < mdp.states; ++s) {
        text_out += fmt::format("{} {:.9g} {}\n", s, V[static_cast<Eigen::Index>(s)], pi[s]);
    }
    text_out +=
        fmt::format("# sweeps {} residual {:.9g} bound {:.9g} time_ms {:.3f} converged {}\n",
                    vi.sweeps(),
                    vi.residual(),
                    vi.bound(),
                    ms,
                    converged ? "yes" : "no");
    out << text_out;
    out.flush();
    if (!out) {
        err << kPrefix << "cannot write the output: " << std::strerror(errno) << '\n';
        return 1;
    }
    return 0;
}

} // namespace dodge::app
