// The save format: little-endian writer, bounds-checked reader, header and checksums (zlib).
#include "dodge/persist/save_codec.hpp"

#include "dodge/agent/agent_settings.hpp"
#include "dodge/agent/mdp_level.hpp"
#include "dodge/core/budget.hpp"
#include "dodge/core/limits.hpp"
#include "dodge/core/settings.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <string>
#include <zlib.h>

namespace dodge::persist {

namespace {

constexpr std::size_t kMaxProgramBytes = 64;
/** deflate never expands more than about 1032:1, so a larger raw length is a lie. */
constexpr std::uint64_t kMaxInflateRatio = 1032;

// Stable codes, independent of the C++ enumerators' order.
constexpr std::uint8_t code(agent::StateKind k) {
    return k == agent::StateKind::Paper ? 0 : 1;
}
constexpr std::uint8_t code(agent::RecordRule r) {
    return r == agent::RecordRule::Tick ? 0 : r == agent::RecordRule::Change ? 1 : 2;
}
constexpr std::uint8_t code(agent::Source s) {
    return s == agent::Source::Own ? 0 : s == agent::Source::Human ? 1 : 2;
}

std::uint32_t crc(std::string_view bytes) {
    uLong c = crc32(0L, Z_NULL, 0);
    // crc32() takes a uInt length: feed at most 1 GiB at a time.
    while (!bytes.empty()) {
        const std::size_t n = std::min<std::size_t>(bytes.size(), std::size_t{1} << 30);
        c = crc32(c, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(n));
        bytes.remove_prefix(n);
    }
    return static_cast<std::uint32_t>(c);
}

class Writer {
public:
    explicit Writer(std::string& out) : out_(out) {}
    void u8(std::uint8_t v) { out_.push_back(static_cast<char>(v)); }
    void u16(std::uint16_t v) { le(v, 2); }
    void u32(std::uint32_t v) { le(v, 4); }
    void u64(std::uint64_t v) { le(v, 8); }
    void i32(std::int32_t v) { le(static_cast<std::uint32_t>(v), 4); }
    void i64(std::int64_t v) { le(static_cast<std::uint64_t>(v), 8); }
    void f64(double v) { le(std::bit_cast<std::uint64_t>(v), 8); }
    void boolean(bool v) { u8(v ? 1 : 0); }
    void size32(std::size_t v) { u32(static_cast<std::uint32_t>(v)); }
    void str(std::string_view s) {
        u16(static_cast<std::uint16_t>(s.size()));
        out_.append(s);
    }

private:
    void le(std::uint64_t v, int bytes) {
        for (int i = 0; i < bytes; ++i) {
            out_.push_back(static_cast<char>((v >> (8 * i)) & 0xffu));
        }
    }
    std::string& out_;
};

/** Thrown inside the decoder only; decodePayload() turns it into a DecodeResult. */
struct Bad {
    std::string what;
};

class Reader {
public:
    explicit Reader(std::string_view in) : in_(in) {}

    std::size_t left() const { return in_.size() - pos_; }
    std::size_t pos() const { return pos_; }

    std::uint8_t u8(const char* what) { return static_cast<std::uint8_t>(le(1, what)); }
    std::uint16_t u16(const char* what) { return static_cast<std::uint16_t>(le(2, what)); }
    std::uint32_t u32(const char* what) { return static_cast<std::uint32_t>(le(4, what)); }
    std::uint64_t u64(const char* what) { return le(8, what); }
    std::int32_t i32(const char* what) { return static_cast<std::int32_t>(u32(what)); }
    std::int64_t i64(const char* what) { return static_cast<std::int64_t>(u64(what)); }
    bool boolean(const char* what) {
        const std::uint8_t v = u8(what);
        if (v > 1) {
            fail(std::string(what) + ": " + std::to_string(v) + " is not a boolean");
        }
        return v == 1;
    }
    double finite(const char* what) {
        const double v = std::bit_cast<double>(u64(what));
        if (!std::isfinite(v)) {
            fail(std::string(what) + ": not a finite number");
        }
        return v;
    }
    double inRange(const char* what, double lo, double hi) {
        const double v = finite(what);
        if (!(v >= lo && v <= hi)) {
            fail(std::string(what) + ": " + num(v) + " out of range [" + num(lo) + ", " + num(hi) +
                 "]");
        }
        return v;
    }
    /** Finite and >= 0. */
    double nonNegative(const char* what) {
        const double v = finite(what);
        if (!(v >= 0.0)) {
            fail(std::string(what) + ": " + num(v) + " is negative");
        }
        return v;
    }
    /** Finite and > 0. */
    double positive(const char* what) {
        const double v = finite(what);
        if (!(v > 0.0)) {
            fail(std::string(what) + ": " + num(v) + " is not > 0");
        }
        return v;
    }
    std::int32_t intIn(const char* what, std::int64_t lo, std::int64_t hi) {
        const std::int32_t v = i32(what);
        if (v < lo || v > hi) {
            fail(std::string(what) + ": " + std::to_string(v) + " out of range [" +
                 std::to_string(lo) + ", " + std::to_string(hi) + "]");
        }
        return v;
    }
    /** A count of elements of at least `minBytes` each, checked against the bytes left. */
    std::size_t count(const char* what, std::size_t minBytes) {
        const std::uint32_t n = u32(what);
        if (static_cast<std::uint64_t>(n) * minBytes > left()) {
            fail(std::string(what) + ": " + std::to_string(n) + " entries do not fit in the " +
                 std::to_string(left()) + " bytes left");
        }
        return n;
    }
    /** `n` elements of `bytes` each must follow. */
    void need(const char* what, std::uint64_t n, std::size_t bytes) {
        if (n > left() / bytes) {
            fail(std::string(what) + ": " + std::to_string(n) + " entries do not fit in the " +
                 std::to_string(left()) + " bytes left");
        }
    }
    std::string str(const char* what, std::size_t maxBytes) {
        const std::uint16_t n = u16(what);
        if (n > maxBytes || n > left()) {
            fail(std::string(what) + ": length " + std::to_string(n) + " too long");
        }
        std::string s(in_.substr(pos_, n));
        pos_ += n;
        return s;
    }
    [[noreturn]] void fail(const std::string& what) const {
        throw Bad{what + " (at byte " + std::to_string(pos_) + " of the content)"};
    }
    /** Shortest round-trip text of v. */
    static std::string num(double v) {
        std::array<char, 32> buf{};
        const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v);
        return {buf.data(), res.ptr};
    }

private:
    std::uint64_t le(int bytes, const char* what) {
        if (left() < static_cast<std::size_t>(bytes)) {
            fail(std::string("content ends inside ") + what);
        }
        std::uint64_t v = 0;
        for (int i = 0; i < bytes; ++i) {
            v |= std::uint64_t{static_cast<unsigned char>(in_[pos_ + static_cast<std::size_t>(i)])}
                 << (8 * i);
        }
        pos_ += static_cast<std::size_t>(bytes);
        return v;
    }

    std::string_view in_;
    std::size_t pos_ = 0;
};

// ---- encoding -------------------------------------------------------------------------------

/** The game block: the rows of core/settings.hpp in save order (their saveSlot). */
void writeGame(Writer& w, const core::GameConfig& g, std::uint16_t minor) {
    for (const std::size_t i : core::kGameSaveOrder) {
        const core::GameSetting& s = core::kGameSettings[i];
        if ((s.use & core::kUseSave) == 0 || s.minor > minor) {
            continue;
        }
        switch (s.type) {
        case core::SettingType::Size:
            w.i32(g.*s.member);
            w.i32(g.*s.member2);
            break;
        case core::SettingType::Int:
            w.i32(g.*s.member);
            break;
        case core::SettingType::Seed:
            w.u64(g.*s.seed);
            break;
        }
    }
}

/** The agent block: the rows of agent/agent_settings.hpp in table order, the value in effect
 *  (a save never holds `auto`, except alpha's). */
void writeAgent(Writer& w, const agent::AgentConfig& a, std::uint16_t minor) {
    using agent::AgentSettingType;
    for (const agent::AgentSetting& s : agent::kAgentSettings) {
        if ((s.use & agent::kAgentSave) == 0 || s.minor > minor) {
            continue;
        }
        const std::optional<double> v = agent::agentSettingValue(s, a);
        switch (s.type) {
        case AgentSettingType::Int:
            w.i32(static_cast<std::int32_t>(*v));
            break;
        case AgentSettingType::Real:
            w.f64(*v);
            break;
        case AgentSettingType::Bool:
            w.boolean(*v != 0.0);
            break;
        case AgentSettingType::Choice:
            w.u8(static_cast<std::uint8_t>(*v));
            break;
        case AgentSettingType::Auto:
            if (s.effective == nullptr) {
                w.boolean(v.has_value());
            }
            w.f64(v.value_or(0.0));
            break;
        }
    }
}

void writeEntries(Writer& w, const std::vector<SavedEntry>& entries) {
    w.size32(entries.size());
    for (const SavedEntry& e : entries) {
        w.u32(e.row);
        w.f64(e.value);
    }
}

void writeLevel(Writer& w, const SavedLevel& l, std::uint16_t minor) {
    w.u8(static_cast<std::uint8_t>(l.kind));
    w.u32(l.states);
    w.u32(l.actions);
    w.u64(l.records);
    w.size32(l.pairs.size());
    for (const SavedPair& p : l.pairs) {
        w.u32(p.row);
        w.f64(p.rewardSum);
        w.size32(p.successors.size());
        for (const SavedSuccessor& s : p.successors) {
            w.u32(s.s1);
            w.f64(s.n);
        }
    }
    if (minor >= 1) {
        writeEntries(w, l.human);
    }
    if (minor >= 2) {
        writeEntries(w, l.optionExecutions);
        writeEntries(w, l.optionRewards); // any sign: read back with anySign
    }
    if (minor >= 6) {
        writeEntries(w, l.optionFeatures);
    }
    w.boolean(l.solved.has_value());
    if (!l.solved) {
        return;
    }
    const SavedPolicy& p = *l.solved;
    for (const double v : p.values) {
        w.f64(v);
    }
    for (const std::uint8_t a : p.policy) {
        w.u8(a);
    }
    for (const double v : p.q) {
        w.f64(v);
    }
    writeEntries(w, p.visits);
    w.u64(p.sweeps);
    w.f64(p.residual);
    w.boolean(p.converged);
    w.f64(p.solveMs);
    w.u64(p.observationsAtSolve);
    w.i64(p.tickAtSolve);
    if (minor >= 2) {
        w.boolean(p.acting);
        if (p.acting) {
            w.f64(p.valueLoss);
            writeEntries(w, p.allowed);
            writeEntries(w, p.prior);
            writeEntries(w, p.follow);
        }
    }
    if (minor >= 6) {
        w.size32(p.rewardWeights.size());
        for (std::size_t k = 0; k < p.rewardWeights.size(); ++k) {
            w.f64(p.rewardWeights[k]);
            w.f64(p.rewardHandSet[k]);
        }
        if (!p.rewardWeights.empty()) {
            w.f64(p.rewardLogLikelihood);
            w.f64(p.rewardObservations);
            w.u32(p.rewardIterations);
            w.u32(p.rewardEvaluations);
            w.boolean(p.rewardConverged);
        }
    }
}

// ---- decoding -------------------------------------------------------------------------------

core::GameConfig readGame(Reader& r, std::uint16_t minor) {
    core::GameConfig g;
    // The ranges of core/settings.hpp, as for the command line and the scripts, so a save that
    // loads can also be named on the command line. A setting newer than the save's minor keeps
    // its default.
    for (const std::size_t i : core::kGameSaveOrder) {
        const core::GameSetting& s = core::kGameSettings[i];
        if ((s.use & core::kUseSave) == 0 || s.minor > minor) {
            continue;
        }
        const std::string label(s.label);
        switch (s.type) {
        case core::SettingType::Size:
            g.*s.member = r.intIn((label + " width").c_str(), s.lo, s.hi);
            g.*s.member2 = r.intIn((label + " height").c_str(), s.lo2, s.hi2);
            break;
        case core::SettingType::Int:
            g.*s.member = r.intIn(label.c_str(), s.lo, s.hi);
            break;
        case core::SettingType::Seed:
            g.*s.seed = r.u64(label.c_str());
            break;
        }
    }
    return g;
}

/** A Real or Auto row's number, checked against the row's range (the flag's). */
double readNumber(Reader& r, const agent::AgentSetting& s) {
    const std::string label(s.label);
    const double v = r.finite(label.c_str());
    if (agent::agentSettingInRange(s, v)) {
        return v;
    }
    std::string why;
    if (s.zeroOr > 0 && v > 0 && v < s.zeroOr) {
        why = "is neither 0 nor at least " + Reader::num(s.zeroOr);
    } else if (s.hi == agent::kUnbounded && s.lo == 0) {
        why = s.loOpen ? "is not > 0" : "is negative";
    } else {
        why = "out of range " + std::string(s.loOpen ? "(" : "[") + Reader::num(s.lo) + ", " +
              Reader::num(s.hi) + "]";
    }
    r.fail(label + ": " + Reader::num(v) + " " + why);
}

agent::AgentConfig readAgent(Reader& r, const core::GameConfig& g, std::uint16_t minor) {
    using agent::AgentSettingType;
    agent::AgentConfig a;
    // The ranges of agent/agent_settings.hpp, as for the command line. A setting newer than the
    // save's minor keeps its default.
    for (const agent::AgentSetting& s : agent::kAgentSettings) {
        if ((s.use & agent::kAgentSave) == 0 || s.minor > minor) {
            continue;
        }
        const std::string label(s.label);
        switch (s.type) {
        case AgentSettingType::Int:
            // The row's top, or less where another setting bounds it (zones: the arena).
            s.i(a) = r.intIn(label.c_str(),
                             static_cast<std::int64_t>(s.lo),
                             std::int64_t{agent::agentSettingMax(s, a, g)});
            break;
        case AgentSettingType::Real:
            s.r(a) = readNumber(r, s);
            break;
        case AgentSettingType::Bool:
            s.b(a) = r.boolean(label.c_str());
            break;
        case AgentSettingType::Choice: {
            // The row's top, or less where another setting bounds it (the option rule: ego
            // only, agentSettingMax); the option rule is also new in format 1.2.
            int maxCode = agent::agentSettingMax(s, a, g);
            if (s.cross == agent::CrossRule::OptionNeedsEgo && minor < 2) {
                maxCode = std::min(maxCode, s.maxCode - 1);
            }
            const std::uint8_t v = r.u8(label.c_str());
            if (v > maxCode) {
                r.fail(label + ": unknown code " + std::to_string(v));
            }
            s.setCode(a, v);
            break;
        }
        case AgentSettingType::Auto:
            if (s.effective != nullptr) {
                s.o(a) = readNumber(r, s);
            } else {
                const bool given = r.boolean((label + " given").c_str());
                const double v = readNumber(r, s);
                if (given) {
                    s.o(a) = v;
                } else if (std::bit_cast<std::uint64_t>(v) != 0) { // +0.0 exactly: one encoding
                    r.fail(label + ": a value is stored for " + label + " auto");
                }
            }
            break;
        }
    }
    if (minor < 4) {
        a.rewards.line = 0.0; // its reward sums were recorded without the throwing-chance bonus
    }
    if (minor < 1) {
        a.imitation = 0.0; // before 1.1 no level imitated
    }
    if (minor < 2 && a.state == agent::StateKind::Ego) {
        // Before 1.2 every level acted greedily and the zone level recorded moves: upgrade to
        // today's defaults (the decoder empties the zone level and drops the policies).
        a.zoneRecord.reset();
        a.policy.reset();
        if (a.imitation == 0.0) {
            a.imitation.reset();
        }
    } else if (minor < 2) {
        a.policy = agent::PolicyKind::Greedy;
    }
    return a;
}

std::uint32_t rowIn(Reader& r, const char* what, std::uint64_t rows, std::int64_t previous) {
    const std::uint32_t row = r.u32(what);
    if (row >= rows) {
        r.fail(std::string(what) + ": (s, a) row " + std::to_string(row) + " out of range [0, " +
               std::to_string(rows) + ")");
    }
    if (static_cast<std::int64_t>(row) <= previous) {
        r.fail(std::string(what) + ": row " + std::to_string(row) + " not after row " +
               std::to_string(previous));
    }
    return row;
}

/** Sparse entries with strictly increasing rows; values > 0, or any finite value (`anySign`). */
std::vector<SavedEntry>
readEntries(Reader& r, const char* what, std::uint64_t rows, bool anySign = false) {
    const std::size_t n = r.count(what, 12);
    std::vector<SavedEntry> out;
    out.reserve(n);
    std::int64_t previous = -1;
    for (std::size_t i = 0; i < n; ++i) {
        SavedEntry e;
        e.row = rowIn(r, what, rows, previous);
        previous = e.row;
        e.value = anySign ? r.finite(what) : r.positive(what);
        out.push_back(e);
    }
    return out;
}

SavedLevel
readLevel(Reader& r, LevelKind expected, const agent::AgentConfig& config, std::uint16_t minor) {
    SavedLevel l;
    const std::uint8_t kind = r.u8("level kind");
    if (kind != static_cast<std::uint8_t>(expected)) {
        r.fail("level kind: " + std::to_string(kind) + " where the " +
               (expected == LevelKind::Zone ? "zone" : "ego") + " level belongs");
    }
    l.kind = expected;
    l.states = r.u32("states");
    // Before 1.3 the ego state had no poised-opponent values: its states are the first of today's.
    const bool legacyEgo = expected == LevelKind::Ego && minor < 3;
    const std::uint64_t S = legacyEgo ? legacyEgoStates(config) : expectedStates(expected, config);
    if (l.states != S) {
        r.fail("states: " + std::to_string(l.states) + " where the configuration has " +
               std::to_string(S));
    }
    l.actions = r.u32("actions");
    const std::uint32_t A = minor >= 2 && expected == LevelKind::Zone && config.zoneOptions()
                                ? agent::kOptionActions
                                : agent::kActions;
    if (l.actions != A) {
        r.fail("actions: " + std::to_string(l.actions) + ", expected " + std::to_string(A));
    }
    const std::uint64_t rows = S * l.actions;
    l.records = r.u64("record count");

    const std::size_t pairs = r.count("pairs", 4 + 8 + 4 + 12);
    l.pairs.reserve(pairs);
    std::int64_t previous = -1;
    std::vector<std::uint32_t> seen;
    for (std::size_t i = 0; i < pairs; ++i) {
        SavedPair p;
        p.row = rowIn(r, "pair", rows, previous);
        previous = p.row;
        p.rewardSum = r.finite("reward sum");
        const std::size_t k = r.count("successors", 12);
        if (k == 0 || k > S) {
            r.fail("successors: " + std::to_string(k) + " for one pair, expected 1.." +
                   std::to_string(S));
        }
        p.successors.reserve(k);
        seen.clear();
        for (std::size_t j = 0; j < k; ++j) {
            SavedSuccessor s;
            s.s1 = r.u32("successor");
            if (s.s1 >= S) {
                r.fail("successor: state " + std::to_string(s.s1) + " out of range [0, " +
                       std::to_string(S) + ")");
            }
            s.n = r.nonNegative("count");
            p.successors.push_back(s);
            seen.push_back(s.s1);
        }
        std::sort(seen.begin(), seen.end());
        if (std::adjacent_find(seen.begin(), seen.end()) != seen.end()) {
            r.fail("successors: a successor is listed twice in pair row " + std::to_string(p.row));
        }
        l.pairs.push_back(std::move(p));
    }
    if (minor >= 1) {
        l.human = readEntries(r, "human actions", rows);
    }
    if (minor >= 2) {
        const std::uint64_t cells = rows * static_cast<std::uint64_t>(config.holdTicks);
        l.optionExecutions = readEntries(r, "option executions", cells);
        l.optionRewards = readEntries(r, "option rewards", cells, true);
        if (l.actions != agent::kOptionActions &&
            !(l.optionExecutions.empty() && l.optionRewards.empty())) {
            r.fail("option statistics stored for a level without options");
        }
    }
    const bool learnsReward = expected == LevelKind::Zone && config.rewardLearned();
    if (minor >= 6) {
        const std::uint64_t features = rows * static_cast<std::uint64_t>(config.holdTicks) *
                                       static_cast<std::uint64_t>(agent::kRewardFeatures);
        l.optionFeatures = readEntries(r, "option features", features);
        if (!learnsReward && !l.optionFeatures.empty()) {
            r.fail("reward features stored for a level that does not learn its reward");
        }
    }
    if (!r.boolean("policy stored")) {
        return l;
    }
    SavedPolicy p;
    r.need("values", S, 8);
    p.values.resize(S);
    for (double& v : p.values) {
        v = r.finite("value");
    }
    r.need("policy", S, 1);
    p.policy.resize(S);
    for (std::uint8_t& a : p.policy) {
        a = r.u8("policy action");
        if (a >= l.actions) {
            r.fail("policy action: " + std::to_string(a) + " out of range [0, " +
                   std::to_string(l.actions) + ")");
        }
    }
    r.need("q", rows, 8);
    p.q.resize(rows);
    for (double& v : p.q) {
        v = r.finite("q");
    }
    p.visits = readEntries(r, "visits at solve", rows);
    p.sweeps = r.u64("sweeps");
    p.residual = r.nonNegative("residual");
    p.converged = r.boolean("converged");
    p.solveMs = r.nonNegative("solve time");
    p.observationsAtSolve = r.u64("observations at solve");
    p.tickAtSolve = r.i64("tick at solve");
    if (minor >= 2) {
        p.acting = r.boolean("acting spec stored");
        if (p.acting) {
            p.valueLoss = r.inRange("value loss", 0.0, 1e12);
            p.allowed = readEntries(r, "allowed actions", rows);
            p.prior = readEntries(r, "policy prior", rows);
            p.follow = readEntries(r, "follow distribution", rows);
        }
    }
    if (minor >= 6) {
        const std::size_t K = r.count("reward weights", 16);
        if (K != 0 && (!learnsReward || K != static_cast<std::size_t>(agent::kRewardFeatures))) {
            r.fail("reward weights: " + std::to_string(K) + " stored where the level has " +
                   (learnsReward ? std::to_string(agent::kRewardFeatures) + " reward features"
                                 : std::string{"a hand-set reward"}));
        }
        for (std::size_t k = 0; k < K; ++k) {
            p.rewardWeights.push_back(r.finite("reward weight"));
            p.rewardHandSet.push_back(r.finite("hand-set reward weight"));
        }
        if (K > 0) {
            p.rewardLogLikelihood = r.inRange("reward log-likelihood", -1e300, 0.0);
            p.rewardObservations = r.nonNegative("reward observations");
            p.rewardIterations = r.u32("reward iterations");
            p.rewardEvaluations = r.u32("reward evaluations");
            p.rewardConverged = r.boolean("reward converged");
        }
    }
    l.solved = std::move(p);
    return l;
}

/** Bring an ego save of 1.0-1.2 to today's levels (see kFormatMinor). */
std::string upgradeEgoSave(SaveData& d, std::uint16_t minor) {
    std::string note = "made by an older version (format 1." + std::to_string(minor) + "): ";
    SavedLevel& zone = d.levels[0];
    SavedLevel& ego = d.levels[1];
    if (minor < 2) {
        // The zone level of 1.0/1.1 counted one-tick moves; today's is a semi-MDP over
        // options: start it empty.
        const std::uint64_t dropped = zone.records;
        zone = SavedLevel{};
        zone.kind = LevelKind::Zone;
        zone.states = static_cast<std::uint32_t>(expectedStates(LevelKind::Zone, d.agent));
        zone.actions = agent::kOptionActions;
        note += "the zone level is re-learned as options (" + std::to_string(dropped) +
                " observations dropped), ";
    } else {
        note += "the zone level's " + std::to_string(zone.records) + " observations are kept, ";
    }
    // The ego state gained the poised-opponent values after the old ones (1.3): the old counts
    // keep their state numbers. Both policies were solved without them: dropped, re-solved.
    ego.states = static_cast<std::uint32_t>(expectedStates(LevelKind::Ego, d.agent));
    zone.solved.reset();
    ego.solved.reset();
    return note + "the ego level's " + std::to_string(ego.records) +
           " observations are kept; the policies are re-solved";
}

void put16(std::string& out, std::size_t at, std::uint16_t v) {
    for (std::size_t i = 0; i < 2; ++i) {
        out[at + i] = static_cast<char>((v >> (8 * i)) & 0xffu);
    }
}
void put32(std::string& out, std::size_t at, std::uint32_t v) {
    for (std::size_t i = 0; i < 4; ++i) {
        out[at + i] = static_cast<char>((v >> (8 * i)) & 0xffu);
    }
}
void put64(std::string& out, std::size_t at, std::uint64_t v) {
    for (std::size_t i = 0; i < 8; ++i) {
        out[at + i] = static_cast<char>((v >> (8 * i)) & 0xffu);
    }
}
std::uint64_t get(std::string_view in, std::size_t at, std::size_t bytes) {
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < bytes; ++i) {
        v |= std::uint64_t{static_cast<unsigned char>(in[at + i])} << (8 * i);
    }
    return v;
}

std::string versionRange() {
    return std::to_string(kFormatMajor) + ".0 to " + std::to_string(kFormatMajor) + "." +
           std::to_string(kFormatMinor);
}

DecodeResult failure(SaveProblem kind, std::string problem, const FrameInfo& frame = {}) {
    DecodeResult r;
    r.kind = kind;
    r.problem = std::move(problem);
    r.frame = frame;
    return r;
}

} // namespace

std::string encodePayload(const SaveData& d, std::uint16_t minor) {
    std::string out;
    Writer w(out);
    w.str(std::string_view(d.meta.program).substr(0, kMaxProgramBytes));
    w.i64(d.meta.created);
    w.i64(d.meta.updated);
    w.i64(d.meta.ticksObserved);
    w.i64(d.meta.sessionTick);
    writeGame(w, d.game, minor);
    writeAgent(w, d.agent, minor);
    w.u8(static_cast<std::uint8_t>(d.levels.size()));
    for (const SavedLevel& l : d.levels) {
        writeLevel(w, l, minor);
    }
    if (minor >= 5) {
        writeEntries(w, d.style);
        for (const double v : d.persistence) {
            w.f64(v);
        }
    }
    return out;
}

std::string framePayload(std::string_view payload, std::uint16_t minor, bool deflate) {
    std::string out(kHeaderBytes, '\0');
    std::uint32_t flags = 0;
    if (deflate) {
        uLongf size = compressBound(static_cast<uLong>(payload.size()));
        out.resize(kHeaderBytes + size);
        const int rc = compress2(reinterpret_cast<Bytef*>(out.data() + kHeaderBytes),
                                 &size,
                                 reinterpret_cast<const Bytef*>(payload.data()),
                                 static_cast<uLong>(payload.size()),
                                 Z_BEST_SPEED);
        if (rc == Z_OK) {
            out.resize(kHeaderBytes + size);
            flags |= kFlagDeflate;
        }
    }
    if ((flags & kFlagDeflate) == 0) {
        out.resize(kHeaderBytes);
        out.append(payload);
    }
    std::memcpy(out.data(), kMagic.data(), kMagic.size());
    put16(out, 8, kFormatMajor);
    put16(out, 10, minor);
    put32(out, 12, flags);
    put64(out, 16, out.size() - kHeaderBytes);
    put64(out, 24, payload.size());
    put32(out, 32, crc(std::string_view(out).substr(kHeaderBytes)));
    put32(out, 36, crc(std::string_view(out).substr(0, 36)));
    return out;
}

std::string encodeFile(const SaveData& data, std::uint16_t minor, bool deflate) {
    return framePayload(encodePayload(data, minor), minor, deflate);
}

DecodeResult decodePayload(std::string_view payload, std::uint16_t minor) {
    Reader r(payload);
    try {
        SaveData d;
        d.meta.major = kFormatMajor;
        d.meta.minor = minor;
        d.meta.program = r.str("program version", kMaxProgramBytes);
        for (const char c : d.meta.program) {
            if (c < 0x20 || c > 0x7e) {
                r.fail("program version: not printable");
            }
        }
        d.meta.created = r.i64("created");
        d.meta.updated = r.i64("updated");
        d.meta.ticksObserved = r.i64("ticks observed");
        if (d.meta.ticksObserved < 0) {
            r.fail("ticks observed: negative");
        }
        d.meta.sessionTick = r.i64("session tick");
        d.game = readGame(r, minor);
        d.agent = readAgent(r, d.game, minor);
        const std::uint8_t levels = r.u8("level count");
        const std::uint8_t expected = d.agent.state == agent::StateKind::Ego ? 2 : 1;
        if (levels != expected) {
            r.fail("level count: " + std::to_string(levels) + " where state " +
                   std::string(agent::stateKindName(d.agent.state)) + " has " +
                   std::to_string(expected));
        }
        d.levels.push_back(readLevel(r, LevelKind::Zone, d.agent, minor));
        if (expected == 2) {
            d.levels.push_back(readLevel(r, LevelKind::Ego, d.agent, minor));
        }
        if (minor >= 5) {
            d.style = readEntries(r, "calm style", agent::CalmStyle::kSize);
            for (double& v : d.persistence) {
                v = r.nonNegative("option persistence");
            }
        }
        if (r.left() != 0) {
            r.fail(std::to_string(r.left()) + " trailing bytes after the content");
        }
        if (minor < 3 && expected == 2) {
            d.meta.upgraded = upgradeEgoSave(d, minor);
        }
        DecodeResult out;
        out.data = std::move(d);
        return out;
    } catch (const Bad& bad) {
        return failure(SaveProblem::Corrupt, "bad content: " + bad.what + " (the file is corrupt)");
    }
}

DecodeResult decodeFile(std::string_view bytes) {
    FrameInfo f;
    f.fileBytes = bytes.size();
    if (bytes.empty()) {
        return failure(SaveProblem::Empty, "the file is empty (0 bytes)", f);
    }
    const std::size_t magicBytes = std::min(bytes.size(), kMagic.size());
    if (std::memcmp(bytes.data(), kMagic.data(), magicBytes) != 0) {
        return failure(SaveProblem::NotASave, "not a dodgeball save", f);
    }
    if (bytes.size() < kHeaderBytes) {
        return failure(SaveProblem::Truncated,
                       "the file is truncated (" + std::to_string(bytes.size()) +
                           " bytes, shorter than the " + std::to_string(kHeaderBytes) +
                           "-byte header)",
                       f);
    }
    if (get(bytes, 36, 4) != crc(bytes.substr(0, 36))) {
        return failure(SaveProblem::Corrupt, "bad header checksum (the file is corrupt)", f);
    }
    f.major = static_cast<std::uint16_t>(get(bytes, 8, 2));
    f.minor = static_cast<std::uint16_t>(get(bytes, 10, 2));
    f.flags = static_cast<std::uint32_t>(get(bytes, 12, 4));
    f.storedBytes = get(bytes, 16, 8);
    f.rawBytes = get(bytes, 24, 8);
    const std::string version = std::to_string(f.major) + "." + std::to_string(f.minor);
    if (f.major > kFormatMajor || (f.major == kFormatMajor && f.minor > kFormatMinor)) {
        return failure(SaveProblem::TooNew,
                       "save format " + version +
                           " was written by a newer dodgeball; this one reads formats " +
                           versionRange(),
                       f);
    }
    if (f.major < kFormatMajor) {
        return failure(SaveProblem::Unsupported,
                       "save format " + version +
                           " is not supported; this dodgeball reads formats " + versionRange(),
                       f);
    }
    if ((f.flags & ~kFlagDeflate) != 0) {
        return failure(SaveProblem::Corrupt, "unknown header flags (the file is corrupt)", f);
    }
    const std::uint64_t after = bytes.size() - kHeaderBytes;
    if (after < f.storedBytes) {
        return failure(SaveProblem::Truncated,
                       "the file is truncated (" + std::to_string(bytes.size()) + " of " +
                           std::to_string(kHeaderBytes + f.storedBytes) + " bytes)",
                       f);
    }
    if (after > f.storedBytes) {
        return failure(SaveProblem::Corrupt,
                       std::to_string(after - f.storedBytes) +
                           " trailing bytes after the save (the file is corrupt)",
                       f);
    }
    const bool deflated = (f.flags & kFlagDeflate) != 0;
    if ((!deflated && f.rawBytes != f.storedBytes) ||
        (deflated &&
         (f.rawBytes > kMaxFileBytes || f.rawBytes > f.storedBytes * kMaxInflateRatio + 1024))) {
        return failure(SaveProblem::Corrupt, "bad content length (the file is corrupt)", f);
    }
    // Loading costs about kBytesPerSaveByte per raw byte (the payload, then the decoded counts
    // and the model built from them): refuse before inflating anything when that is over budget.
    const std::uint64_t need = f.fileBytes + f.rawBytes * core::kBytesPerSaveByte;
    if (need > core::budget().memoryBytes) {
        return failure(SaveProblem::TooLarge,
                       "its content is " + std::to_string(f.rawBytes) +
                           " bytes (from its header), about " + std::to_string(need >> 20) +
                           " MiB to load, over the memory budget of " +
                           std::to_string(core::budget().memoryBytes >> 20) + " MiB",
                       f);
    }
    const std::string_view stored = bytes.substr(kHeaderBytes);
    if (get(bytes, 32, 4) != crc(stored)) {
        return failure(SaveProblem::Corrupt, "bad checksum (the file is corrupt)", f);
    }
    DecodeResult out;
    if (!deflated) {
        out = decodePayload(stored, f.minor);
    } else {
        std::string raw(static_cast<std::size_t>(f.rawBytes), '\0');
        uLongf rawSize = static_cast<uLongf>(raw.size());
        uLong storedSize = static_cast<uLong>(stored.size());
        const int rc = uncompress2(reinterpret_cast<Bytef*>(raw.data()),
                                   &rawSize,
                                   reinterpret_cast<const Bytef*>(stored.data()),
                                   &storedSize);
        if (rc != Z_OK || rawSize != raw.size() || storedSize != stored.size()) {
            return failure(SaveProblem::Corrupt,
                           "the compressed content does not inflate (the file is corrupt)",
                           f);
        }
        out = decodePayload(raw, f.minor);
    }
    out.frame = f;
    return out;
}

} // namespace dodge::persist
