/**
 * The game's settings, each described once: one row per GameConfig field (name, member, type,
 * range, help, the save minor that introduced it, whether the learned counts depend on it, and
 * where it appears). The command-line flags (app/options.cpp), the script directives
 * (control/script.cpp: parse, errors, writer), the save's game block (persist/save_codec.cpp,
 * encode and decode), the shape check and `--arena ... --seed ...` hint (persist/save_store.cpp),
 * `save info` and the headless JSON's "config" are all produced from kGameSettings, and the
 * ranges below are the only place a game setting's bounds are written. Adding a GameConfig
 * setting is adding its field to GameConfig, its row here (and a save minor if it is saved), and
 * the engine code that uses it (docs/ARCHITECTURE.md, "Settings and limits", shows one).
 */
#pragma once

#include "dodge/core/limits.hpp"
#include "dodge/core/world.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace dodge::core {

/** How a value is written: an integer, a 64-bit seed (plain digits), or a size `WxH`. */
enum class SettingType : std::uint8_t { Int, Seed, Size };

/** Where a setting appears (a bit set). */
enum SettingUse : unsigned {
    kUseFlag = 1u,      ///< a command-line flag --NAME
    kUseDirective = 2u, ///< a script directive @NAME
    kUseSave = 4u,      ///< stored in a save's game block
    kUseJson = 8u,      ///< in the headless JSON's "config"
};

struct GameSetting {
    std::string_view name{}; ///< --NAME and @NAME
    SettingType type = SettingType::Int;
    int GameConfig::*member = nullptr;         ///< Int; Size: the width
    int GameConfig::*member2 = nullptr;        ///< Size: the height
    std::uint64_t GameConfig::*seed = nullptr; ///< Seed
    std::int64_t lo = 0, hi = 0;               ///< Int: the range; Size: the width's
    std::int64_t lo2 = 0, hi2 = 0;             ///< Size: the height's
    std::string_view help{};                   ///< the flag's help
    std::string_view unit{};                   ///< after the range in script errors, or ""
    std::string_view label{};                  ///< in save errors and `save info`
    std::string_view json{};                   ///< key in the headless JSON's "config", or ""
    std::string_view info{};                   ///< `save info`: "{}" is the value
    int saveSlot = 0;                          ///< position in the save's game block
    int minor = 0;                             ///< save format minor that introduced it
    bool countsDepend = false; ///< the learned counts depend on it: a save keeps it (--new)
    unsigned use = 0;
};

/** In the order of the script directives (and of a recording's header). */
inline constexpr std::array kGameSettings{
    GameSetting{.name = "seed",
                .type = SettingType::Seed,
                .seed = &GameConfig::seed,
                .help = "Random seed (layout, FSM, learner)",
                .label = "seed",
                .info = "seed {}",
                .saveSlot = 2,
                .countsDepend = true,
                .use = kUseFlag | kUseDirective | kUseSave},
    GameSetting{.name = "arena",
                .type = SettingType::Size,
                .member = &GameConfig::width,
                .member2 = &GameConfig::height,
                .lo = 8,
                .hi = 200,
                .lo2 = 6,
                .hi2 = 200,
                .help = "Arena size in cells, WxH",
                .label = "arena",
                .json = "arena",
                .info = "{}",
                .saveSlot = 0,
                .countsDepend = true,
                .use = kUseFlag | kUseDirective | kUseSave | kUseJson},
    GameSetting{.name = "obstacles",
                .type = SettingType::Int,
                .member = &GameConfig::obstacles,
                .lo = 0,
                .hi = 200,
                .help = "Obstacle blocks placed from the seed (0 = none)",
                .label = "obstacles",
                .json = "obstacles",
                .info = "{} obstacles",
                .saveSlot = 1,
                .countsDepend = true,
                .use = kUseFlag | kUseDirective | kUseSave | kUseJson},
    GameSetting{.name = "cooldown",
                .type = SettingType::Int,
                .member = &GameConfig::throwCooldown,
                .lo = 1,
                .hi = 1000,
                .help = "Ticks between two throws",
                .unit = "ticks",
                .label = "throw cooldown",
                .json = "cooldown",
                .info = "cooldown {}",
                .saveSlot = 4,
                .use = kUseFlag | kUseDirective | kUseSave | kUseJson},
    GameSetting{.name = "ball-speed",
                .type = SettingType::Int,
                .member = &GameConfig::ballSpeed,
                .lo = 1,
                .hi = 10,
                .help = "Ball speed, cells per tick",
                .unit = "cells per tick",
                .label = "ball speed",
                .json = "ball_speed",
                .info = "ball speed {}",
                .saveSlot = 3,
                .use = kUseFlag | kUseDirective | kUseSave | kUseJson},
    GameSetting{.name = "max-balls",
                .type = SettingType::Int,
                .member = &GameConfig::maxBallsPerSide,
                .lo = 1,
                .hi = kMaxBallsPerSide,
                .help = "Balls one side may have in flight",
                .label = "balls per side",
                .json = "max_balls",
                .info = "{} balls per side",
                .saveSlot = 5,
                .use = kUseDirective | kUseSave | kUseJson},
    GameSetting{.name = "score-limit",
                .type = SettingType::Int,
                .member = &GameConfig::scoreLimit,
                .lo = 0,
                .hi = 1'000'000,
                .help = "Hits that win a match (0 = no limit)",
                .unit = "0 = none",
                .label = "score limit",
                .json = "score_limit",
                .info = "score limit {}",
                .saveSlot = 6,
                .use = kUseFlag | kUseDirective | kUseSave | kUseJson},
    GameSetting{.name = "time-limit",
                .type = SettingType::Int,
                .member = &GameConfig::timeLimit,
                .lo = 0,
                .hi = 1'000'000'000,
                .help = "Ticks per match (0 = no limit)",
                .unit = "ticks, 0 = none",
                .label = "time limit",
                .json = "time_limit",
                .info = "time limit {}",
                .saveSlot = 7,
                .use = kUseFlag | kUseDirective | kUseSave | kUseJson},
};
inline constexpr std::size_t kGameSettingCount = kGameSettings.size();

/** The rows in save order (saveSlot 0, 1, ...): the order of the save, the JSON, `save info`. */
inline constexpr std::array<std::size_t, kGameSettingCount> kGameSaveOrder = [] {
    std::array<std::size_t, kGameSettingCount> order{};
    for (std::size_t i = 0; i < kGameSettingCount; ++i) {
        order[static_cast<std::size_t>(kGameSettings[i].saveSlot)] = i;
    }
    return order;
}();

/** The row named `name` (exact), or nullptr. */
const GameSetting* findGameSetting(std::string_view name);
/** The row's index in kGameSettings. */
std::size_t gameSettingIndex(const GameSetting& s);

/** The value as a flag or directive takes it: `12`, `25x15`. */
std::string settingText(const GameSetting& s, const GameConfig& c);
/** What a value must be, for errors: "an integer 1..1000 (ticks)", "WxH with W in ...". */
std::string settingExpects(const GameSetting& s);
/**
 * Parse `text` strictly (decimal digits only, no sign or spaces; `WxH` for a size) and check
 * the row's range; on success store it in `c` and return true, else leave `c` alone.
 */
bool parseSetting(const GameSetting& s, std::string_view text, GameConfig& c);
/** Is the value within the row's range (what every reader checks)? */
bool settingInRange(const GameSetting& s, const GameConfig& c);
/** Copy the row's value from `from` to `to`. */
void copySetting(const GameSetting& s, const GameConfig& from, GameConfig& to);
/** Do `a` and `b` hold the same value for the row? */
bool sameSetting(const GameSetting& s, const GameConfig& a, const GameConfig& b);
/** `save info`'s text for the row (its `info` with the value filled in). */
std::string settingInfo(const GameSetting& s, const GameConfig& c);
/** The saved rows whose countsDepend is `countsDepend`, in save order, as `save info` words
 *  joined by ", ": true gives the layout ("25x15, 6 obstacles, seed 1"), false the rules. */
std::string describeSettings(const GameConfig& c, bool countsDepend);

// ---- a run's settings outside GameConfig (their bounds: core/limits.hpp) --------------------

/** A headless run's length as `@ticks` takes it: decimal digits, 0..kMaxRunTicks (the range
 *  `--ticks` checks too). */
bool parseRunTicks(std::string_view text, std::int64_t& out);
/** What a run length must be, for errors: "an integer 0..1099511627776". */
std::string runTicksExpects();
/** Ticks per second as `--tps` and `@tps` take it: decimal digits with at most one '.' (no
 *  sign, exponent or spaces), kMinTps..kMaxTps. On failure `out` is left alone. */
bool parseTps(std::string_view text, double& out);
/** What ticks per second must be, for errors. */
std::string tpsExpects();
/** The shortest text parseTps reads back as `tps` exactly (a recording's `@tps`). */
std::string tpsText(double tps);

/** Decimal digits only (no sign, no spaces), at most `max`: the parser behind every integer
 *  setting, shared with the script parser's counts. */
bool parseDigits(std::string_view s, std::uint64_t max, std::uint64_t& out);

} // namespace dodge::core
