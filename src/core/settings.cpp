// The game settings' table (core/settings.hpp): lookup, text, parsing and range checks.
#include "dodge/core/settings.hpp"

#include <array>
#include <charconv>
#include <cmath>

namespace dodge::core {

bool parseDigits(std::string_view s, std::uint64_t max, std::uint64_t& out) {
    if (s.empty() || s[0] < '0' || s[0] > '9') {
        return false;
    }
    std::uint64_t v = 0;
    const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc{} || ptr != s.data() + s.size() || v > max) {
        return false;
    }
    out = v;
    return true;
}

namespace {

bool parseIn(std::string_view s, std::int64_t lo, std::int64_t hi, int& out) {
    std::uint64_t v = 0;
    if (!parseDigits(s, static_cast<std::uint64_t>(hi), v) || static_cast<std::int64_t>(v) < lo) {
        return false;
    }
    out = static_cast<int>(v);
    return true;
}

bool in(std::int64_t v, std::int64_t lo, std::int64_t hi) {
    return v >= lo && v <= hi;
}

} // namespace

const GameSetting* findGameSetting(std::string_view name) {
    for (const GameSetting& s : kGameSettings) {
        if (s.name == name) {
            return &s;
        }
    }
    return nullptr;
}

std::size_t gameSettingIndex(const GameSetting& s) {
    return static_cast<std::size_t>(&s - kGameSettings.data());
}

std::string settingText(const GameSetting& s, const GameConfig& c) {
    switch (s.type) {
    case SettingType::Int:
        return std::to_string(c.*s.member);
    case SettingType::Seed:
        return std::to_string(c.*s.seed);
    case SettingType::Size:
        return std::to_string(c.*s.member) + "x" + std::to_string(c.*s.member2);
    }
    return {};
}

std::string settingExpects(const GameSetting& s) {
    using std::to_string;
    switch (s.type) {
    case SettingType::Int: {
        std::string t = "an integer " + to_string(s.lo) + ".." + to_string(s.hi);
        if (!s.unit.empty()) {
            t += " (";
            t += s.unit;
            t += ')';
        }
        return t;
    }
    case SettingType::Seed:
        return "an integer 0..18446744073709551615";
    case SettingType::Size:
        return "WxH with W in " + to_string(s.lo) + ".." + to_string(s.hi) + " and H in " +
               to_string(s.lo2) + ".." + to_string(s.hi2);
    }
    return {};
}

bool parseSetting(const GameSetting& s, std::string_view text, GameConfig& c) {
    switch (s.type) {
    case SettingType::Int: {
        int v = 0;
        if (!parseIn(text, s.lo, s.hi, v)) {
            return false;
        }
        c.*s.member = v;
        return true;
    }
    case SettingType::Seed: {
        std::uint64_t v = 0;
        if (!parseDigits(text, UINT64_MAX, v)) {
            return false;
        }
        c.*s.seed = v;
        return true;
    }
    case SettingType::Size: {
        const std::size_t x = text.find_first_of("xX");
        int w = 0;
        int h = 0;
        if (x == std::string_view::npos || !parseIn(text.substr(0, x), s.lo, s.hi, w) ||
            !parseIn(text.substr(x + 1), s.lo2, s.hi2, h)) {
            return false;
        }
        c.*s.member = w;
        c.*s.member2 = h;
        return true;
    }
    }
    return false;
}

bool settingInRange(const GameSetting& s, const GameConfig& c) {
    switch (s.type) {
    case SettingType::Int:
        return in(c.*s.member, s.lo, s.hi);
    case SettingType::Seed:
        return true;
    case SettingType::Size:
        return in(c.*s.member, s.lo, s.hi) && in(c.*s.member2, s.lo2, s.hi2);
    }
    return false;
}

void copySetting(const GameSetting& s, const GameConfig& from, GameConfig& to) {
    switch (s.type) {
    case SettingType::Size:
        to.*s.member2 = from.*s.member2;
        [[fallthrough]];
    case SettingType::Int:
        to.*s.member = from.*s.member;
        break;
    case SettingType::Seed:
        to.*s.seed = from.*s.seed;
        break;
    }
}

bool sameSetting(const GameSetting& s, const GameConfig& a, const GameConfig& b) {
    switch (s.type) {
    case SettingType::Size:
        return a.*s.member == b.*s.member && a.*s.member2 == b.*s.member2;
    case SettingType::Int:
        return a.*s.member == b.*s.member;
    case SettingType::Seed:
        return a.*s.seed == b.*s.seed;
    }
    return false;
}

std::string settingInfo(const GameSetting& s, const GameConfig& c) {
    std::string out(s.info);
    const std::size_t at = out.find("{}");
    if (at != std::string::npos) {
        out.replace(at, 2, settingText(s, c));
    }
    return out;
}

std::string describeSettings(const GameConfig& c, bool countsDepend) {
    std::string out;
    for (const std::size_t i : kGameSaveOrder) {
        const GameSetting& s = kGameSettings[i];
        if ((s.use & kUseSave) == 0 || s.countsDepend != countsDepend) {
            continue;
        }
        if (!out.empty()) {
            out += ", ";
        }
        out += settingInfo(s, c);
    }
    return out;
}

bool parseRunTicks(std::string_view text, std::int64_t& out) {
    std::uint64_t v = 0;
    if (!parseDigits(text, static_cast<std::uint64_t>(kMaxRunTicks), v)) {
        return false;
    }
    out = static_cast<std::int64_t>(v);
    return true;
}

std::string runTicksExpects() {
    return "an integer 0.." + std::to_string(kMaxRunTicks);
}

bool parseTps(std::string_view text, double& out) {
    // `12`, `12.5`, `.5`: digits with at most one '.', at least one digit.
    bool digit = false;
    bool dot = false;
    for (const char c : text) {
        if (c >= '0' && c <= '9') {
            digit = true;
        } else if (c == '.' && !dot) {
            dot = true;
        } else {
            return false;
        }
    }
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (!digit || ec != std::errc{} || ptr != text.data() + text.size() || !std::isfinite(v) ||
        v < kMinTps || v > kMaxTps) {
        return false;
    }
    out = v;
    return true;
}

std::string tpsExpects() {
    return "a decimal number " + std::to_string(static_cast<int>(kMinTps)) + ".." +
           std::to_string(static_cast<int>(kMaxTps)) + " (digits and at most one '.')";
}

std::string tpsText(double tps) {
    std::array<char, 64> buf{};
    const auto [ptr, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), tps);
    return ec == std::errc{} ? std::string(buf.data(), ptr) : std::string();
}

} // namespace dodge::core
