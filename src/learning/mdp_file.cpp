/** @file The `dodgeball-mdp 1` parser and writer (std::from_chars / std::to_chars, no locale). */
#include "dodge/learning/mdp_file.hpp"

#include "dodge/core/budget.hpp"
#include "dodge/core/limits.hpp"
#include "dodge/learning/experience.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <istream>
#include <iterator>
#include <ostream>
#include <system_error>

namespace dodge::learning {

namespace {

constexpr std::string_view kMagic = "dodgeball-mdp";
constexpr std::string_view kVersion = "1";
constexpr std::size_t kMaxTokens = 6;

/** The whitespace-separated fields of one line, comment stripped; `count` may exceed storage. */
struct Fields {
    std::array<std::string_view, kMaxTokens> tok{};
    std::size_t count = 0;
    std::string_view operator[](std::size_t i) const { return tok[i]; }
};

bool isSpace(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

Fields split(std::string_view line) {
    Fields f;
    if (const std::size_t hash = line.find('#'); hash != std::string_view::npos) {
        line = line.substr(0, hash);
    }
    std::size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && isSpace(line[i])) {
            ++i;
        }
        if (i == line.size()) {
            break;
        }
        const std::size_t start = i;
        while (i < line.size() && !isSpace(line[i])) {
            ++i;
        }
        if (f.count < kMaxTokens) {
            f.tok[f.count] = line.substr(start, i - start);
        }
        ++f.count;
    }
    return f;
}

std::string quoted(std::string_view s) {
    std::string out = "\"";
    out += s;
    out += '"';
    return out;
}

/** Parser state for one file; each check returns false after setting the error. */
class Parser {
public:
    explicit Parser(std::uint64_t maxBytes) : maxBytes_(maxBytes) {}
    MdpParseResult run(std::string_view text);

private:
    bool fail(std::string message) {
        result_.error = "line " + std::to_string(line_) + ": " + message;
        result_.line = line_;
        return false;
    }
    bool parseLine(const Fields& f);
    bool expectFields(const Fields& f, std::size_t n, std::string_view usage);
    bool parseSize(std::string_view key, std::string_view tok, std::size_t& out);
    bool parseIndex(std::string_view key,
                    std::string_view what,
                    std::string_view tok,
                    std::size_t limit,
                    std::size_t& out);
    bool
    parseNumber(std::string_view key, std::string_view what, std::string_view tok, double& out);
    bool parseSetting(const Fields& f, std::optional<double>& slot, std::size_t& seenLine);
    bool needDimensions(std::string_view key);

    /** Estimated bytes of the parsed file and the model built from it, with `counts` counts. */
    std::uint64_t estimate(std::uint64_t counts) const {
        return static_cast<std::uint64_t>(mdp_.states) * mdp_.actions * core::kBytesPerMdpPair +
               counts * core::kBytesPerMdpCount;
    }
    bool overBudget(std::string_view key, std::uint64_t need) {
        return fail(std::string(key) + ": the model needs about " + std::to_string(need >> 20) +
                    " MiB (" + std::to_string(mdp_.states) + " states x " +
                    std::to_string(mdp_.actions) + " actions, " +
                    std::to_string(mdp_.counts.size()) + " counts), over the memory budget of " +
                    std::to_string(maxBytes_ >> 20) + " MiB (raise it with --max-memory)");
    }

    std::uint64_t maxBytes_;
    MdpParseResult result_;
    MdpFile& mdp_ = result_.mdp;
    std::size_t line_ = 0;
    bool header_ = false;
    std::size_t statesLine_ = 0;
    std::size_t actionsLine_ = 0;
    std::size_t gammaLine_ = 0;
    std::size_t alphaLine_ = 0;
    std::size_t epsilonLine_ = 0;
    bool dataSeen_ = false;
    std::vector<std::uint32_t> rewardLine_; // per (s, a): the line of its reward, 0 if none
};

MdpParseResult Parser::run(std::string_view text) {
    std::size_t pos = 0;
    while (pos < text.size()) {
        std::size_t end = text.find('\n', pos);
        if (end == std::string_view::npos) {
            end = text.size();
        }
        ++line_;
        const Fields f = split(text.substr(pos, end - pos));
        pos = end + 1;
        if (f.count == 0) {
            continue;
        }
        if (!parseLine(f)) {
            return std::move(result_);
        }
    }
    line_ = std::max<std::size_t>(line_, 1);
    if (!header_) {
        fail("expected header \"dodgeball-mdp 1\", got end of file");
    } else if (statesLine_ == 0) {
        fail("missing \"states S\" line");
    } else if (actionsLine_ == 0) {
        fail("missing \"actions A\" line");
    } else if (mdp_.rewards.size() == 0) {
        mdp_.rewards.setZero(static_cast<Eigen::Index>(mdp_.states),
                             static_cast<Eigen::Index>(mdp_.actions));
    }
    return std::move(result_);
}

bool Parser::parseLine(const Fields& f) {
    const std::string_view key = f[0];
    if (!header_) {
        if (key == kMagic && f.count == 2 && f[1] != kVersion) {
            return fail("unsupported version " + quoted(f[1]) + ", expected \"dodgeball-mdp 1\"");
        }
        if (key != kMagic || f.count != 2) {
            return fail("expected header \"dodgeball-mdp 1\", got " + quoted(key));
        }
        header_ = true;
        return true;
    }
    if (key == kMagic) {
        return fail("duplicate header \"dodgeball-mdp\"");
    }
    if (key == "states" || key == "actions") {
        const bool isStates = key == "states";
        std::size_t& seen = isStates ? statesLine_ : actionsLine_;
        if (seen != 0) {
            return fail("duplicate " + quoted(key) + " (first on line " + std::to_string(seen) +
                        ")");
        }
        if (dataSeen_) {
            return fail(quoted(key) + " must come before any count or reward line");
        }
        if (!expectFields(f, 2, isStates ? "states S" : "actions A")) {
            return false;
        }
        std::size_t n = 0;
        if (!parseSize(key, f[1], n)) {
            return false;
        }
        (isStates ? mdp_.states : mdp_.actions) = n;
        seen = line_;
        if (statesLine_ != 0 && actionsLine_ != 0 &&
            mdp_.states > MdpFile::kMaxStateActions / mdp_.actions) {
            return fail(std::string(key) + ": states x actions = " + std::to_string(mdp_.states) +
                        " x " + std::to_string(mdp_.actions) + " exceeds the limit of " +
                        std::to_string(MdpFile::kMaxStateActions));
        }
        // Checked before the S x A reward table (first count or reward line) is allocated.
        if (statesLine_ != 0 && actionsLine_ != 0 && estimate(0) > maxBytes_) {
            return overBudget(key, estimate(0));
        }
        return true;
    }
    if (key == "gamma") {
        return parseSetting(f, mdp_.gamma, gammaLine_);
    }
    if (key == "alpha") {
        return parseSetting(f, mdp_.alpha, alphaLine_);
    }
    if (key == "epsilon") {
        return parseSetting(f, mdp_.epsilon, epsilonLine_);
    }
    if (key == "count") {
        if (!needDimensions(key) || !expectFields(f, 5, "count s a s2 n")) {
            return false;
        }
        TransitionCount c;
        if (!parseIndex(key, "state", f[1], mdp_.states, c.s) ||
            !parseIndex(key, "action", f[2], mdp_.actions, c.a) ||
            !parseIndex(key, "next state", f[3], mdp_.states, c.s1) ||
            !parseNumber(key, "n", f[4], c.n)) {
            return false;
        }
        if (c.n < 0.0) {
            return fail("count: negative count " + std::string(f[4]) + ", expected n >= 0");
        }
        if (estimate(mdp_.counts.size() + 1) > maxBytes_) {
            return overBudget(key, estimate(mdp_.counts.size() + 1));
        }
        mdp_.counts.push_back(c);
        return true;
    }
    if (key == "reward") {
        if (!needDimensions(key) || !expectFields(f, 4, "reward s a r")) {
            return false;
        }
        std::size_t s = 0;
        std::size_t a = 0;
        double r = 0.0;
        if (!parseIndex(key, "state", f[1], mdp_.states, s) ||
            !parseIndex(key, "action", f[2], mdp_.actions, a) || !parseNumber(key, "r", f[3], r)) {
            return false;
        }
        std::uint32_t& first = rewardLine_[s * mdp_.actions + a];
        if (first != 0) {
            return fail("reward: duplicate reward for state " + std::to_string(s) + " action " +
                        std::to_string(a) + " (first on line " + std::to_string(first) + ")");
        }
        first = static_cast<std::uint32_t>(std::min<std::size_t>(line_, UINT32_MAX));
        mdp_.rewards(static_cast<Eigen::Index>(s), static_cast<Eigen::Index>(a)) = r;
        return true;
    }
    return fail("unknown keyword " + quoted(key) +
                ", expected states, actions, gamma, alpha, epsilon, count or reward");
}

bool Parser::needDimensions(std::string_view key) {
    if (statesLine_ == 0 || actionsLine_ == 0) {
        return fail(std::string(key) + ": \"states\" and \"actions\" must come first");
    }
    if (!dataSeen_) {
        dataSeen_ = true;
        mdp_.rewards.setZero(static_cast<Eigen::Index>(mdp_.states),
                             static_cast<Eigen::Index>(mdp_.actions));
        rewardLine_.assign(mdp_.states * mdp_.actions, 0);
    }
    return true;
}

bool Parser::expectFields(const Fields& f, std::size_t n, std::string_view usage) {
    if (f.count == n) {
        return true;
    }
    return fail(std::string(f[0]) + ": expected " + std::to_string(n - 1) + " value" +
                (n == 2 ? "" : "s") + " \"" + std::string(usage) + "\", got " +
                std::to_string(f.count - 1));
}

bool Parser::parseSize(std::string_view key, std::string_view tok, std::size_t& out) {
    std::uint64_t v = 0;
    const auto res = std::from_chars(tok.data(), tok.data() + tok.size(), v);
    if (res.ec == std::errc::result_out_of_range ||
        (res.ec == std::errc() && res.ptr == tok.data() + tok.size() &&
         (v == 0 || v > MdpFile::kMaxStateActions))) {
        return fail(std::string(key) + ": " + std::string(tok) + " out of range [1, " +
                    std::to_string(MdpFile::kMaxStateActions) + "]");
    }
    if (res.ec != std::errc() || res.ptr != tok.data() + tok.size()) {
        return fail(std::string(key) + ": expected a positive integer, got " + quoted(tok));
    }
    out = static_cast<std::size_t>(v);
    return true;
}

bool Parser::parseIndex(std::string_view key,
                        std::string_view what,
                        std::string_view tok,
                        std::size_t limit,
                        std::size_t& out) {
    std::int64_t v = 0;
    const auto res = std::from_chars(tok.data(), tok.data() + tok.size(), v);
    const bool whole = res.ptr == tok.data() + tok.size();
    if ((res.ec == std::errc::result_out_of_range && whole) ||
        (res.ec == std::errc() && whole && (v < 0 || static_cast<std::uint64_t>(v) >= limit))) {
        return fail(std::string(key) + ": " + std::string(what) + " " + std::string(tok) +
                    " out of range [0, " + std::to_string(limit) + ")");
    }
    if (res.ec != std::errc() || !whole) {
        return fail(std::string(key) + ": " + std::string(what) + ": expected an integer, got " +
                    quoted(tok));
    }
    out = static_cast<std::size_t>(v);
    return true;
}

bool Parser::parseNumber(std::string_view key,
                         std::string_view what,
                         std::string_view tok,
                         double& out) {
    double v = 0.0;
    const auto res = std::from_chars(tok.data(), tok.data() + tok.size(), v);
    if (res.ptr != tok.data() + tok.size() ||
        (res.ec != std::errc() && res.ec != std::errc::result_out_of_range)) {
        return fail(std::string(key) + ": " + std::string(what) + ": expected a number, got " +
                    quoted(tok));
    }
    if (res.ec == std::errc::result_out_of_range || !std::isfinite(v)) {
        return fail(std::string(key) + ": " + std::string(what) +
                    ": expected a finite number, got " + quoted(tok));
    }
    out = v;
    return true;
}

bool Parser::parseSetting(const Fields& f, std::optional<double>& slot, std::size_t& seenLine) {
    const std::string key(f[0]);
    if (seenLine != 0) {
        return fail("duplicate " + quoted(key) + " (first on line " + std::to_string(seenLine) +
                    ")");
    }
    if (!expectFields(f, 2, key + (key == "gamma" ? " g" : key == "alpha" ? " a" : " e"))) {
        return false;
    }
    double v = 0.0;
    if (!parseNumber(key, "value", f[1], v)) {
        return false;
    }
    if (key == "gamma" && !(v > 0.0 && v <= 1.0)) {
        return fail("gamma: " + std::string(f[1]) + " out of range (0, 1]");
    }
    if (key == "alpha" && !(v >= 0.0)) {
        return fail("alpha: " + std::string(f[1]) + " out of range, expected alpha >= 0");
    }
    if (key == "epsilon" && !(v > 0.0)) {
        return fail("epsilon: " + std::string(f[1]) + " out of range, expected epsilon > 0");
    }
    slot = v;
    seenLine = line_;
    return true;
}

void appendNumber(std::string& out, double x) {
    std::array<char, 64> buf{};
    const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), x);
    out.append(buf.data(), res.ptr);
}

void appendIndex(std::string& out, std::size_t x) {
    std::array<char, 24> buf{};
    const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), x);
    out.append(buf.data(), res.ptr);
}

template <typename ForEachCount>
void writeImpl(std::ostream& out,
               std::size_t S,
               std::size_t A,
               double gamma,
               double alpha,
               double epsilon,
               ForEachCount forEachCount,
               const Rewards& R) {
    std::string text = "dodgeball-mdp 1\nstates ";
    appendIndex(text, S);
    text += "\nactions ";
    appendIndex(text, A);
    text += "\ngamma ";
    appendNumber(text, gamma);
    text += "\nalpha ";
    appendNumber(text, alpha);
    text += "\nepsilon ";
    appendNumber(text, epsilon);
    text += '\n';
    forEachCount([&text](std::size_t s, std::size_t a, std::size_t s1, double n) {
        text += "count ";
        appendIndex(text, s);
        text += ' ';
        appendIndex(text, a);
        text += ' ';
        appendIndex(text, s1);
        text += ' ';
        appendNumber(text, n);
        text += '\n';
    });
    for (Eigen::Index s = 0; s < R.rows(); ++s) {
        for (Eigen::Index a = 0; a < R.cols(); ++a) {
            if (R(s, a) != 0.0) {
                text += "reward ";
                appendIndex(text, static_cast<std::size_t>(s));
                text += ' ';
                appendIndex(text, static_cast<std::size_t>(a));
                text += ' ';
                appendNumber(text, R(s, a));
                text += '\n';
            }
        }
    }
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
}

} // namespace

MdpParseResult parseMdp(std::string_view text, std::uint64_t maxBytes) {
    return Parser(maxBytes).run(text);
}

MdpParseResult parseMdp(std::istream& in) {
    const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    if (in.bad()) {
        MdpParseResult r;
        r.error = "line 1: read error";
        r.line = 1;
        return r;
    }
    return parseMdp(std::string_view(text), UINT64_MAX);
}

void writeMdp(std::ostream& out,
              std::size_t S,
              std::size_t A,
              double gamma,
              double alpha,
              double epsilon,
              std::span<const TransitionCount> counts,
              const Rewards& R) {
    writeImpl(
        out,
        S,
        A,
        gamma,
        alpha,
        epsilon,
        [counts](auto&& emit) {
            for (const TransitionCount& c : counts) {
                emit(c.s, c.a, c.s1, c.n);
            }
        },
        R);
}

void writeMdp(std::ostream& out,
              std::size_t S,
              std::size_t A,
              double gamma,
              double alpha,
              double epsilon,
              const Experience& counts,
              const Rewards& R) {
    assert(counts.stateCount() == S && counts.actionCount() == A);
    writeImpl(
        out,
        S,
        A,
        gamma,
        alpha,
        epsilon,
        [&counts, S, A](auto&& emit) {
            for (std::size_t s = 0; s < S; ++s) {
                for (std::size_t a = 0; a < A; ++a) {
                    for (const Experience::Successor x : counts.successors(s, a)) {
                        emit(s, a, x.s1, x.count);
                    }
                }
            }
        },
        R);
}

} // namespace dodge::learning
