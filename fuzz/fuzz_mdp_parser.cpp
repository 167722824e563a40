// libFuzzer target: learning::parseMdp, the writer's round trip, and a few solver sweeps.
#include "dodge/learning/laplace_model.hpp"
#include "dodge/learning/mdp_file.hpp"
#include "dodge/learning/value_iteration.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* bytes, std::size_t size) {
    using namespace dodge::learning;
    const std::string_view text(reinterpret_cast<const char*>(bytes), size);
    const MdpParseResult parsed = parseMdp(text);
    if (!parsed.ok()) {
        if (parsed.line == 0 || parsed.error.rfind("line ", 0) != 0) {
            __builtin_trap(); // errors name their line
        }
        return 0;
    }
    const MdpFile& m = parsed.mdp;
    if (m.rewards.rows() != static_cast<Eigen::Index>(m.states) ||
        m.rewards.cols() != static_cast<Eigen::Index>(m.actions)) {
        __builtin_trap();
    }
    // Keep each input cheap: the parser itself allows up to 2^26 state-actions.
    if (m.states * m.actions > 4096) {
        return 0;
    }
    const double gamma = m.gamma.value_or(MdpFile::kDefaultGamma);
    const double alpha = m.alpha.value_or(MdpFile::kDefaultAlpha);
    const double epsilon = m.epsilon.value_or(MdpFile::kDefaultEpsilon);
    // The writer's output parses back to the same model.
    std::ostringstream out;
    writeMdp(out, m.states, m.actions, gamma, alpha, epsilon, m.counts, m.rewards);
    const MdpParseResult again = parseMdp(out.str());
    if (!again.ok() || again.mdp.counts.size() != m.counts.size() ||
        again.mdp.rewards != m.rewards || again.mdp.gamma != gamma) {
        __builtin_trap();
    }
    for (std::size_t i = 0; i < m.counts.size(); ++i) {
        const TransitionCount& a = m.counts[i];
        const TransitionCount& b = again.mdp.counts[i];
        if (a.s != b.s || a.a != b.a || a.s1 != b.s1 || a.n != b.n) {
            __builtin_trap();
        }
    }
    // The model it describes is a probability distribution, and a few sweeps stay finite.
    const LaplaceModel model(m.states, m.actions, m.counts, alpha);
    ValueIterationSettings settings;
    settings.gamma = gamma;
    settings.epsilon = epsilon;
    settings.maxSweeps = 8;
    ValueIteration vi(model, m.rewards, settings);
    vi.solve();
    // With moderate numbers the values stay finite. (Rewards near DBL_MAX overflow V to inf and
    // then NaN: the format allows any finite number, so that is not treated as a finding.)
    bool moderate = m.rewards.cwiseAbs().maxCoeff() <= 1e100 && alpha <= 1e100;
    for (const TransitionCount& c : m.counts) {
        moderate = moderate && c.n <= 1e100;
    }
    for (Eigen::Index s = 0; moderate && s < vi.values().size(); ++s) {
        if (!std::isfinite(vi.values()[s])) {
            __builtin_trap();
        }
    }
    return 0;
}
