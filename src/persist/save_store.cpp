// loadSave(), the shape check and the list of settings a save keeps.
#include "dodge/persist/save_store.hpp"

#include "dodge/agent/agent_settings.hpp"
#include "dodge/core/settings.hpp"
#include "dodge/persist/atomic_file.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <ctime>
#include <filesystem>
#include <set>
#include <system_error>

namespace dodge::persist {

namespace fs = std::filesystem;

namespace {

SaveError fromDecode(const std::string& path, const DecodeResult& r) {
    if (r.kind == SaveProblem::TooNew) {
        // --new would rotate the newer save away after two writes: do not suggest it.
        return SaveError{r.kind,
                         path,
                         r.problem,
                         "Run the newer dodgeball that wrote it, or pick another file with --save "
                         "PATH."};
    }
    if (r.kind == SaveProblem::TooLarge) {
        return SaveError{r.kind,
                         path,
                         r.problem,
                         "If the save is genuine, raise the budget with --max-memory SIZE (e.g. "
                         "--max-memory 8G)."};
    }
    if (r.kind == SaveProblem::NotASave) {
        // Not ours: --new must not replace it (SaveSession::open refuses), so do not suggest it.
        return SaveError{r.kind, path, r.problem, notASaveHint()};
    }
    return SaveError{r.kind, path, r.problem, defaultHint()};
}

/** Does PATH.bak exist and decode? */
bool backupLoads(const std::string& path) {
    const ReadResult bak = readWholeFile(backupPath(path), kMaxFileBytes);
    return bak.status == ReadResult::Status::Ok && decodeFile(bak.bytes).ok();
}

std::string onOff(bool b) {
    return b ? "on" : "off";
}

std::string shapeFlags(const SaveData& s) {
    std::string f;
    for (const std::size_t i : core::kGameSaveOrder) {
        const core::GameSetting& g = core::kGameSettings[i];
        if (g.countsDepend && (g.use & core::kUseFlag) != 0) {
            f += (f.empty() ? "--" : " --") + std::string(g.name) + " " +
                 core::settingText(g, s.game);
        }
    }
    f += " --state " + std::string(agent::stateKindName(s.agent.state)) + " --zones " +
         std::to_string(s.agent.zones);
    if (s.agent.egoOpponent) {
        f += " --ego-opponent";
    }
    return f;
}

} // namespace

std::string notASaveHint() {
    return "The file is left alone (not even --new replaces it): pick another file with --save "
           "PATH.";
}

std::string formatNumber(double v) {
    std::array<char, 32> buf{};
    const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v);
    return {buf.data(), res.ptr};
}

std::string describeArena(const core::GameConfig& g) {
    return core::describeSettings(g, true);
}

std::variant<LoadedSave, SaveError> loadSave(const std::string& path) {
    ReadResult file = readWholeFile(path, kMaxFileBytes);
    std::string from = path;
    bool fromBackup = false;
    if (file.status == ReadResult::Status::Missing) {
        const std::string bak = backupPath(path);
        file = readWholeFile(bak, kMaxFileBytes);
        if (file.status == ReadResult::Status::Missing) {
            return SaveError{SaveProblem::Missing, path, "no such save", ""};
        }
        from = bak;
        fromBackup = true;
    }
    if (file.status != ReadResult::Status::Ok) {
        // A folder, a FIFO, a device or an oversized file: refused without reading (or waiting).
        return SaveError{SaveProblem::Io, from, "cannot read: " + file.error, defaultHint()};
    }
    DecodeResult decoded = decodeFile(file.bytes);
    if (!decoded.ok()) {
        SaveError e = fromDecode(from, decoded);
        if (!fromBackup && backupLoads(path)) {
            e.hint = "The backup " + backupPath(path) + " looks good: copy it over " + path +
                     " to go back to it. Or start fresh with --new, or pick another file with "
                     "--save PATH.";
        }
        return e;
    }
    LoadedSave out;
    out.data = std::move(*decoded.data);
    out.frame = decoded.frame;
    out.from = std::move(from);
    out.fromBackup = fromBackup;
    return out;
}

std::optional<SaveError>
checkShape(const std::string& path, const SaveData& saved, const SaveConfig& requested) {
    const core::GameConfig& sg = saved.game;
    const core::GameConfig& rg = requested.game;
    const agent::AgentConfig& sa = saved.agent;
    const agent::AgentConfig& ra = requested.agent;
    std::string problem;
    // The settings the counts depend on (core/settings.hpp) shape the arena: the same size
    // with other numbers may still give the same cells (no obstacles: any seed).
    bool sameSize = true;
    bool sameRest = true;
    for (const core::GameSetting& s : core::kGameSettings) {
        if (s.countsDepend && !core::sameSetting(s, sg, rg)) {
            (s.type == core::SettingType::Size ? sameSize : sameRest) = false;
        }
    }
    bool sameArena = sameSize && sameRest;
    if (sameSize && !sameRest) {
        core::GameConfig a = rg;
        core::GameConfig b = rg;
        for (const core::GameSetting& s : core::kGameSettings) {
            if (s.countsDepend) {
                core::copySetting(s, sg, b);
            }
        }
        sameArena = core::makeWorld(a).arena == core::makeWorld(b).arena;
    }
    if (!sameArena) {
        problem = "made for another arena (" + describeArena(sg) + "; this game has " +
                  describeArena(rg) + ")";
    } else if (sa.state != ra.state) {
        problem = "made for state " + std::string(agent::stateKindName(sa.state)) +
                  ", this game asks for --state " + std::string(agent::stateKindName(ra.state));
    } else if (sa.zones != ra.zones) {
        problem = "made for zones " + std::to_string(sa.zones) + ", this game asks for --zones " +
                  std::to_string(ra.zones);
    } else if (sa.state == agent::StateKind::Ego && sa.egoOpponent != ra.egoOpponent) {
        problem = std::string("made with the ego opponent features ") + onOff(sa.egoOpponent) +
                  ", this game has them " + onOff(ra.egoOpponent);
    }
    if (problem.empty()) {
        return std::nullopt;
    }
    return SaveError{SaveProblem::Mismatch,
                     path,
                     problem,
                     "Run with the save's settings (" + shapeFlags(saved) +
                         "), start fresh with --new, or pick another file with --save PATH."};
}

std::vector<std::string> keptSettings(const agent::AgentConfig& s, const agent::AgentConfig& r) {
    std::vector<std::string> out;
    for (const agent::AgentSetting& row : agent::kAgentSettings) {
        const bool noted = row.withSave == agent::WithSave::Kept ||
                           row.withSave == agent::WithSave::Free; // Free: if not taken
        if ((row.use & agent::kAgentSave) != 0 && noted && !agent::sameAgentSetting(row, s, r)) {
            out.push_back(std::string(row.name) + " " + agent::agentSettingText(row, s) +
                          " (asked " + agent::agentSettingText(row, r) + ")");
        }
    }
    return out;
}

namespace {

/** NAME of NAME.dbsave (the path without a trailing ".dbsave"). */
std::string saveStem(const std::string& path) {
    constexpr std::string_view kExt = ".dbsave";
    if (path.size() > kExt.size() &&
        path.compare(path.size() - kExt.size(), kExt.size(), kExt) == 0) {
        return path.substr(0, path.size() - kExt.size());
    }
    return path;
}

std::string utcStamp(std::int64_t utcSeconds) {
    const std::time_t t = static_cast<std::time_t>(utcSeconds);
    std::tm tm{};
    gmtime_r(&t, &tm);
    std::array<char, 32> buf{};
    const std::size_t n = std::strftime(buf.data(), buf.size(), "%Y%m%d-%H%M%S", &tm);
    return {buf.data(), n};
}

constexpr std::string_view kResetTag = ".before-reset-";

} // namespace

std::string resetBackupPath(const std::string& path, const std::string& stamp, bool ofBackup) {
    return saveStem(path) + std::string(kResetTag) + stamp + (ofBackup ? ".bak" : "") + ".dbsave";
}

std::string resetStamp(const std::string& path, std::int64_t utcSeconds) {
    // A second reset within the same second gets -2, -3, ...: never overwrite a kept backup.
    const std::string base = utcStamp(utcSeconds);
    std::string stamp = base;
    std::error_code ec;
    for (int k = 2; fs::exists(resetBackupPath(path, stamp, false), ec) ||
                    fs::exists(resetBackupPath(path, stamp, true), ec);
         ++k) {
        stamp = base + "-" + std::to_string(k);
    }
    return stamp;
}

std::vector<std::string> resetBackups(const std::string& path) {
    const fs::path stem(saveStem(path));
    const fs::path folder = stem.parent_path().empty() ? fs::path(".") : stem.parent_path();
    const std::string prefix = stem.filename().string() + std::string(kResetTag);
    std::vector<std::string> out;
    std::error_code ec;
    for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string name = it->path().filename().string();
        if (name.rfind(prefix, 0) == 0 && name.size() > prefix.size() + 7 &&
            name.compare(name.size() - 7, 7, ".dbsave") == 0) {
            out.push_back((stem.parent_path() / name).string());
        }
    }
    std::sort(out.begin(), out.end());
    return out;
}

void pruneResetBackups(const std::string& path, std::size_t keep) {
    // Group by reset (the stamp): NAME.before-reset-STAMP.dbsave and its .bak.dbsave go together.
    const std::string prefix =
        fs::path(saveStem(path)).filename().string() + std::string(kResetTag);
    std::set<std::string> stamps;
    const std::vector<std::string> files = resetBackups(path);
    auto stampOf = [&](const std::string& file) {
        std::string name = fs::path(file).filename().string().substr(prefix.size());
        name = name.substr(0, name.size() - 7); // ".dbsave"
        if (name.size() > 4 && name.compare(name.size() - 4, 4, ".bak") == 0) {
            name.resize(name.size() - 4);
        }
        return name;
    };
    for (const std::string& f : files) {
        stamps.insert(stampOf(f));
    }
    // Stamps sort by time ("YYYYMMDD-HHMMSS", then "-2".. within a second, below 10 per second).
    while (stamps.size() > keep) {
        const std::string oldest = *stamps.begin();
        stamps.erase(stamps.begin());
        for (const std::string& f : files) {
            if (stampOf(f) == oldest) {
                std::error_code ec;
                fs::remove(f, ec);
            }
        }
    }
}

core::Result<std::vector<std::string>>
keepBeforeReset(const std::string& path, std::int64_t utcSeconds, bool withBackup) {
    std::vector<std::string> kept;
    const std::string stamp = resetStamp(path, utcSeconds);
    auto copy = [&](const std::string& from, bool ofBackup) -> core::Status {
        std::error_code ec;
        if (!fs::is_regular_file(from, ec)) {
            return {}; // nothing there, or no file to keep (a folder is refused later)
        }
        const std::string to = resetBackupPath(path, stamp, ofBackup);
        const ReadResult r = readWholeFile(from, kMaxFileBytes);
        if (r.status != ReadResult::Status::Ok) {
            return core::Status::fail("cannot read " + from + ": " + r.error);
        }
        if (const core::Status w = writeFileAtomic(to, r.bytes, BackupMode::None); !w) {
            return core::Status::fail("cannot keep " + from + " as " + to + ": " + w.message());
        }
        kept.push_back(to);
        return {};
    };
    if (core::Status e = copy(path, false); !e) {
        return e;
    }
    if (withBackup) {
        if (core::Status e = copy(backupPath(path), true); !e) {
            return e;
        }
    }
    pruneResetBackups(path, kKeptResets);
    return kept;
}

} // namespace dodge::persist
