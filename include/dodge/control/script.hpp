/** Scripts: per-tick commands as text (docs/SCRIPTS.md), their parser, cursor and writer. */
#pragma once

#include "dodge/core/command.hpp"
#include "dodge/core/geometry.hpp"
#include "dodge/core/limits.hpp"
#include "dodge/core/settings.hpp"
#include "dodge/core/world.hpp"

#include <cstddef>
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace dodge::control {

/** The script format version this build reads and writes (`# dodgeball script 1`). */
inline constexpr int kScriptVersion = 1;
/** Largest repeat count of one line (`xN`, `wait N`). */
inline constexpr std::int64_t kMaxRepeat = 10'000'000;
/** Longest line in bytes, line terminator excluded. */
inline constexpr std::size_t kMaxLineBytes = 4096;
// Directive limits (`@arena WxH`, ...) are core/limits.hpp's, the command line's too.

/**
 * One side's command as written in a script. Unlike core::Command it can say "throw where I
 * face" (`t`), which only the world at that tick can resolve: see resolve().
 * Invariant: throwFacing implies throwDir == Dir::None.
 */
struct ScriptCommand {
    core::Dir move = core::Dir::None;
    core::Dir throwDir = core::Dir::None; ///< aimed throw (`tn` ...); None = no aimed throw
    bool throwFacing = false;             ///< `t`: throw in the facing direction
    friend constexpr bool operator==(ScriptCommand, ScriptCommand) = default;

    /**
     * The engine command, given the character's facing before this tick. Same rule as the
     * keyboard: a facing throw goes where the character faces after this tick's move, i.e. the
     * move when moving, else the current facing.
     */
    constexpr core::Command resolve(core::Dir facing) const {
        core::Command c{move, throwDir};
        if (throwFacing) {
            c.throwDir = move != core::Dir::None ? move : facing;
        }
        return c;
    }
    /** An already resolved command (what a recording writes). */
    static constexpr ScriptCommand from(core::Command c) { return {c.move, c.throwDir, false}; }
};

/**
 * `@` directives: the settings a script carries so a recording is self-contained. Each is
 * optional; the command line's explicit flags override them (see applyDirectives). The game
 * settings among them are the rows of core/settings.hpp with kUseDirective.
 */
struct ScriptDirectives {
    core::GameConfig game;   ///< the values of the game settings given (the others: defaults)
    std::uint32_t given = 0; ///< bit i: kGameSettings[i] was given
    std::optional<std::int64_t> ticks; ///< a headless run's length (not a GameConfig field)
    std::optional<double> tps;         ///< ticks per second (not a GameConfig field)
    bool has(const core::GameSetting& s) const;
    /** Was the directive `name` (a row of kGameSettings) given? */
    bool has(std::string_view name) const;
    /** Give the setting `s` with its value in `from`. */
    void set(const core::GameSetting& s, const core::GameConfig& from);
    friend bool operator==(const ScriptDirectives&, const ScriptDirectives&) = default;
};
static_assert(core::kGameSettingCount <= 32, "ScriptDirectives::given has 32 bits");

/**
 * Copy every set directive that is a GameConfig field into `config` and leave the rest alone.
 * `ticks` and `tps` are not GameConfig fields: the caller reads them from the directives.
 * Precedence is the caller's: apply the directives first, then explicit command-line flags.
 */
void applyDirectives(const ScriptDirectives& directives, core::GameConfig& config);

/** The directives that pin down `config` (all but ticks and tps), for a recording's header. */
ScriptDirectives directivesFromConfig(const core::GameConfig& config);

/** One tick of a script. `npc` is set exactly when the script has an NPC column. */
struct ScriptTick {
    ScriptCommand player;
    std::optional<ScriptCommand> npc;
    int line = 0; ///< 1-based source line; 0 for the standing ticks after the end
    friend bool operator==(const ScriptTick&, const ScriptTick&) = default;
};

/** One command line: the same tick `count` times. Repeats are never expanded in memory. */
struct ScriptRun {
    ScriptCommand player;
    ScriptCommand npc; ///< meaningful only when the script has an NPC column
    std::int64_t count = 1;
    int line = 0;
};

/**
 * A parsed script: directives plus runs of identical ticks. Walk it tick by tick with
 * TickIterator (O(1) per tick, no expansion) or through a ScriptController.
 */
class Script {
public:
    /** Forward iteration over ticks; yields ScriptTick by value. */
    class TickIterator {
    public:
        using value_type = ScriptTick;
        using difference_type = std::ptrdiff_t;
        TickIterator() = default;
        ScriptTick operator*() const { return script_->tickAt(run_); }
        TickIterator& operator++();
        TickIterator operator++(int) {
            TickIterator old = *this;
            ++*this;
            return old;
        }
        friend bool operator==(const TickIterator& a, const TickIterator& b) {
            return a.run_ == b.run_ && a.offset_ == b.offset_;
        }

    private:
        friend class Script;
        TickIterator(const Script* script, std::size_t run) : script_(script), run_(run) {}
        const Script* script_ = nullptr;
        std::size_t run_ = 0;
        std::int64_t offset_ = 0;
    };

    struct TickRange {
        TickIterator first, last;
        TickIterator begin() const { return first; }
        TickIterator end() const { return last; }
    };

    Script() = default;
    Script(ScriptDirectives directives, std::vector<ScriptRun> runs, bool hasNpc);

    const ScriptDirectives& directives() const { return directives_; }
    const std::vector<ScriptRun>& runs() const { return runs_; }
    /** True when every command line gives the NPC's command too (a replay or recording). */
    bool hasNpc() const { return hasNpc_; }
    /** Scripted ticks in total (sum of the runs' counts). */
    std::int64_t tickCount() const { return tickCount_; }

    TickRange ticks() const { return {TickIterator(this, 0), TickIterator(this, runs_.size())}; }
    /** The tick a run stands for (with or without its NPC part, as the script has). */
    ScriptTick tickAt(std::size_t run) const;

private:
    ScriptDirectives directives_;
    std::vector<ScriptRun> runs_;
    bool hasNpc_ = false;
    std::int64_t tickCount_ = 0;
};

/** A parse failure. `message` is complete: "NAME:LINE: what was expected, got what". */
struct ScriptError {
    int line = 0;
    std::string message;
};

/** Either a Script or the first error found. The parser never throws (except bad_alloc). */
class [[nodiscard]] ParseResult {
public:
    ParseResult(Script script) : value_(std::move(script)) {}
    ParseResult(ScriptError error) : value_(std::move(error)) {}
    bool ok() const { return std::holds_alternative<Script>(value_); }
    explicit operator bool() const { return ok(); }
    /** Precondition: ok(). */
    const Script& script() const& { return std::get<Script>(value_); }
    Script&& script() && { return std::get<Script>(std::move(value_)); }
    /** Precondition: !ok(). */
    const ScriptError& error() const { return std::get<ScriptError>(value_); }

private:
    std::variant<Script, ScriptError> value_;
};

/** A directive as docs/SCRIPTS.md lists it: `@name`, what its value must be (the words of the
 *  parser's error) and what it sets. The game settings' rows (core/settings.hpp), then ticks
 *  and tps; a test checks that the document holds exactly this table. */
struct DirectiveDoc {
    std::string name;
    std::string expects;
    std::string help;
};
std::vector<DirectiveDoc> directiveDocs();

/**
 * Parse a whole script (see docs/SCRIPTS.md). Everything is checked before anything runs;
 * `sourceName` (a path, or "-" for stdin) prefixes error messages. O(length of text).
 */
ParseResult parseScript(std::string_view text, std::string_view sourceName);

/**
 * Writes a script one tick at a time, as a recorder needs: identical consecutive ticks are
 * merged into one `xN` line, and a line is written as soon as a different tick arrives, so a
 * session of any length costs O(1) memory. Every tick gives both sides, aimed throws spelled out,
 * so the text re-parses to exactly the commands added. The stream's state is the caller's to
 * check (the writer does not throw).
 */
class ScriptWriter {
public:
    explicit ScriptWriter(std::ostream& out);
    ScriptWriter(const ScriptWriter&) = delete;
    ScriptWriter& operator=(const ScriptWriter&) = delete;
    /** Flushes a pending run (finish()). */
    ~ScriptWriter();

    /**
     * The version line and every set directive, plus optional `#` comment lines (e.g. a date;
     * newlines in `comment` start new comment lines). Call at most once, before the first add().
     */
    void header(const ScriptDirectives& directives, std::string_view comment = {});
    void add(core::Command player, core::Command npc);
    /** Write the pending run and flush the stream. Further add() calls start a new run. */
    void finish();
    /** Ticks added so far. */
    std::int64_t ticks() const { return ticks_; }

    /** One side's command as script words: "e", ". tn", "w ts". */
    static std::string formatCommand(core::Command c);

private:
    void writePending();
    std::ostream& out_;
    core::Command pendingPlayer_;
    core::Command pendingNpc_;
    std::int64_t pendingCount_ = 0;
    std::int64_t ticks_ = 0;
    bool headerWritten_ = false;
};

} // namespace dodge::control
