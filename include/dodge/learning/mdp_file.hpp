/** @file The `dodgeball-mdp 1` text format: an MDP as counts and rewards, parsed and written. */
#pragma once

#include "dodge/learning/rewards.hpp"
#include "dodge/learning/transition_count.hpp"

#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace dodge::learning {

class Experience;

/**
 * The contents of a model file:
 * ```
 * dodgeball-mdp 1
 * states S
 * actions A
 * gamma g          # optional: (0, 1], default 0.95
 * alpha a          # optional: >= 0, default 0
 * epsilon e        # optional: > 0, default 1e-6
 * count s a s2 n   # any number; n >= 0, fractional allowed; repeats add up
 * reward s a r     # at most one per (s, a); missing means 0
 * ```
 * `#` starts a comment to the end of the line; blank lines are allowed anywhere. The header is
 * the first non-blank line; states and actions come once each, before any count or reward.
 * Settings the file lacks stay empty, so the caller decides whether its flags override only
 * those or everything.
 */
struct MdpFile {
    static constexpr double kDefaultGamma = 0.95;
    static constexpr double kDefaultAlpha = 0.0;
    static constexpr double kDefaultEpsilon = 1e-6;
    /** Largest S * A accepted, so a typo cannot allocate gigabytes. */
    static constexpr std::size_t kMaxStateActions = std::size_t{1} << 26;

    std::size_t states = 0;
    std::size_t actions = 0;
    std::optional<double> gamma;
    std::optional<double> alpha;
    std::optional<double> epsilon;
    /** In file order, repeats not merged (LaplaceModel adds them up). */
    std::vector<TransitionCount> counts;
    /** S x A, 0 where the file has no reward line. */
    Rewards rewards;
};

/**
 * Either a parsed file or an error. Errors are returned, never thrown: `error` reads
 * "line N: <what was expected>", e.g. "line 7: count: state 1300 out of range [0, 1250)", and
 * `line` is N (1-based).
 */
struct [[nodiscard]] MdpParseResult {
    MdpFile mdp;
    std::string error;
    std::size_t line = 0;
    bool ok() const { return error.empty(); }
};

/**
 * Parse a whole file held in memory. O(length); no iostream per token. `maxBytes` is the memory
 * budget: once states and actions are known, and at each count, the estimated cost of the file
 * and of the model built from it (core::kBytesPerMdpPair per (s, a), core::kBytesPerMdpCount per
 * count) is checked against it before anything is allocated, and an error names both.
 */
MdpParseResult parseMdp(std::string_view text, std::uint64_t maxBytes = UINT64_MAX);
/** Read the stream to its end, then parse it. */
MdpParseResult parseMdp(std::istream& in);

/**
 * Write a file parseMdp() reads back exactly: shortest round-trip numbers (std::to_chars), every
 * setting present, one count line per stored (s, a, s1) including zero counts, one reward line per
 * nonzero R(s, a). Stream errors are left in the stream's state for the caller to check.
 */
void writeMdp(std::ostream& out,
              std::size_t S,
              std::size_t A,
              double gamma,
              double alpha,
              double epsilon,
              std::span<const TransitionCount> counts,
              const Rewards& R);
/** The same, with the counts of an experience (its true, decayed values). */
void writeMdp(std::ostream& out,
              std::size_t S,
              std::size_t A,
              double gamma,
              double alpha,
              double epsilon,
              const Experience& counts,
              const Rewards& R);

} // namespace dodge::learning
