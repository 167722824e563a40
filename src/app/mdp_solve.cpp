/** @file `dodgeball mdp solve`: file in, values and policy out. */
#include "dodge/app/mdp_solve.hpp"

#include "dodge/learning/laplace_model.hpp"
#include "dodge/learning/mdp_file.hpp"
#include "dodge/learning/value_iteration.hpp"

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fmt/format.h>
#include <ostream>
#include <string>
#include <utility>

namespace dodge::app {

namespace {

constexpr const char* kPrefix = "dodgeball mdp solve: ";

/** Reads a whole file (or stdin for "-"); on failure returns false with the OS reason. */
bool readAll(const std::string& path, std::string& text, std::string& reason) {
    const bool isStdin = path == "-";
    std::FILE* f = isStdin ? stdin : std::fopen(path.c_str(), "rb");
    if (f == nullptr) {
        reason = std::strerror(errno);
        return false;
    }
    char buf[1 << 16];
    std::size_t n = 0;
    while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) {
        text.append(buf, n);
    }
    const bool failed = std::ferror(f) != 0;
    const int savedErrno = errno;
    if (!isStdin) {
        std::fclose(f);
    }
    if (failed) {
        reason = std::strerror(savedErrno);
        return false;
    }
    return true;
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

    std::string text;
    std::string reason;
    if (!readAll(options.file, text, reason)) {
        err << kPrefix << shown << ": " << reason << '\n';
        return 2;
    }
    learning::MdpParseResult parsed = learning::parseMdp(std::string_view(text));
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
    return 0;
}

} // namespace dodge::app
