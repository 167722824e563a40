// Script parser (one pass, no allocation per tick), tick iteration, directives and writer.
#include "dodge/control/script.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <ostream>

namespace dodge::control {

using core::Dir;

// ---------------------------------------------------------------------------------------------
// Script

Script::Script(ScriptDirectives directives, std::vector<ScriptRun> runs, bool hasNpc)
    : directives_(std::move(directives)), runs_(std::move(runs)), hasNpc_(hasNpc) {
    for (const ScriptRun& r : runs_) {
        tickCount_ += r.count;
    }
}

ScriptTick Script::tickAt(std::size_t run) const {
    if (run >= runs_.size()) {
        return ScriptTick{
            {}, hasNpc_ ? std::optional<ScriptCommand>{ScriptCommand{}} : std::nullopt, 0};
    }
    const ScriptRun& r = runs_[run];
    return ScriptTick{
        r.player, hasNpc_ ? std::optional<ScriptCommand>{r.npc} : std::nullopt, r.line};
}

Script::TickIterator& Script::TickIterator::operator++() {
    if (++offset_ >= script_->runs_[run_].count) {
        ++run_;
        offset_ = 0;
    }
    return *this;
}

// ---------------------------------------------------------------------------------------------
// Directives

bool ScriptDirectives::has(const core::GameSetting& s) const {
    return (given >> core::gameSettingIndex(s) & 1u) != 0;
}

bool ScriptDirectives::has(std::string_view name) const {
    const core::GameSetting* s = core::findGameSetting(name);
    return s != nullptr && has(*s);
}

void ScriptDirectives::set(const core::GameSetting& s, const core::GameConfig& from) {
    core::copySetting(s, from, game);
    given |= 1u << core::gameSettingIndex(s);
}

void applyDirectives(const ScriptDirectives& d, core::GameConfig& c) {
    for (const core::GameSetting& s : core::kGameSettings) {
        if (d.has(s)) {
            core::copySetting(s, d.game, c);
        }
    }
}

ScriptDirectives directivesFromConfig(const core::GameConfig& c) {
    ScriptDirectives d;
    for (const core::GameSetting& s : core::kGameSettings) {
        if ((s.use & core::kUseDirective) != 0) {
            d.set(s, c);
        }
    }
    return d;
}

// ---------------------------------------------------------------------------------------------
// Parser

namespace {

constexpr std::string_view kExpectedSide = "a move (n, e, s, w, .) or a throw (t, tn, te, ts, tw)";
constexpr int kIntMax = std::numeric_limits<int>::max();

char lower(char c) {
    return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c;
}

bool equalsIgnoreCase(std::string_view a, std::string_view b) {
    if (a.size() != b.size()) {
        return false;
    }
    for (std::size_t i = 0; i < a.size(); ++i) {
        if (lower(a[i]) != lower(b[i])) {
            return false;
        }
    }
    return true;
}

Dir dirFromLetter(char c) {
    switch (lower(c)) {
    case 'n':
        return Dir::N;
    case 'e':
        return Dir::E;
    case 's':
        return Dir::S;
    case 'w':
        return Dir::W;
    default:
        return Dir::None;
    }
}

/** A token for an error message: quoted, long ones cut at a UTF-8 boundary. */
std::string quote(std::string_view token) {
    constexpr std::size_t kMax = 32;
    std::string q = "'";
    if (token.size() <= kMax) {
        q += token;
    } else {
        std::size_t cut = kMax;
        while (cut > 0 && (static_cast<unsigned char>(token[cut]) & 0xC0u) == 0x80u) {
            --cut;
        }
        q += token.substr(0, cut);
        q += "...";
    }
    q += '\'';
    return q;
}

std::string hexByte(unsigned char b) {
    constexpr char digits[] = "0123456789abcdef";
    std::string s = "0x";
    s += digits[b >> 4u];
    s += digits[b & 0xFu];
    return s;
}

/**
 * Checks one line's bytes: no control bytes but tab, valid UTF-8 (no overlongs, surrogates or
 * code points past U+10FFFF). Returns the empty string when fine, else what is wrong.
 */
std::string checkBytes(std::string_view line) {
    const auto* p = reinterpret_cast<const unsigned char*>(line.data());
    const std::size_t n = line.size();
    std::size_t i = 0;
    while (i < n) {
        const unsigned char b = p[i];
        if (b < 0x80u) {
            if ((b < 0x20u && b != '\t') || b == 0x7Fu) {
                return "unexpected control byte " + hexByte(b) + " at column " +
                       std::to_string(i + 1) + " (a script is UTF-8 text)";
            }
            ++i;
            continue;
        }
        std::size_t len = 0;
        unsigned lo = 0x80u;
        unsigned hi = 0xBFu;
        if (b >= 0xC2u && b <= 0xDFu) {
            len = 2;
        } else if (b >= 0xE0u && b <= 0xEFu) {
            len = 3;
            lo = b == 0xE0u ? 0xA0u : 0x80u;
            hi = b == 0xEDu ? 0x9Fu : 0xBFu;
        } else if (b >= 0xF0u && b <= 0xF4u) {
            len = 4;
            lo = b == 0xF0u ? 0x90u : 0x80u;
            hi = b == 0xF4u ? 0x8Fu : 0xBFu;
        }
        bool valid = len != 0 && i + len <= n;
        for (std::size_t k = 1; valid && k < len; ++k) {
            const unsigned c = p[i + k];
            valid = k == 1 ? (c >= lo && c <= hi) : (c >= 0x80u && c <= 0xBFu);
        }
        if (!valid) {
            return "invalid UTF-8 byte " + hexByte(b) + " at column " + std::to_string(i + 1) +
                   " (a script is UTF-8 text)";
        }
        i += len;
    }
    return {};
}

/** The directives that are not game settings (core/settings.hpp holds those). */
constexpr std::string_view kTicks = "ticks";
constexpr std::string_view kTps = "tps";

std::string knownDirectives() {
    std::string s;
    auto add = [&s](std::string_view name) {
        if (!s.empty()) {
            s += ", ";
        }
        s += '@';
        s += name;
    };
    for (const core::GameSetting& g : core::kGameSettings) {
        if ((g.use & core::kUseDirective) != 0) {
            add(g.name);
        }
    }
    add(kTicks);
    add(kTps);
    return s;
}

/** A directive's slot in Parser::directiveLine_: the game settings, then ticks and tps. */
constexpr std::size_t kTicksSlot = core::kGameSettingCount;
constexpr std::size_t kTpsSlot = core::kGameSettingCount + 1;

class Parser {
public:
    explicit Parser(std::string_view name) : name_(name) {}

    ParseResult run(std::string_view text) {
        constexpr std::string_view kBom = "\xEF\xBB\xBF";
        if (text.substr(0, kBom.size()) == kBom) {
            text.remove_prefix(kBom.size());
        }
        std::size_t pos = 0;
        int line = 0;
        while (pos < text.size()) {
            ++line;
            const std::size_t nl = text.find('\n', pos);
            const std::size_t end = nl == std::string_view::npos ? text.size() : nl;
            std::string_view l = text.substr(pos, end - pos);
            pos = nl == std::string_view::npos ? text.size() : nl + 1;
            if (!l.empty() && l.back() == '\r') {
                l.remove_suffix(1);
            }
            if (!parseLine(l, line)) {
                return std::move(*error_);
            }
        }
        return Script(std::move(directives_), std::move(runs_), npcLine_ != 0 && hasNpc_);
    }

private:
    bool fail(int line, std::string what) {
        std::string msg;
        msg.reserve(name_.size() + what.size() + 16);
        msg += name_;
        msg += ':';
        msg += std::to_string(line);
        msg += ": ";
        msg += what;
        error_ = ScriptError{line, std::move(msg)};
        return false;
    }

    bool parseLine(std::string_view l, int line) {
        if (l.size() > kMaxLineBytes) {
            return fail(line,
                        "line is " + std::to_string(l.size()) + " bytes long; the limit is " +
                            std::to_string(kMaxLineBytes));
        }
        if (std::string err = checkBytes(l); !err.empty()) {
            return fail(line, std::move(err));
        }
        const std::size_t hash = l.find('#');
        if (line == 1 && hash != std::string_view::npos && l.find_first_not_of(" \t") == hash &&
            !checkVersion(l.substr(hash + 1), line)) {
            return false;
        }
        tokenize(l.substr(0, hash));
        if (tokens_.empty()) {
            return true;
        }
        const std::string_view first = tokens_[0];
        if (first[0] == '@') {
            return directive(line);
        }
        if (firstCommandLine_ == 0) {
            firstCommandLine_ = line;
        }
        if (equalsIgnoreCase(first, "wait")) {
            return wait(line);
        }
        return command(line);
    }

    /** `# dodgeball script N` on line 1; any other first-line comment is just a comment. */
    bool checkVersion(std::string_view comment, int line) {
        tokenize(comment);
        if (tokens_.size() < 2 || !equalsIgnoreCase(tokens_[0], "dodgeball") ||
            !equalsIgnoreCase(tokens_[1], "script")) {
            return true;
        }
        std::uint64_t v = 0;
        if (tokens_.size() < 3 || !core::parseDigits(tokens_[2], kIntMax, v)) {
            return fail(line,
                        "expected a version number after '# dodgeball script'" +
                            (tokens_.size() < 3 ? std::string{} : ", got " + quote(tokens_[2])));
        }
        if (v != static_cast<std::uint64_t>(kScriptVersion)) {
            return fail(line,
                        "script version " + std::to_string(v) +
                            " is not supported (this build reads version " +
                            std::to_string(kScriptVersion) + ")");
        }
        return true;
    }

    void tokenize(std::string_view s) {
        tokens_.clear();
        std::size_t i = 0;
        while (i < s.size()) {
            const char c = s[i];
            if (c == ' ' || c == '\t') {
                ++i;
            } else if (c == '|') {
                tokens_.push_back(s.substr(i, 1));
                ++i;
            } else {
                const std::size_t start = i;
                while (i < s.size() && s[i] != ' ' && s[i] != '\t' && s[i] != '|') {
                    ++i;
                }
                tokens_.push_back(s.substr(start, i - start));
            }
        }
    }

    bool directive(int line) {
        const std::string_view word = tokens_[0];
        const std::string_view name = word.substr(1);
        if (name.empty()) {
            return fail(line, "expected a directive name after '@' (" + knownDirectives() + ")");
        }
        const core::GameSetting* setting = nullptr;
        for (const core::GameSetting& g : core::kGameSettings) {
            if ((g.use & core::kUseDirective) != 0 && equalsIgnoreCase(g.name, name)) {
                setting = &g;
            }
        }
        std::size_t slot = 0;
        std::string_view canonical;
        if (setting != nullptr) {
            slot = core::gameSettingIndex(*setting);
            canonical = setting->name;
        } else if (equalsIgnoreCase(kTicks, name)) {
            slot = kTicksSlot;
            canonical = kTicks;
        } else if (equalsIgnoreCase(kTps, name)) {
            slot = kTpsSlot;
            canonical = kTps;
        } else {
            return fail(line,
                        "unknown directive " + quote(word) + " (known: " + knownDirectives() + ")");
        }
        const std::string expects = setting != nullptr   ? core::settingExpects(*setting)
                                    : slot == kTicksSlot ? core::runTicksExpects()
                                                         : core::tpsExpects();
        std::string at = "@"; // (not "@" + string: GCC's -O3 -Wrestrict false positive)
        at += canonical;
        if (firstCommandLine_ != 0) {
            return fail(line,
                        "directive " + at + " after the first command (line " +
                            std::to_string(firstCommandLine_) +
                            "); directives go before the commands");
        }
        if (directiveLine_[slot] != 0) {
            return fail(line,
                        "directive " + at + " given twice (first on line " +
                            std::to_string(directiveLine_[slot]) + ")");
        }
        if (tokens_.size() < 2) {
            return fail(line, at + " expects " + expects);
        }
        if (tokens_.size() > 2) {
            return fail(line,
                        "expected the end of the line after " + at + " " + std::string(tokens_[1]) +
                            ", got " + quote(tokens_[2]));
        }
        directiveLine_[slot] = line;
        const std::string_view v = tokens_[1];
        bool good = false;
        if (setting != nullptr) {
            core::GameConfig parsed = directives_.game;
            good = core::parseSetting(*setting, v, parsed);
            if (good) {
                directives_.set(*setting, parsed);
            }
        } else if (slot == kTicksSlot) {
            std::int64_t n = 0;
            good = core::parseRunTicks(v, n); // --ticks's range and digits (core/settings.hpp)
            directives_.ticks = n;
        } else {
            double tps = 0.0;
            good = core::parseTps(v, tps); // --tps's parser (core/settings.hpp)
            directives_.tps = tps;
        }
        if (!good) {
            return fail(line, at + " expects " + expects + ", got " + quote(v));
        }
        return true;
    }

    bool wait(int line) {
        std::uint64_t count = 0;
        if (tokens_.size() < 2 || !core::parseDigits(tokens_[1], kMaxRepeat, count) || count == 0) {
            return fail(line,
                        "expected a tick count 1.." + std::to_string(kMaxRepeat) + " after 'wait'" +
                            (tokens_.size() < 2 ? std::string{} : ", got " + quote(tokens_[1])));
        }
        if (tokens_.size() > 2) {
            return fail(line,
                        "expected the end of the line after 'wait " + std::string(tokens_[1]) +
                            "' (wait stands both sides), got " + quote(tokens_[2]));
        }
        runs_.push_back(ScriptRun{{}, {}, static_cast<std::int64_t>(count), line});
        return true;
    }

    /** Classifies a move or throw word into `cmd`; false with an error when it is neither. */
    bool sideWord(std::string_view tok,
                  bool npc,
                  ScriptCommand& cmd,
                  bool& hasMove,
                  bool& hasThrow,
                  int line) {
        const std::string_view forWhom = npc ? " for the NPC" : "";
        bool isMove = false;
        bool isThrow = false;
        Dir d = Dir::None;
        if (tok.size() == 1) {
            if (tok[0] == '.') {
                isMove = true;
            } else if (lower(tok[0]) == 't') {
                isThrow = true;
            } else {
                d = dirFromLetter(tok[0]);
                isMove = d != Dir::None;
            }
        } else if (tok.size() == 2 && lower(tok[0]) == 't') {
            d = dirFromLetter(tok[1]);
            isThrow = d != Dir::None;
        }
        if (isMove) {
            if (hasMove) {
                return fail(line,
                            "expected at most one move" + std::string(forWhom) +
                                ", got a second one " + quote(tok));
            }
            hasMove = true;
            cmd.move = d;
            return true;
        }
        if (isThrow) {
            if (hasThrow) {
                return fail(line,
                            "expected at most one throw" + std::string(forWhom) +
                                ", got a second one " + quote(tok));
            }
            hasThrow = true;
            cmd.throwDir = d;
            cmd.throwFacing = d == Dir::None;
            return true;
        }
        return fail(line,
                    "expected " + std::string(kExpectedSide) + std::string(forWhom) + ", got " +
                        quote(tok));
    }

    bool command(int line) {
        ScriptRun run;
        run.line = line;
        bool npc = false;
        bool hasMove = false;
        bool hasThrow = false;
        const std::size_t n = tokens_.size();
        for (std::size_t i = 0; i < n; ++i) {
            const std::string_view tok = tokens_[i];
            const bool sideEmpty = !hasMove && !hasThrow;
            if (tok == "|") {
                if (npc) {
                    return fail(line, "expected at most one '|' on a line (player | npc)");
                }
                if (sideEmpty) {
                    return fail(line, "expected the player's command before '|'");
                }
                npc = true;
                hasMove = false;
                hasThrow = false;
            } else if (lower(tok[0]) == 'x') {
                if (sideEmpty) {
                    return fail(line,
                                npc ? "expected the NPC's command after '|', got " + quote(tok)
                                    : "expected " + std::string(kExpectedSide) +
                                          " before the repeat " + quote(tok));
                }
                std::uint64_t count = 0;
                if (!core::parseDigits(tok.substr(1), kMaxRepeat, count) || count == 0) {
                    return fail(line,
                                "expected a repeat count xN with N in 1.." +
                                    std::to_string(kMaxRepeat) + ", got " + quote(tok));
                }
                if (i + 1 < n) {
                    return fail(line,
                                "expected the end of the line after the repeat " + quote(tok) +
                                    " (it repeats the whole line), got " + quote(tokens_[i + 1]));
                }
                run.count = static_cast<std::int64_t>(count);
            } else if (!sideWord(tok, npc, npc ? run.npc : run.player, hasMove, hasThrow, line)) {
                return false;
            }
        }
        if (npc && !hasMove && !hasThrow) {
            return fail(line, "expected the NPC's command after '|'");
        }
        if (npcLine_ == 0) {
            npcLine_ = line;
            hasNpc_ = npc;
        } else if (npc != hasNpc_) {
            const std::string why = "; a script gives the NPC's command on every command line or "
                                    "on none";
            return fail(line,
                        npc ? "unexpected NPC part ('|'): line " + std::to_string(npcLine_) +
                                  " gives only the player's command" + why
                            : "expected '|' and the NPC's command: line " +
                                  std::to_string(npcLine_) + " gives one" + why);
        }
        runs_.push_back(run);
        return true;
    }

    std::string_view name_;
    ScriptDirectives directives_;
    std::vector<ScriptRun> runs_;
    std::vector<std::string_view> tokens_;
    std::array<int, core::kGameSettingCount + 2> directiveLine_{};
    int firstCommandLine_ = 0;
    int npcLine_ = 0; ///< first command line (not wait): it decides whether there is an NPC part
    bool hasNpc_ = false;
    std::optional<ScriptError> error_;
};

} // namespace

std::vector<DirectiveDoc> directiveDocs() {
    std::vector<DirectiveDoc> rows;
    for (const core::GameSetting& g : core::kGameSettings) {
        if ((g.use & core::kUseDirective) != 0) {
            rows.push_back({std::string(g.name), core::settingExpects(g), std::string(g.help)});
        }
    }
    rows.push_back({std::string(kTicks),
                    core::runTicksExpects(),
                    "How long a headless run lasts (not a GameConfig field)"});
    rows.push_back(
        {std::string(kTps), core::tpsExpects(), "Ticks per second (not a GameConfig field)"});
    return rows;
}

ParseResult parseScript(std::string_view text, std::string_view sourceName) {
    return Parser(sourceName).run(text);
}

// ---------------------------------------------------------------------------------------------
// Writer

ScriptWriter::ScriptWriter(std::ostream& out) : out_(out) {}

ScriptWriter::~ScriptWriter() {
    finish();
}

namespace {
void writeDirective(std::ostream& out,
                    std::string_view name,
                    const std::optional<std::int64_t>& v) {
    if (v) {
        out << '@' << name << ' ' << *v << '\n';
    }
}

/** A comment line that the parser accepts: printable ASCII only, within the line limit. */
std::string safeComment(std::string_view text) {
    std::string s = "# ";
    for (const char c : text) {
        const auto b = static_cast<unsigned char>(c);
        s += (b >= 0x20u && b < 0x7Fu) || b == '\t' ? c : '?';
    }
    if (s.size() > kMaxLineBytes) {
        s.resize(kMaxLineBytes);
    }
    return s;
}
} // namespace

void ScriptWriter::header(const ScriptDirectives& d, std::string_view comment) {
    if (headerWritten_) {
        return;
    }
    headerWritten_ = true;
    out_ << "# dodgeball script " << kScriptVersion << '\n';
    while (!comment.empty()) {
        const std::size_t nl = comment.find('\n');
        std::string_view l = comment.substr(0, nl);
        if (!l.empty() && l.back() == '\r') {
            l.remove_suffix(1);
        }
        out_ << safeComment(l) << '\n';
        comment = nl == std::string_view::npos ? std::string_view{} : comment.substr(nl + 1);
    }
    for (const core::GameSetting& s : core::kGameSettings) {
        if (d.has(s)) {
            out_ << '@' << s.name << ' ' << core::settingText(s, d.game) << '\n';
        }
    }
    writeDirective(out_, kTicks, d.ticks);
    if (d.tps) {
        if (const std::string text = core::tpsText(*d.tps); !text.empty()) {
            out_ << "@tps " << text << '\n';
        }
    }
}

std::string ScriptWriter::formatCommand(core::Command c) {
    std::string s(1, core::dirLetter(c.move));
    if (c.throwDir != Dir::None) {
        s += " t";
        s += core::dirLetter(c.throwDir);
    }
    return s;
}

void ScriptWriter::add(core::Command player, core::Command npc) {
    if (!headerWritten_) {
        header({});
    }
    ++ticks_;
    if (pendingCount_ > 0 && player == pendingPlayer_ && npc == pendingNpc_) {
        ++pendingCount_;
        return;
    }
    writePending();
    pendingPlayer_ = player;
    pendingNpc_ = npc;
    pendingCount_ = 1;
}

void ScriptWriter::writePending() {
    if (pendingCount_ == 0) {
        return;
    }
    std::string tick = formatCommand(pendingPlayer_);
    tick += " | ";
    tick += formatCommand(pendingNpc_);
    while (pendingCount_ > 0) {
        const std::int64_t n = pendingCount_ < kMaxRepeat ? pendingCount_ : kMaxRepeat;
        out_ << tick;
        if (n > 1) {
            out_ << " x" << n;
        }
        out_ << '\n';
        pendingCount_ -= n;
    }
}

void ScriptWriter::finish() {
    writePending();
    out_.flush();
}

} // namespace dodge::control
